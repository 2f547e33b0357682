// The F/T sampling step of a motion (see ft_sampling.h).
#include "rcc/executive/ft_sampling.h"

namespace rcc::executive {

void WrenchBatcher::add(core::RoverId rover, int64_t sample_index, double now_s,
                        const core::Wrench& sample, bool closes_tick, bool publish,
                        Telemetry& telemetry) noexcept {
  WrenchBatchRecord& batch = batches_[static_cast<std::size_t>(rover)];
  if (batch.n == 0) {
    batch.rover = static_cast<int8_t>(rover);
    batch.first_sample_index = sample_index;
  }
  const auto i = static_cast<std::size_t>(batch.n);
  batch.utime[i] = to_utime(now_s);
  batch.wrench[i] = WrenchValues::of(sample);
  batch.saturated[i] = false;
  ++batch.n;
  if (closes_tick || batch.n == WrenchBatchRecord::kMaxSamples) {
    if (publish) telemetry.wrenches.try_push(batch);
    batch.n = 0;
  }
}

void WrenchBatcher::clear() noexcept {
  for (auto& batch : batches_) batch.n = 0;
}

void sample_ft(Team& team, core::FaultSchedule& faults, const FtPeriod& period, FtSinks sinks) noexcept {
  for (auto& stack : team.stacks) {
    core::Wrench sample = team.plant.read_wrench(stack.id());
    const bool present = faults.apply_ft(static_cast<int>(stack.id()), period.now_s, sample);
    if (present) {
      sinks.batches.add(stack.id(), period.sample_index, period.now_s, sample, period.closes_tick,
                        sinks.publish_wrenches, team.telemetry);
      sinks.statistics.add_raw(stack.id(), sample, stack.reference());
    }
    if (present ? stack.on_ft_sample(sample) : stack.on_ft_missing()) {
      stop_on_trip(team, stack, period.now_s, period.tick, sinks.outcome);
    }
  }
}

}  // namespace rcc::executive
