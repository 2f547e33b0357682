// One PI velocity law of the follower, Eq. 4 and Eq. 7 of §3.2.2, evaluated once per action tick.
//
//   V_NEW = V_B + K_P·E + K_I·ΣE                                    Eq. 4
//   V     = V_LAST + ΔV_MAX   if V_NEW − V_LAST >  ΔV_MAX
//           V_LAST − ΔV_MAX   if V_NEW − V_LAST < −ΔV_MAX             Eq. 7
//           V_NEW             otherwise
//
// with ΣE the sum of the per-tick errors E, clamped to [−ΣE_MAX, +ΣE_MAX] after each addition,
// and V_LAST the velocity commanded at the previous tick (the step limit applies both ways).
// The error E and the correction sign s (correction_sign.h) enter as
//     V_NEW = V_B + s · (K_P·E + K_I·ΣE),
// because V and V_B are speeds along the direction of motion (V_B >= 0) while E is in the rover
// frame. V itself is not clamped: Eq. 4–7 allow it to fall below zero (the follower backs up).
//
// Units. The gains come from PiGainsConfig in (cm/s) per their error unit (lbf·in and lbf for the
// paper's numbers, see control_config.h) and are converted to SI once, at construction: every
// velocity this class takes or returns is in m/s, and E is in N·m (drive) or N (crab). ΣE is a
// plain sum over ticks in that SI unit (the paper's ΣE has no time factor), clamped to ΣE_MAX
// converted to it.
//
// Non-finite input. A non-finite E (a NaN or Inf wrench) changes nothing: the law holds V_LAST,
// leaves ΣE as it was and reports PiStatus::kHeldNonFinite. Stopping the rover is the safety
// monitor's job (safety_monitor.h trips at once on the same sample).
//
// Usage (one motion):
//   PiVelocityLaw law(config.control.crab);          // not RT safe: validates, may throw
//   law.begin(sign, law.gains().base_speed_mps, 0.0);  // from rest
//   each action tick: double v = law.step(error).velocity_mps;
#pragma once

#include <string_view>

#include "rcc/core/control_config.h"

namespace rcc::core {

inline constexpr double kMetresPerCentimetre = 0.01;

/// PiGainsConfig converted to SI: velocities in m/s, errors in N·m or N.
struct PiGainsSi {
  double kp_mps_per_unit = 0.0;   // K_P, (m/s) per N·m or per N
  double ki_mps_per_unit = 0.0;   // K_I, (m/s) per N·m or per N
  double integral_max = 0.0;      // ΣE_MAX, N·m or N
  double max_step_mps = 0.0;      // ΔV_MAX per action tick
  double base_speed_mps = 0.0;    // default V_B
};

/// cm/s -> m/s for every velocity-bearing field, the error unit -> N·m or N. Does not validate.
PiGainsSi to_si(const PiGainsConfig& gains) noexcept;

enum class PiStatus {
  kUpdated,         // Eq. 4 and 7 evaluated
  kHeldNonFinite,   // E was NaN or Inf: V_LAST held, ΣE unchanged
  kNotInMotion,     // no motion begun (or ended): V = 0 commanded, nothing updated
};

/// What one tick computed, for the command and for the rover status message.
struct PiStep {
  PiStatus status = PiStatus::kNotInMotion;
  double error = 0.0;            // E of this tick (as given)
  double integral = 0.0;         // ΣE after this tick, |ΣE| <= ΣE_MAX
  double unlimited_mps = 0.0;    // V_NEW (Eq. 4)
  double velocity_mps = 0.0;     // V (Eq. 7): the speed to command along the direction of motion
  bool rate_limited = false;     // Eq. 7 cut V_NEW to V_LAST ± ΔV_MAX
};

class PiVelocityLaw {
 public:
  /// Validates `gains` (ranges of PiGainsConfig::visit); throws ConfigError naming the field
  /// as `section`.key (e.g. "control.crab"). Not RT safe.
  explicit PiVelocityLaw(const PiGainsConfig& gains, std::string_view section = "");

  /// Starts a motion: sign s (+1 or −1, correction_sign()), base speed V_B >= 0 (m/s) and
  /// V_LAST (m/s), the velocity commanded last (0 from rest). Resets ΣE to 0. Returns false and
  /// changes nothing if an argument is invalid (s not ±1, V_B negative or non-finite, V_LAST
  /// non-finite). RT safe.
  bool begin(int sign, double base_speed_mps, double last_velocity_mps) noexcept;

  /// Ends the motion: later steps command 0 until the next begin(). V_LAST becomes 0. RT safe.
  void end() noexcept;

  /// One action tick with error E (N·m or N). RT safe.
  PiStep step(double error) noexcept;

  bool in_motion() const noexcept { return in_motion_; }
  double last_velocity_mps() const noexcept { return last_velocity_mps_; }
  double integral() const noexcept { return integral_; }
  int sign() const noexcept { return sign_; }
  double base_speed_mps() const noexcept { return base_speed_mps_; }
  const PiGainsSi& gains() const noexcept { return gains_; }

 private:
  PiGainsSi gains_;
  bool in_motion_ = false;
  int sign_ = 1;
  double base_speed_mps_ = 0.0;
  double last_velocity_mps_ = 0.0;
  double integral_ = 0.0;
};

}  // namespace rcc::core
