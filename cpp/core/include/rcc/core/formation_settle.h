// The follower's settle after a team turn under the steering law (control.steering.settle).
//
// A turn ends when the leader reaches its angle; the follower's errors at that moment stay in the
// formation, since the steering's corrections scale with the commanded speed and vanish at rest:
// its lead or lag on the arc (E_A = (E_D,F + E_D,L)/2 as in formation_steering.h) and the spacing
// along the beam (E_S = F_Y − F_Y0). With the leader at rest, the follower moves in its own frame
// against both:
//   v_x = σ·K_A·E_A      σ = +1 for a follower on the leader's left, −1 on the right (the sign of
//                        the turn's drive angle β: a follower ahead backs)
//   v_y = K_S·E_S        moving along F_Y relieves it, either side (the crab law's rule)
// scaled together to |v| <= v_max (the direction kept), and is settled once |E_A| and |E_S| are
// both within their deadbands for hold_ticks action ticks in a row; the settle ends there, or
// after duration_max_s, whichever comes first. Only turns of at least min_turn_rad are settled:
// the errors a turn leaves grow with its angle, and below it they stay near the deadbands. An
// unknown error (NaN: the link has not delivered E_D,L) commands v = 0 and does not count as
// settled.
//
// Stability: a lead δ twists each wrist by k_A·δ (k_A ≈ 0.5 N·m per cm, world.wrist: the twist in
// series with the beam's lever), so δ̇ = −K_A·k_A·δ; a spacing error δs loads both wrists by
// k_S·δs (k_S ≈ k_y/2 ≈ 1,175 N/m, the two lateral springs in series), so δṡ = −K_S·k_S·δs. At
// the defaults both time constants are 1 s, ten action ticks (the 10 Hz loop and the 20-sample
// average's 50 ms lag keep them well damped), and being equal they decay together: the velocity's
// direction, and so the wheels' steer angle, stays put through the settle.
//
// RT safe: no allocation, no exceptions.
#pragma once

#include <cmath>

#include "rcc/core/correction_sign.h"
#include "rcc/core/steering_config.h"

namespace rcc::core {

struct SettleStep {
  double vx_mps = 0.0;     // the follower's body velocity command, m/s (x forward, y left)
  double vy_mps = 0.0;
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
  /// A new settle: no tick within the deadbands yet.
  void begin() noexcept { within_ticks_ = 0; }
  /// One action tick with the along-arc error E_A (N·m) and the spacing error E_S (N).
  SettleStep step(FollowerSide side, double along_nm, double spacing_n) noexcept;

 private:
  SettleConfig config_;
  int within_ticks_ = 0;
};

}  // namespace rcc::core
