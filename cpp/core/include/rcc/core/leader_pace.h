// The leader's pace under the steering law: the leader of a steered drive or team turn (not a
// crab: its leader's wrist carries the crab's own lateral load) slows while its own wrist is loaded, so that a follower that cannot keep up (its wheels slip,
// or still steer to the motion's direction) is waited for instead of dragged (docs/steering.md).
//
//   g = clamp(1 − (|E_D,L| − T_on) / T_span, g_min, 1),      v_L = g · v_profile
//
// E_D,L = T_Z − T_Z0 − l·F_Y is the leader's own Eq. 5 drive error (N·m) of its averaged wrench:
// the follower behind or ahead of it, or yawed against it, twists the leader's wrist. Below T_on
// (start_nm) the leader runs its profile (g = 1); from T_on + T_span on it creeps at g_min
// (min_fraction, > 0 so that a load nobody can relieve still ends in the motion's own stop or
// timeout, never a leader parked forever). In a team turn the follower runs the leader's
// commanded speed (rover_stack.h), so both slow together and the along-arc channel closes the
// lag at a lower speed.
//
// Stability: g only scales the leader's speed down, never reverses it, and depends on the
// leader's own wrist alone; the follower's loops (the speed law and the steering channels) see
// a slower leader as a smaller disturbance. With the leader's speed error δv = (1 − g)·v and the
// follower closing the gap, E_D,L falls, g rises back to 1: a single monotone loop, no integrator.
//
// A non-finite E_D,L (no averaged wrench yet) gives g = 1: the safety monitor stops the rover on
// the samples that made it.
//
// Pure and RT safe: no allocation, no state.
#pragma once

#include <algorithm>
#include <cmath>

#include "rcc/core/steering_config.h"

namespace rcc::core {

/// The leader's speed fraction g in [min_fraction, 1] for its own drive error E_D,L (N·m).
inline double leader_pace_fraction(double leader_drive_error_nm, const LeaderPaceConfig& c) noexcept {
  if (!std::isfinite(leader_drive_error_nm)) return 1.0;
  const double over = std::abs(leader_drive_error_nm) - c.start_nm;
  if (over <= 0.0) return 1.0;
  return std::clamp(1.0 - over / c.span_nm, c.min_fraction, 1.0);
}

}  // namespace rcc::core
