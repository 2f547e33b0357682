// The --fast lockstep's contract (lockstep.h): the world runs while its next step stays within the
// lead of the acknowledged time, asks once for a beacon past half the lead, waits beyond it, and
// declares the supervisor dead after the liveness timeout; acknowledgements never run ahead of
// the world and never go back (except at restart).
#include "rcc/executive/lockstep.h"

#include <gtest/gtest.h>

namespace rcc::executive {
namespace {

constexpr int64_t kStepUs = 2500;          // one F/T sample
constexpr int64_t kSecondNs = 1000000000;

// Beacon margin 0.125 s = half the lead (the clamp); TheBeaconMarginIsClampedToHalfTheLead checks
// a smaller one.
Lockstep make(double beacon_margin_s = 0.125) {
  return Lockstep(/*lead_s=*/0.25, /*liveness_timeout_s=*/5.0, /*watchdog_timeout_s=*/0.3, beacon_margin_s);
}

TEST(Lockstep, RunsWithinTheLeadAndWaitsBeyondIt) {
  Lockstep lockstep = make();
  lockstep.restart(1000000, 0);
  lockstep.set_world(1000000 + 250000 - kStepUs);  // the next step ends exactly at the lead
  EXPECT_EQ(lockstep.gate(kSecondNs, kStepUs), Lockstep::Gate::kRun);
  lockstep.set_world(1000000 + 250000);  // one more step would pass it
  EXPECT_EQ(lockstep.gate(kSecondNs, kStepUs), Lockstep::Gate::kWait);
  EXPECT_EQ(lockstep.waits(), 1);
  lockstep.acknowledge(1000000 + 100000);  // the echo arrives: the world may go on
  EXPECT_EQ(lockstep.gate(kSecondNs, kStepUs), Lockstep::Gate::kRun);
}

TEST(Lockstep, AsksForOneBeaconPerAcknowledgedTimePastHalfTheLead) {
  Lockstep lockstep = make();
  lockstep.restart(0, 0);
  lockstep.set_world(100000);  // 0.1 s ahead: under half the lead
  lockstep.gate(0, kStepUs);
  EXPECT_FALSE(lockstep.take_beacon_request());
  lockstep.set_world(130000);  // past half the lead
  lockstep.gate(0, kStepUs);
  EXPECT_TRUE(lockstep.take_beacon_request());
  lockstep.set_world(140000);
  lockstep.gate(0, kStepUs);
  EXPECT_FALSE(lockstep.take_beacon_request()) << "one beacon per acknowledged time";
  lockstep.acknowledge(10000);
  lockstep.gate(0, kStepUs);
  EXPECT_TRUE(lockstep.take_beacon_request()) << "a new acknowledged time, still behind: ask again";
}

TEST(Lockstep, TheBeaconGoesOutTheMarginBeforeTheBoundAndTheMarginIsAtMostHalfTheLead) {
  Lockstep near = make(/*beacon_margin_s=*/0.05);
  near.restart(0, 0);
  near.set_world(200000);  // exactly lead - margin ahead: not past it
  near.gate(0, kStepUs);
  EXPECT_FALSE(near.take_beacon_request());
  near.set_world(200001);
  near.gate(0, kStepUs);
  EXPECT_TRUE(near.take_beacon_request());

  Lockstep wide = make(/*beacon_margin_s=*/10.0);  // clamped to half the lead
  wide.restart(0, 0);
  wide.set_world(125000);
  wide.gate(0, kStepUs);
  EXPECT_FALSE(wide.take_beacon_request()) << "a margin over half the lead acts as half the lead";
  wide.set_world(125001);
  wide.gate(0, kStepUs);
  EXPECT_TRUE(wide.take_beacon_request());
}

TEST(Lockstep, AcknowledgementsAreClampedToTheWorldAndNeverGoBack) {
  Lockstep lockstep = make();
  lockstep.restart(0, 0);
  lockstep.set_world(50000);
  lockstep.acknowledge(900000000);  // a future the world has not reached
  EXPECT_EQ(lockstep.acknowledged_utime(), 50000);
  lockstep.acknowledge(20000);  // an older echo
  EXPECT_EQ(lockstep.acknowledged_utime(), 50000);
  lockstep.restart(1000, 0);  // a rebuilt world's clock starts again
  EXPECT_EQ(lockstep.acknowledged_utime(), 1000);
}

TEST(Lockstep, ASilentSupervisorIsDeclaredDeadOnlyAfterTheLivenessTimeoutWhileWaiting) {
  Lockstep lockstep = make();
  lockstep.restart(0, 0);
  lockstep.heartbeat_seen(1 * kSecondNs);
  lockstep.set_world(400000);
  EXPECT_EQ(lockstep.gate(5 * kSecondNs, kStepUs), Lockstep::Gate::kWait);
  EXPECT_EQ(lockstep.gate(6 * kSecondNs + 1, kStepUs), Lockstep::Gate::kDead);
  lockstep.heartbeat_seen(6 * kSecondNs);  // alive but behind: it waits again, never runs on
  EXPECT_EQ(lockstep.gate(6 * kSecondNs + 2, kStepUs), Lockstep::Gate::kWait);
}

TEST(Lockstep, TheSimTimeWatchdogCountsFromTheAcknowledgedTime) {
  Lockstep lockstep = make();
  lockstep.restart(0, 0);
  lockstep.set_world(300000);
  EXPECT_FALSE(lockstep.expired()) << "exactly at the watchdog does not count";
  lockstep.set_world(300001);
  EXPECT_TRUE(lockstep.expired());
  lockstep.acknowledge(300001);
  EXPECT_FALSE(lockstep.expired());
}

TEST(Lockstep, EveryBeaconRequestCallsTheHookOnce) {
  Lockstep lockstep = make();
  int calls = 0;
  lockstep.set_beacon_hook([](void* c) noexcept { ++*static_cast<int*>(c); }, &calls);
  lockstep.restart(0, 0);
  lockstep.set_world(100000);  // under half the lead: no beacon, no call
  lockstep.gate(0, kStepUs);
  EXPECT_EQ(calls, 0);
  lockstep.set_world(130000);
  lockstep.gate(0, kStepUs);
  lockstep.gate(0, kStepUs);  // the same acknowledged time: no second request
  EXPECT_EQ(calls, 1);
  lockstep.acknowledge(20000);
  lockstep.set_world(150000);
  lockstep.gate(0, kStepUs);  // a new acknowledged time, again past half the lead
  EXPECT_EQ(calls, 2);
}

}  // namespace
}  // namespace rcc::executive
