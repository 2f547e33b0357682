// The follower's settle after a team turn (formation_settle.h): the sign on either side, the
// speed limit, the deadband held for hold_ticks ticks, a NaN error, which turns are settled, and
// the loop on an ideal
// plant (a lead δ twisting the wrists by k·δ) settling inside the deadband.
#include "rcc/core/formation_settle.h"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

namespace rcc::core {
namespace {

SettleConfig enabled_config() {
  SettleConfig c;
  c.duration_max_s = 10.0;
  return c;
}

TEST(FormationSettleTest, AFollowerAheadBacksOnEitherSide) {
  FormationSettle dut(enabled_config());
  // Ahead on the right twists its wrist T_Z > 0 (E_A > 0); ahead on the left, T_Z < 0.
  EXPECT_LT(dut.step(FollowerSide::kRight, +0.2).vx_mps, 0.0);
  EXPECT_LT(dut.step(FollowerSide::kLeft, -0.2).vx_mps, 0.0);
  EXPECT_GT(dut.step(FollowerSide::kRight, -0.2).vx_mps, 0.0) << "behind: drives up";
  EXPECT_DOUBLE_EQ(dut.step(FollowerSide::kLeft, +0.2).vx_mps, 0.02 * 0.2);
}

TEST(FormationSettleTest, TheSpeedIsLimited) {
  FormationSettle dut(enabled_config());
  EXPECT_DOUBLE_EQ(dut.step(FollowerSide::kLeft, 5.0).vx_mps, 0.01);
  EXPECT_DOUBLE_EQ(dut.step(FollowerSide::kLeft, -5.0).vx_mps, -0.01);
}

TEST(FormationSettleTest, SettledOnlyAfterHoldTicksInARowInsideTheDeadband) {
  FormationSettle dut(enabled_config());  // deadband 0.03 N·m, 3 ticks
  EXPECT_FALSE(dut.step(FollowerSide::kRight, 0.01).settled);
  EXPECT_FALSE(dut.step(FollowerSide::kRight, -0.02).settled);
  EXPECT_FALSE(dut.step(FollowerSide::kRight, 0.05).settled) << "out of the band: the count restarts";
  EXPECT_FALSE(dut.step(FollowerSide::kRight, 0.0).settled);
  EXPECT_FALSE(dut.step(FollowerSide::kRight, 0.0).settled);
  const SettleStep third = dut.step(FollowerSide::kRight, 0.0);
  EXPECT_TRUE(third.settled);
  EXPECT_EQ(third.vx_mps, 0.0);
  dut.begin();
  EXPECT_FALSE(dut.step(FollowerSide::kRight, 0.0).settled) << "begin() starts the count again";
}

TEST(FormationSettleTest, AnUnknownErrorStandsStillAndIsNotSettled) {
  FormationSettle dut(enabled_config());
  dut.step(FollowerSide::kRight, 0.0);
  dut.step(FollowerSide::kRight, 0.0);
  const SettleStep nan = dut.step(FollowerSide::kRight, std::numeric_limits<double>::quiet_NaN());
  EXPECT_EQ(nan.vx_mps, 0.0);
  EXPECT_FALSE(nan.settled);
  EXPECT_FALSE(dut.step(FollowerSide::kRight, 0.0).settled) << "the NaN restarted the count";
}

TEST(FormationSettleTest, ByDefaultOnlyTurnsOfThirtyDegreesOrMoreAreSettled) {
  const FormationSettle by_default{SettleConfig{}};
  EXPECT_TRUE(by_default.follows(M_PI / 2.0));
  EXPECT_TRUE(by_default.follows(-M_PI));
  EXPECT_TRUE(by_default.follows(-0.53)) << "30.4°, either sign";
  EXPECT_FALSE(by_default.follows(0.26)) << "15°: an alignment's Eq. 2 turn";
  SettleConfig off;
  off.duration_max_s = 0.0;
  EXPECT_FALSE(FormationSettle(off).follows(M_PI)) << "duration 0: no settle at any angle";
}

TEST(FormationSettleTest, AnIdealPlantSettlesALeadOfSevenMillimetresInsideTheDeadband) {
  // Right follower, lead δ: E_A = k·δ with k = 50 N·m/m (0.5 N·m per cm); 10 Hz ticks.
  FormationSettle dut(enabled_config());
  double lead_m = 0.0075;
  int ticks = 0;
  for (; ticks < 100; ++ticks) {
    const SettleStep s = dut.step(FollowerSide::kRight, 50.0 * lead_m);
    if (s.settled) break;
    lead_m += s.vx_mps * 0.1;
  }
  EXPECT_LT(ticks, 60) << "settled within 6 s";
  EXPECT_LT(std::abs(lead_m), 0.03 / 50.0 + 1e-12) << "inside the deadband's 0.6 mm";
}

}  // namespace
}  // namespace rcc::core
