// The follower's settle after a team turn (see formation_settle.h).
#include "rcc/core/formation_settle.h"

#include <algorithm>
#include <cmath>

namespace rcc::core {

SettleStep FormationSettle::step(FollowerSide side, double along_nm, double spacing_n) noexcept {
  SettleStep out;
  if (!std::isfinite(along_nm) || !std::isfinite(spacing_n)) {
    within_ticks_ = 0;
    return out;
  }
  const bool within = std::abs(along_nm) <= config_.along_deadband_nm &&
                      std::abs(spacing_n) <= config_.spacing_deadband_n;
  within_ticks_ = within ? within_ticks_ + 1 : 0;
  out.settled = within_ticks_ >= config_.hold_ticks;
  if (out.settled) return out;
  const double sigma = side == FollowerSide::kLeft ? 1.0 : -1.0;
  out.vx_mps = sigma * config_.along_gain_mps_per_nm * along_nm;
  out.vy_mps = config_.spacing_gain_mps_per_n * spacing_n;
  const double speed = std::hypot(out.vx_mps, out.vy_mps);
  if (speed > config_.max_speed_mps) {
    const double scale = config_.max_speed_mps / speed;
    out.vx_mps *= scale;
    out.vy_mps *= scale;
  }
  return out;
}

}  // namespace rcc::core
