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

Lockstep make() { return Lockstep(/*lead_s=*/0.25, /*liveness_timeout_s=*/5.0, /*watchdog_timeout_s=*/0.3); }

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

}  // namespace
}  // namespace rcc::executive
