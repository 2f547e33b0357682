// The follower's settle after a team turn (see formation_settle.h).
#include "rcc/core/formation_settle.h"

#include <algorithm>
#include <cmath>

namespace rcc::core {

SettleStep FormationSettle::step(FollowerSide side, double along_nm) noexcept {
  SettleStep out;
  if (!std::isfinite(along_nm)) {
    within_ticks_ = 0;
    return out;
  }
  within_ticks_ = std::abs(along_nm) <= config_.along_deadband_nm ? within_ticks_ + 1 : 0;
  out.settled = within_ticks_ >= config_.hold_ticks;
  if (out.settled) return out;
  const double sigma = side == FollowerSide::kLeft ? 1.0 : -1.0;
  out.vx_mps = std::clamp(sigma * config_.along_gain_mps_per_nm * along_nm,
                          -config_.max_speed_mps, config_.max_speed_mps);
  return out;
}

}  // namespace rcc::core
