// The follower's settle after a team turn (formation_settle.h): the signs on either side (lead and
// spacing), the speed limit, the deadbands held for hold_ticks ticks, a NaN error, which turns are
// settled, and the loop on an ideal plant (a lead δ twisting the wrists by k·δ, a spacing error
// loading them) settling inside the deadbands.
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
  EXPECT_LT(dut.step(FollowerSide::kRight, +0.2, 0.0).vx_mps, 0.0);
  EXPECT_LT(dut.step(FollowerSide::kLeft, -0.2, 0.0).vx_mps, 0.0);
  EXPECT_GT(dut.step(FollowerSide::kRight, -0.2, 0.0).vx_mps, 0.0) << "behind: drives up";
  EXPECT_DOUBLE_EQ(dut.step(FollowerSide::kLeft, +0.2, 0.0).vx_mps, 0.02 * 0.2);
}

TEST(FormationSettleTest, AFollowerLoadedAlongTheBeamMovesAlongTheLoadOnEitherSide) {
  FormationSettle dut(enabled_config());
  // E_S = F_Y − F_Y0 > 0: the beam pulls the gripper toward +y; moving there relieves it.
  EXPECT_DOUBLE_EQ(dut.step(FollowerSide::kRight, 0.0, +4.0).vy_mps, 8.5e-4 * 4.0);
  EXPECT_DOUBLE_EQ(dut.step(FollowerSide::kLeft, 0.0, +4.0).vy_mps, 8.5e-4 * 4.0);
  EXPECT_LT(dut.step(FollowerSide::kLeft, 0.0, -4.0).vy_mps, 0.0);
  EXPECT_EQ(dut.step(FollowerSide::kLeft, 0.0, -4.0).vx_mps, 0.0) << "no lead: no drive";
}

TEST(FormationSettleTest, TheSpeedLimitKeepsTheDirection) {
  FormationSettle dut(enabled_config());
  const SettleStep s = dut.step(FollowerSide::kLeft, 1.0, 40.0);  // asks 0.02 and 0.034 m/s
  EXPECT_NEAR(std::hypot(s.vx_mps, s.vy_mps), 0.01, 1e-12);
  EXPECT_NEAR(s.vy_mps / s.vx_mps, (8.5e-4 * 40.0) / (0.02 * 1.0), 1e-9);
}

TEST(FormationSettleTest, SettledOnlyWithBothErrorsInsideTheirDeadbands) {
  FormationSettle dut(enabled_config());  // 0.03 N·m and 1 N, 3 ticks
  for (int i = 0; i < 5; ++i) EXPECT_FALSE(dut.step(FollowerSide::kRight, 0.0, 1.5).settled) << "spacing out";
  EXPECT_FALSE(dut.step(FollowerSide::kRight, 0.0, std::numeric_limits<double>::quiet_NaN()).settled);
  EXPECT_EQ(dut.step(FollowerSide::kRight, 0.0, std::numeric_limits<double>::quiet_NaN()).vy_mps, 0.0);
  EXPECT_FALSE(dut.step(FollowerSide::kRight, 0.0, 0.5).settled);
  EXPECT_FALSE(dut.step(FollowerSide::kRight, 0.02, -0.9).settled);
  EXPECT_TRUE(dut.step(FollowerSide::kRight, -0.02, 0.0).settled);
}

TEST(FormationSettleTest, TheSpeedIsLimited) {
  FormationSettle dut(enabled_config());
  EXPECT_DOUBLE_EQ(dut.step(FollowerSide::kLeft, 5.0, 0.0).vx_mps, 0.01);
  EXPECT_DOUBLE_EQ(dut.step(FollowerSide::kLeft, -5.0, 0.0).vx_mps, -0.01);
}

TEST(FormationSettleTest, SettledOnlyAfterHoldTicksInARowInsideTheDeadband) {
  FormationSettle dut(enabled_config());  // deadband 0.03 N·m, 3 ticks
  EXPECT_FALSE(dut.step(FollowerSide::kRight, 0.01, 0.0).settled);
  EXPECT_FALSE(dut.step(FollowerSide::kRight, -0.02, 0.0).settled);
  EXPECT_FALSE(dut.step(FollowerSide::kRight, 0.05, 0.0).settled) << "out of the band: the count restarts";
  EXPECT_FALSE(dut.step(FollowerSide::kRight, 0.0, 0.0).settled);
  EXPECT_FALSE(dut.step(FollowerSide::kRight, 0.0, 0.0).settled);
  const SettleStep third = dut.step(FollowerSide::kRight, 0.0, 0.0);
  EXPECT_TRUE(third.settled);
  EXPECT_EQ(third.vx_mps, 0.0);
  dut.begin();
  EXPECT_FALSE(dut.step(FollowerSide::kRight, 0.0, 0.0).settled) << "begin() starts the count again";
}

TEST(FormationSettleTest, AnUnknownErrorStandsStillAndIsNotSettled) {
  FormationSettle dut(enabled_config());
  dut.step(FollowerSide::kRight, 0.0, 0.0);
  dut.step(FollowerSide::kRight, 0.0, 0.0);
  const SettleStep nan = dut.step(FollowerSide::kRight, std::numeric_limits<double>::quiet_NaN(), 0.0);
  EXPECT_EQ(nan.vx_mps, 0.0);
  EXPECT_FALSE(nan.settled);
  EXPECT_FALSE(dut.step(FollowerSide::kRight, 0.0, 0.0).settled) << "the NaN restarted the count";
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

TEST(FormationSettleTest, AnIdealPlantSettlesLeadAndSpacingTogetherOnOneHeading) {
  // Left follower, lead δ and spacing error d: E_A = −k_A·δ (0.5 N·m per cm, a left follower
  // ahead twists T_Z < 0), E_S = −k_S·d (k_S = 1,175 N/m); 10 Hz ticks.
  FormationSettle dut(enabled_config());
  double lead_m = 0.004, spacing_m = 0.006;
  double first_heading = std::nan("");
  double heading_change = 0.0;
  int ticks = 0;
  for (; ticks < 100; ++ticks) {
    const SettleStep s = dut.step(FollowerSide::kLeft, -50.0 * lead_m, -1175.0 * spacing_m);
    if (s.settled) break;
    const double heading = std::atan2(s.vy_mps, s.vx_mps);
    if (std::isnan(first_heading)) first_heading = heading;
    heading_change = std::max(heading_change, std::abs(heading - first_heading));
    lead_m += s.vx_mps * 0.1;
    spacing_m += s.vy_mps * 0.1;
  }
  EXPECT_LT(ticks, 60) << "settled within 6 s";
  EXPECT_LT(std::abs(lead_m), 0.03 / 50.0 + 1e-12);
  EXPECT_LT(std::abs(spacing_m), 1.0 / 1175.0 + 1e-12) << "inside the 1 N deadband's 0.85 mm";
  EXPECT_LT(heading_change, 0.02) << "equal time constants: the wheels keep their steer angle";
}

TEST(FormationSettleTest, AnIdealPlantSettlesALeadOfSevenMillimetresInsideTheDeadband) {
  // Right follower, lead δ: E_A = k·δ with k = 50 N·m/m (0.5 N·m per cm); 10 Hz ticks.
  FormationSettle dut(enabled_config());
  double lead_m = 0.0075;
  int ticks = 0;
  for (; ticks < 100; ++ticks) {
    const SettleStep s = dut.step(FollowerSide::kRight, 50.0 * lead_m, 0.0);
    if (s.settled) break;
    lead_m += s.vx_mps * 0.1;
  }
  EXPECT_LT(ticks, 60) << "settled within 6 s";
  EXPECT_LT(std::abs(lead_m), 0.03 / 50.0 + 1e-12) << "inside the deadband's 0.6 mm";
}

}  // namespace
}  // namespace rcc::core
