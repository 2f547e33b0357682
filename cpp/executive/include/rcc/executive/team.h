// The two rovers as the steps of a motion act on them (control_loop.h, ft_sampling.h,
// action_tick.h): their stacks, the plant they command and the telemetry rings the I/O thread
// drains, and what a safety trip does at once.
//
// RT safe: no allocation, no blocking (telemetry pushes drop when a ring is full).
#pragma once

#include <array>
#include <cstdint>

#include "rcc/core/plant.h"
#include "rcc/executive/motion.h"
#include "rcc/executive/rover_stack.h"
#include "rcc/executive/telemetry.h"

namespace rcc::executive {

struct Team {
  core::Plant& plant;
  std::array<RoverStack, core::kRoverCount>& stacks;
  Telemetry& telemetry;

  RoverStack& stack(core::RoverId id) { return stacks[static_cast<std::size_t>(id)]; }
};

/// `stack`'s monitor tripped at now_s, in action tick `tick`: its wheels stop at once; the
/// outcome records the tick of its trip and, for the first rover to trip, the rover and the
/// time; the safety event goes to telemetry and the I/O thread is woken.
void stop_on_trip(Team& team, const RoverStack& stack, double now_s, int64_t tick,
                  MotionOutcome& outcome) noexcept;

/// Both rovers' wheels to zero velocity, SRR first.
void stop_both(Team& team) noexcept;

}  // namespace rcc::executive
