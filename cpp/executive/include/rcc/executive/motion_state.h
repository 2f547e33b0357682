// What one motion carries from F/T period to F/T period while ControlLoop::run executes it
// (control_loop.h): the outcome being filled in, the leader's action as it is sent, when the
// motion times out, how the world keeps pace with the supervisor, and each rover's progress
// towards the end. Plain data, fixed size: RT safe.
#pragma once

#include <array>

#include "rcc/core/plant.h"
#include "rcc/executive/motion.h"

namespace rcc::executive {

struct MotionState {
  MotionOutcome outcome;
  TeamAction action;             // the leader's, sent every tick (action_tick.h)
  double deadline_s = 0.0;       // simulated time past which the motion has timed out
  bool lockstepped = false;      // --fast: the world waits for the supervisor (lockstep.h)
  bool supervisor_dead = false;  // --fast: declared dead by the liveness timeout
  std::array<int, core::kRoverCount> rest_ticks{};  // consecutive ticks below the rest speed
  std::array<bool, core::kRoverCount> done{};       // the rover has finished the motion
  double end_time_s = -1.0;      // when the motion ended (the world settles a little longer)
  double leader_decel_s = -1.0;  // when the leader began to decelerate (statistics window)
};

}  // namespace rcc::executive
