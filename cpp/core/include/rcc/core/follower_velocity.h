// The follower's velocity controller (§3.2.2): its averaged wrench in, its speed along the
// direction of motion out, once per action tick.
//
//   drive:  E_D = T_Z − T_Z0 − l·F_Y   (Eq. 5)     crab:  E_C = F_Y − F_Y0   (Eq. 6)
//   V_NEW = V_B + s · (K_P·E + K_I·ΣE), |ΣE| <= ΣE_MAX   (Eq. 4)
//   V = V_NEW limited to V_LAST ± ΔV_MAX                 (Eq. 7)
//
// with the paper's gains (drive K_P 0.4, K_I 0, ΣE_MAX 0; crab K_P 0.6, K_I 0.05, ΣE_MAX 6, in
// (cm/s) per lbf·in or lbf, converted to m/s per N·m or N at construction), s = correction_sign(axis, direction,
// side) (the sign table is in correction_sign.h) and l = control.lateral_force_lever_arm_m (see
// formation_error.h). Returned velocities are in m/s.
//
// Lifecycle: capture_reference() once in formation (the references persist across motions until
// captured again); begin_motion() per drive or crab, then step() per action tick with the mean
// wrench of that tick (ft_averager.h); end_motion() when the motion stops.
//
// Non-finite wrench: step() holds the last commanded velocity, leaves ΣE unchanged and reports
// PiStatus::kHeldNonFinite; capture_reference() keeps the previous references and returns false.
// The safety monitor trips on the same samples and stops the rover.
#pragma once

#include "rcc/core/control_config.h"
#include "rcc/core/correction_sign.h"
#include "rcc/core/formation_error.h"
#include "rcc/core/pi_velocity.h"
#include "rcc/core/wrench.h"

namespace rcc::core {

class FollowerVelocityController {
 public:
  /// Validates `config` (as [control]); throws ConfigError naming the key. Not RT safe.
  explicit FollowerVelocityController(const ControlConfig& config);

  /// Sets T_Z0 and F_Y0 from an averaged wrench in formation, so that both errors are zero in
  /// that state. Returns false and keeps the previous references if `mean` is not finite. RT safe.
  bool capture_reference(const Wrench& mean) noexcept;
  /// Sets the references directly (false, unchanged, if non-finite). RT safe.
  bool set_reference(const FormationReference& reference) noexcept;
  /// Zero until captured or set.
  const FormationReference& reference() const noexcept { return reference_; }
  bool has_reference() const noexcept { return has_reference_; }

  /// Starts a drive or a crab: V_B >= 0 (m/s) along `direction`, V_LAST (m/s, 0 from rest).
  /// Resets ΣE of that axis. Returns false and changes nothing on invalid arguments. RT safe.
  bool begin_motion(MotionAxis axis, Direction direction, FollowerSide side, double base_speed_mps,
                    double last_velocity_mps = 0.0) noexcept;
  /// Later steps command 0 m/s until the next begin_motion(). RT safe.
  void end_motion() noexcept;

  /// The error of the current axis for `mean` (Eq. 5 or 6). RT safe.
  double error(const Wrench& mean) const noexcept;
  /// One action tick. RT safe.
  PiStep step(const Wrench& mean) noexcept;
  /// As step(), on a drive error given directly (N·m, Eq. 5's convention) in place of this
  /// wrist's own E_D: the steering law's along-track error E_A = (E_D,F + E_D,L)/2 of both wrists
  /// (formation_steering.h). Holds, as step() does, when `mean` or `drive_error_nm` is not finite.
  PiStep step_on_drive_error(const Wrench& mean, double drive_error_nm) noexcept;

  MotionAxis axis() const noexcept { return axis_; }
  int sign() const noexcept { return active().sign(); }
  bool in_motion() const noexcept { return active().in_motion(); }
  double lever_arm_m() const noexcept { return lever_arm_m_; }
  const PiVelocityLaw& drive_law() const noexcept { return drive_; }
  const PiVelocityLaw& crab_law() const noexcept { return crab_; }

 private:
  const PiVelocityLaw& active() const noexcept { return axis_ == MotionAxis::kDrive ? drive_ : crab_; }
  PiVelocityLaw& active() noexcept { return axis_ == MotionAxis::kDrive ? drive_ : crab_; }

  PiVelocityLaw drive_;
  PiVelocityLaw crab_;
  double lever_arm_m_;
  MotionAxis axis_ = MotionAxis::kDrive;
  FormationReference reference_;
  bool has_reference_ = false;
};

}  // namespace rcc::core
