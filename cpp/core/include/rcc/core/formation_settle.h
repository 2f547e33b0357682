// The follower's settle after a team turn under the steering law (control.steering.settle).
//
// A turn ends when the leader reaches its angle; the follower's along-arc error at that moment
// (its lead or lag on the arc, E_A = (E_D,F + E_D,L)/2 as in formation_steering.h) stays in the
// formation, since the steering's corrections scale with the commanded speed and vanish at rest.
// With the leader at rest, the follower drives along its own x against it:
//   v_x = clamp(σ·K·E_A, ±v_max)       σ = +1 for a follower on the leader's left, −1 on the right
// (the sign of the turn's drive angle β: a follower ahead backs), and is settled once
// |E_A| <= deadband for hold_ticks action ticks in a row; the settle ends there, or after
// duration_max_s, whichever comes first. Only turns of at least min_turn_rad are settled: the lead
// a turn leaves grows with its angle, and below it stays near the deadband. An unknown E_A (NaN:
// the link has not delivered E_D,L) commands v_x = 0 and does not count as settled.
//
// Stability: a lead δ twists each wrist by k·δ (k ≈ 0.5 N·m per cm, world.wrist: the twist in
// series with the beam's lever), so δ̇ = −K·k·δ, time constant 1/(K·k) = 1 s at the default K, ten
// action ticks: the 10 Hz loop and the 20-sample average's 50 ms lag keep it well damped.
//
// RT safe: no allocation, no exceptions.
#pragma once

#include <cmath>

#include "rcc/core/correction_sign.h"
#include "rcc/core/steering_config.h"

namespace rcc::core {

struct SettleStep {
  double vx_mps = 0.0;     // the follower's body velocity command, m/s (x forward)
  bool settled = false;    // |E_A| within the deadband for hold_ticks ticks: the settle is done
};

class FormationSettle {
 public:
  explicit FormationSettle(const SettleConfig& config) noexcept : config_(config) {}
  bool enabled() const noexcept { return config_.duration_max_s > 0.0; }
  /// Whether a team turn of angle_rad (either sign) is followed by a settle: enabled and
  /// |angle_rad| >= min_turn_rad.
  bool follows(double angle_rad) const noexcept {
    return enabled() && std::abs(angle_rad) >= config_.min_turn_rad;
  }
  double duration_max_s() const noexcept { return config_.duration_max_s; }
  /// A new settle: no tick within the deadband yet.
  void begin() noexcept { within_ticks_ = 0; }
  /// One action tick with the along-arc error E_A (N·m).
  SettleStep step(FollowerSide side, double along_nm) noexcept;

 private:
  SettleConfig config_;
  int within_ticks_ = 0;
};

}  // namespace rcc::core
