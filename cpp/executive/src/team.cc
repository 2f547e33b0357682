// What a safety trip does at once (see team.h).
#include "rcc/executive/team.h"

namespace rcc::executive {

void stop_on_trip(Team& team, const RoverStack& stack, double now_s, int64_t tick,
                  MotionOutcome& outcome) noexcept {
  team.plant.command_body_velocity(stack.id(), core::BodyVelocityCommand{});  // stop at once
  const int r = static_cast<int>(stack.id());
  outcome.trip_tick[static_cast<std::size_t>(r)] = tick;
  if (outcome.first_tripped_rover < 0) {
    outcome.first_tripped_rover = r;
    outcome.first_trip_time_s = now_s;
  }
  team.telemetry.safety.try_push(SafetyRecord{to_utime(now_s), static_cast<int8_t>(r), stack.trip()});
  team.telemetry.pushed();
}

void stop_both(Team& team) noexcept {
  for (auto& stack : team.stacks) team.plant.command_body_velocity(stack.id(), core::BodyVelocityCommand{});
}

}  // namespace rcc::executive
