// The F/T sampling step of a motion, once per F/T period after that period's physics steps:
// for each rover, SRR first,
//   1. read its sample (the plant draws the sensor's noise in read_wrench: one call per rover
//      per period, in this order);
//   2. apply the injected F/T faults (fault_schedule.h; a dropout leaves no sample);
//   3. a present sample joins the rover's wrench batch for telemetry (pushed when the sample
//      closes the action tick or fills the batch) and the tick's raw statistics
//      (wrench_statistics.h);
//   4. safety: the sample through the rover's monitor, or a missing one counted towards the
//      stale-sensor limit; a trip stops that rover at once (team.h, stop_on_trip).
//
// RT safe: no allocation, no blocking.
#pragma once

#include <array>
#include <cstdint>

#include "rcc/core/fault_schedule.h"
#include "rcc/core/wrench.h"
#include "rcc/executive/motion.h"
#include "rcc/executive/team.h"
#include "rcc/executive/telemetry.h"
#include "rcc/executive/wrench_statistics.h"

namespace rcc::executive {

/// Each rover's F/T samples, batched into WrenchBatchRecords for the I/O thread.
class WrenchBatcher {
 public:
  /// Adds `rover`'s sample taken at now_s, the `sample_index`th F/T period of the world. The
  /// batch goes to `telemetry` (when `publish`) and starts afresh once it closes the tick
  /// (`closes_tick`) or holds WrenchBatchRecord::kMaxSamples samples.
  void add(core::RoverId rover, int64_t sample_index, double now_s, const core::Wrench& sample,
           bool closes_tick, bool publish, Telemetry& telemetry) noexcept;
  /// A new world: partial batches are dropped.
  void clear() noexcept;
  const WrenchBatchRecord& batch(core::RoverId rover) const noexcept {
    return batches_[static_cast<std::size_t>(rover)];
  }

 private:
  std::array<WrenchBatchRecord, core::kRoverCount> batches_{};
};

/// One F/T period of a motion.
struct FtPeriod {
  int64_t sample_index = 0;  // F/T periods of this world so far, this one included
  double now_s = 0.0;        // simulated time
  bool closes_tick = false;  // this period's sample is the action tick's last
  int64_t tick = 0;          // action ticks of this world so far (a trip's tick)
};

/// What the step writes to: the batches, the statistics and the motion's outcome (trips).
struct FtSinks {
  WrenchBatcher& batches;
  bool publish_wrenches;     // motion.telemetry
  WrenchStatistics& statistics;
  MotionOutcome& outcome;
};

void sample_ft(Team& team, core::FaultSchedule& faults, const FtPeriod& period, FtSinks sinks) noexcept;

}  // namespace rcc::executive
