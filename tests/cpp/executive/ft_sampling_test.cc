// The F/T sampling step: one read per rover per period (SRR first), the wrench batches for
// telemetry, the raw statistics, dropouts, and what a trip does at once.
#include "rcc/executive/ft_sampling.h"

#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "fake_plant.h"
#include "rover_ids.h"

namespace rcc::executive {
namespace {

using testing::kSrr;
using testing::kSrr2k;

class FtSamplingTest : public ::testing::Test {
 protected:
  /// The `index`th F/T period (at index × 5 ms) of action tick 3.
  void period(int64_t index, bool closes_tick, bool publish = true) {
    sample_ft(team, faults, FtPeriod{index, 0.005 * static_cast<double>(index), closes_tick, 3},
              FtSinks{batches, publish, statistics, outcome});
  }
  int pop_wrench_batches() {
    int n = 0;
    WrenchBatchRecord record;
    while (telemetry.wrenches.try_pop(record)) ++n;
    return n;
  }

  config::RccConfig config;
  testing::FakePlant plant;
  std::array<RoverStack, core::kRoverCount> stacks{RoverStack(kSrr, config, BelievedGeometry{}),
                                                   RoverStack(kSrr2k, config, BelievedGeometry{})};
  Telemetry telemetry;
  Team team{plant, stacks, telemetry};
  core::FaultSchedule faults{config.faults, 1};
  WrenchBatcher batches;
  WrenchStatistics statistics{64};
  MotionOutcome outcome;
};

TEST_F(FtSamplingTest, EachRoverIsReadOncePerPeriodSrrFirst) {
  period(1, false);
  EXPECT_EQ(plant.take_calls(), (std::vector<std::string>{"read_wrench srr", "read_wrench srr2k"}));
}

TEST_F(FtSamplingTest, ABatchGoesOutWhenItsSampleClosesTheTick) {
  period(7, false);
  period(8, true);
  WrenchBatchRecord record;
  ASSERT_TRUE(telemetry.wrenches.try_pop(record));
  EXPECT_EQ(record.rover, 0);
  EXPECT_EQ(record.n, 2);
  EXPECT_EQ(record.first_sample_index, 7);
  EXPECT_EQ(record.utime[0], 35000);
  EXPECT_EQ(record.utime[1], 40000);
  ASSERT_TRUE(telemetry.wrenches.try_pop(record));
  EXPECT_EQ(record.rover, 1);
  EXPECT_FALSE(telemetry.wrenches.try_pop(record));
  EXPECT_EQ(batches.batch(kSrr).n, 0) << "the next tick starts a new batch";
}

TEST_F(FtSamplingTest, WithoutTelemetryNothingIsPushedAndBatchesStillRestart) {
  period(1, true, /*publish=*/false);
  EXPECT_EQ(pop_wrench_batches(), 0);
  EXPECT_EQ(batches.batch(kSrr2k).n, 0);
}

TEST_F(FtSamplingTest, AFullBatchGoesOutBeforeTheTickEnds) {
  for (int i = 1; i <= WrenchBatchRecord::kMaxSamples; ++i) period(i, false);
  EXPECT_EQ(pop_wrench_batches(), 2);
}

TEST_F(FtSamplingTest, EveryPresentSampleJoinsTheTicksRawStatistics) {
  stacks[0].reset_safety();
  period(1, false);
  period(2, false);
  statistics.close_tick(kSrr, 0.01, stacks[0].mean(), stacks[0].reference(), 0.0);
  ASSERT_EQ(statistics.ticks(kSrr).size(), 1u);
  EXPECT_EQ(statistics.ticks(kSrr)[0].raw.n, 2);
}

TEST_F(FtSamplingTest, ADropoutLeavesNoSampleAndTheStaleSensorTrips) {
  ASSERT_TRUE(faults.add(core::FaultSpec{core::FaultKind::kFtDropout, 0, 0.0, 10.0, 0.0}));
  for (int i = 1; i <= config.safety.stale_samples; ++i) period(i, false);
  EXPECT_EQ(batches.batch(kSrr).n, 0) << "SRR's samples dropped out";
  EXPECT_EQ(batches.batch(kSrr2k).n, config.safety.stale_samples);
  EXPECT_TRUE(stacks[0].tripped());
  EXPECT_FALSE(stacks[1].tripped());
  EXPECT_EQ(outcome.first_tripped_rover, 0);
  EXPECT_EQ(outcome.trip_tick[0], 3);
  EXPECT_EQ(outcome.trip_tick[1], -1);
  SafetyRecord safety;
  ASSERT_TRUE(telemetry.safety.try_pop(safety));
  EXPECT_EQ(safety.rover, 0);
}

TEST_F(FtSamplingTest, ASustainedOverloadStopsThatRoverAtOnce) {
  plant.wrench[1].torque_nm.z() = config.safety.max_torque_z_nm + 1.0;
  for (int i = 1; i <= config.safety.sustain_samples; ++i) period(i, false);
  const std::vector<std::string> calls = plant.take_calls();
  ASSERT_FALSE(calls.empty());
  EXPECT_EQ(calls.back(), "command srr2k 0 0 0") << "the trip's sample is followed by the stop";
  int stops = 0;
  for (const std::string& call : calls) stops += call.rfind("command", 0) == 0 ? 1 : 0;
  EXPECT_EQ(stops, 1) << "SRR is not commanded";
  EXPECT_EQ(outcome.first_tripped_rover, 1);
  EXPECT_DOUBLE_EQ(outcome.first_trip_time_s, 0.005 * config.safety.sustain_samples);
}

}  // namespace
}  // namespace rcc::executive
