// The action tick: the link exchange both ways, each stack's tick in rover order with its wheel
// command, status and statistics, an injected link outage, and when each rover is done.
#include "rcc/executive/action_tick.h"

#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "fake_plant.h"
#include "rover_ids.h"

namespace rcc::executive {
namespace {

using testing::kSrr;
using testing::kSrr2k;
constexpr double kTickS = 0.1;

class ActionTickTest : public ::testing::Test {
 protected:
  void SetUp() override {
    stacks[0].set_role(Role::kLeader);
    stacks[1].set_role(Role::kFollower);
    motion.action.motion_id = 1;
    motion.action.request.kind = MotionKind::kDrive;
    motion.action.request.distance_m = 0.2;
    motion.action.request.base_speed_mps = 0.02;
    motion.action.request.leader_delay_s = 0.0;
    motion.action.request.velocity_control = false;
    for (auto& stack : stacks) stack.begin(1, plant.odometry(stack.id()));
    plant.take_calls();
  }
  /// The next tick, its time one action period after the last.
  void tick() {
    ++ticks;
    plant.time = kTickS * static_cast<double>(ticks);
    dut.run(team, radio, faults, kSrr, plant.time, ticks, statistics, motion);
  }

  config::RccConfig config;
  testing::FakePlant plant;
  std::array<RoverStack, core::kRoverCount> stacks{RoverStack(kSrr, config, BelievedGeometry{}),
                                                   RoverStack(kSrr2k, config, BelievedGeometry{})};
  Telemetry telemetry;
  Team team{plant, stacks, telemetry};
  InterRoverLink link{config.link, 1};
  FollowerNoticeLink notices{config.link, 1};
  TeamRadio radio{link, notices};
  core::FaultSchedule faults{config.faults, 1};
  WrenchStatistics statistics{64};
  MotionState motion;
  ActionTick dut{config};
  int64_t ticks = 0;
};

TEST_F(ActionTickTest, BothRoversSendEveryTickAndTheFollowerActsOnTheDeliveredAction) {
  tick();
  EXPECT_EQ(link.sent(), 1);
  EXPECT_EQ(notices.sent(), 1);
  EXPECT_DOUBLE_EQ(motion.action.sent_s, 0.1);
  EXPECT_EQ(plant.commanded[1].vx_mps, 0.0) << "nothing delivered yet (link.latency_s)";
  EXPECT_GT(plant.commanded[0].vx_mps, 0.0) << "the leader runs its own action";
  tick();
  EXPECT_GT(plant.commanded[1].vx_mps, 0.0) << "the first action arrived";
  EXPECT_EQ(link.sent(), 2);
}

TEST_F(ActionTickTest, TheFollowersNoticeTellsTheLeaderWhenItsWheelsRoll) {
  motion.action.request.velocity_control = true;
  motion.action.request.formation_law = core::FormationLaw::kSteering;
  motion.action.request.leader_delay_s = 0.5;
  for (int i = 0; i < 50 && plant.commanded[0].vx_mps == 0.0; ++i) {
    tick();
    for (std::size_t r = 0; r < plant.wheels.size(); ++r) {  // the wheels roll over the tick
      plant.wheels[r].x_m += plant.commanded[r].vx_mps * kTickS;
    }
  }
  ASSERT_TRUE(stacks[1].rolling());
  ASSERT_FALSE(std::isnan(motion.action.follower_rolling_s)) << "the notice carried the follower's rolling";
  EXPECT_GT(motion.action.follower_rolling_s, motion.action.sync_time_s);
  EXPECT_GE(plant.time + 1e-9, motion.action.follower_rolling_s) << "the leader started before the follower rolled";
  EXPECT_GT(plant.commanded[0].vx_mps, 0.0) << "the leader started";
}

TEST_F(ActionTickTest, EachStackTicksInRoverOrderOnItsOwnOdometry) {
  tick();
  const std::vector<std::string> calls = plant.take_calls();
  ASSERT_EQ(calls.size(), 4u);
  EXPECT_EQ(calls[0], "odometry srr");
  EXPECT_EQ(calls[1].rfind("command srr ", 0), 0u) << calls[1];
  EXPECT_EQ(calls[2], "odometry srr2k");
  EXPECT_EQ(calls[3].rfind("command srr2k ", 0), 0u) << calls[3];
}

TEST_F(ActionTickTest, StatusesGoToTelemetryAndEachTickClosesTheStatistics) {
  tick();
  RoverStatusRecord status;
  ASSERT_TRUE(telemetry.statuses.try_pop(status));
  EXPECT_EQ(status.rover, 0);
  EXPECT_EQ(status.utime, 100000);
  ASSERT_TRUE(telemetry.statuses.try_pop(status));
  EXPECT_EQ(status.rover, 1);
  EXPECT_EQ(statistics.ticks(kSrr).size(), 1u);
  EXPECT_EQ(statistics.ticks(kSrr2k).size(), 1u);

  config.motion.telemetry = false;
  const ActionTick quiet(config);
  quiet.run(team, radio, faults, kSrr, 0.2, 2, statistics, motion);
  EXPECT_FALSE(telemetry.statuses.try_pop(status));
  EXPECT_EQ(statistics.ticks(kSrr).size(), 2u);
}

TEST_F(ActionTickTest, AnInjectedOutageLosesBothDirections) {
  ASSERT_TRUE(faults.add(core::FaultSpec{core::FaultKind::kLinkOutage, -1, 0.0, 10.0, 0.0}));
  tick();
  tick();
  EXPECT_EQ(link.lost(), 2);
  EXPECT_EQ(notices.lost(), 2);
  EXPECT_EQ(plant.commanded[1].vx_mps, 0.0) << "the follower never heard the action";
}

TEST_F(ActionTickTest, TheFollowersClockRunsWithItsOffsetAndDrift) {
  config.link.clock_offset_s = 0.01;
  config.link.clock_drift_ppm = 100.0;
  const ActionTick drifting(config);
  EXPECT_DOUBLE_EQ(drifting.follower_clock_s(10.0), 10.0 + 0.01 + 100.0 * 1e-6 * 10.0);
  EXPECT_EQ(dut.follower_clock_s(10.0), 10.0);
}

TEST_F(ActionTickTest, AfterATripTheOtherRoverIsDoneOnceAtRestForTenTicks) {
  core::Wrench over;
  over.torque_nm.z() = config.safety.max_torque_z_nm + 1.0;
  for (int i = 0; i < config.safety.sustain_samples; ++i) {
    over.force_n.x() = 1e-6 * i;
    stacks[1].on_ft_sample(over);
  }
  ASSERT_TRUE(stacks[1].tripped());
  // The leader waits for its start and never hears of the trip (the radio is down): the beam
  // would stop it; here it rests.
  motion.action.request.leader_delay_s = 100.0;
  ASSERT_TRUE(faults.add(core::FaultSpec{core::FaultKind::kLinkOutage, -1, 0.0, 100.0, 0.0}));
  for (int i = 1; i < ActionTick::kRestTicks; ++i) tick();
  EXPECT_TRUE(motion.done[1]) << "the tripped rover has finished";
  EXPECT_FALSE(motion.done[0]) << "nine ticks at rest";
  tick();
  EXPECT_EQ(motion.rest_ticks[0], ActionTick::kRestTicks);
  EXPECT_TRUE(motion.done[0]);
  EXPECT_FALSE(stacks[0].tripped()) << "done through the beam, never told";
}

}  // namespace
}  // namespace rcc::executive
