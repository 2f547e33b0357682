// The follower's controller end to end: references captured from the initial wrench, Eq. 5/6
// errors with T_FY, the Fig. 4 sign per case, and non-finite wrenches held.
#include "rcc/core/follower_velocity.h"

#include <limits>
#include <optional>

#include <gtest/gtest.h>

#include "regex_expect.h"
#include "test_numbers.h"

namespace rcc::core {
namespace {

using test_numbers::kTol;
using test_numbers::kVb;


Wrench follower_wrench(double f_y, double t_z) {
  Wrench w;
  w.force_n = {1.0, f_y, -25.0};
  w.torque_nm = {0.3, 0.2, t_z};
  return w;
}

class FollowerVelocityTest : public ::testing::Test {
 protected:
  void SetUp() override {
    config.lateral_force_lever_arm_m = 0.10;
    config.crab.max_step_cmps = 0.5;  // the crab cases below state a 0.5 cm/s step limit
    // The paper's gain values per N·m and per N, so the hand-computed velocities below stay
    // round; the lbf·in and lbf conversion of the defaults is pi_velocity_test's.
    config.drive.error_unit = kGainPerNewtonMetre;
    config.crab.error_unit = kGainPerNewton;
    dut.emplace(config);
    ASSERT_TRUE(dut->capture_reference(initial));
  }
  ControlConfig config;
  Wrench initial = follower_wrench(-6.0, 0.9);  // in formation, before the first motion
  std::optional<FollowerVelocityController> dut;
};

TEST_F(FollowerVelocityTest, CapturedFormationIsZeroErrorAndBaseSpeed) {
  ASSERT_TRUE(dut->begin_motion(MotionAxis::kDrive, Direction::kPositive, FollowerSide::kRight, kVb, kVb));
  EXPECT_NEAR(dut->error(initial), 0.0, kTol);
  EXPECT_NEAR(dut->step(initial).velocity_mps, kVb, kTol);
  ASSERT_TRUE(dut->begin_motion(MotionAxis::kCrab, Direction::kPositive, FollowerSide::kRight, kVb, kVb));
  EXPECT_NEAR(dut->error(initial), 0.0, kTol);
  EXPECT_NEAR(dut->step(initial).velocity_mps, kVb, kTol);
}

TEST_F(FollowerVelocityTest, ReferenceIsTheMisalignmentTorqueAndTheLateralForce) {
  EXPECT_NEAR(dut->reference().torque_z0_nm, 0.9 - 0.10 * -6.0, kTol);
  EXPECT_NEAR(dut->reference().force_y0_n, -6.0, kTol);
}

TEST_F(FollowerVelocityTest, RightFollowerAheadDrivingForwardSlowsDown) {
  // Follower ahead: T_Z up by 1 N·m with the lateral force unchanged: E_D = 1, V = 0.02 − 0.004.
  ASSERT_TRUE(dut->begin_motion(MotionAxis::kDrive, Direction::kPositive, FollowerSide::kRight, kVb, kVb));
  EXPECT_NEAR(dut->step(follower_wrench(-6.0, 1.9)).velocity_mps, 0.016, kTol);
}

TEST_F(FollowerVelocityTest, AGivenDriveErrorStepsAsTheWristsOwnWouldAndHoldsWhenNotFinite) {
  // E = 1 N·m given directly: the same step as a wrist whose own E_D is 1 (the case above).
  ASSERT_TRUE(dut->begin_motion(MotionAxis::kDrive, Direction::kPositive, FollowerSide::kRight, kVb, kVb));
  EXPECT_NEAR(dut->step_on_drive_error(follower_wrench(-6.0, 0.9), 1.0).velocity_mps, 0.016, kTol)
      << "the wrist's own E_D (0 here) is not what steps";
  const PiStep held = dut->step_on_drive_error(follower_wrench(-6.0, 0.9), std::numeric_limits<double>::quiet_NaN());
  EXPECT_EQ(held.status, PiStatus::kHeldNonFinite);
  EXPECT_NEAR(held.velocity_mps, 0.016, kTol) << "held at the last command";
  ASSERT_TRUE(dut->begin_motion(MotionAxis::kCrab, Direction::kPositive, FollowerSide::kRight, kVb, kVb));
  EXPECT_EQ(dut->step_on_drive_error(initial, 1.0).status, PiStatus::kHeldNonFinite)
      << "a drive error means nothing to a crab's law";
}

TEST_F(FollowerVelocityTest, FollowerAheadSlowsDownInAllFourDriveCases) {
  struct Case {
    Direction direction;
    FollowerSide side;
    double ahead_torque_sign;  // sign of T_Z − T_Z0 when the follower is ahead (Fig. 4)
  };
  const Case cases[] = {{Direction::kPositive, FollowerSide::kRight, +1.0},
                        {Direction::kNegative, FollowerSide::kRight, -1.0},
                        {Direction::kPositive, FollowerSide::kLeft, -1.0},
                        {Direction::kNegative, FollowerSide::kLeft, +1.0}};
  for (const Case& c : cases) {
    for (double ahead : {+1.0, -1.0}) {
      ASSERT_TRUE(dut->begin_motion(MotionAxis::kDrive, c.direction, c.side, kVb, kVb));
      const double t_z = 0.9 + ahead * c.ahead_torque_sign * 1.0;
      const double v = dut->step(follower_wrench(-6.0, t_z)).velocity_mps;
      EXPECT_NEAR(v, kVb - ahead * 0.004, kTol)
          << "direction " << static_cast<int>(c.direction) << " side " << static_cast<int>(c.side)
          << (ahead > 0 ? " ahead" : " behind");
    }
  }
}

TEST_F(FollowerVelocityTest, LateralForceTorqueIsNotTakenForMisalignment) {
  // F_Y up 5 N at the grasp point adds l·ΔF_Y = 0.5 N·m to T_Z: E_D stays 0.
  ASSERT_TRUE(dut->begin_motion(MotionAxis::kDrive, Direction::kPositive, FollowerSide::kRight, kVb, kVb));
  EXPECT_NEAR(dut->step(follower_wrench(-1.0, 1.4)).velocity_mps, kVb, kTol);
}

TEST_F(FollowerVelocityTest, CompressionWhileCrabbingAwaySpeedsUp) {
  // Right follower crabbing right (away from the leader); compression pushes it further right:
  // F_Y 2 N below F_Y0, E_C = −2, s = −1: V_NEW = 0.02 + 0.012 + 0.001 = 0.033, limited to 0.025.
  ASSERT_TRUE(dut->begin_motion(MotionAxis::kCrab, Direction::kNegative, FollowerSide::kRight, kVb, kVb));
  const PiStep out = dut->step(follower_wrench(-8.0, 0.9));
  EXPECT_NEAR(out.error, -2.0, kTol);
  EXPECT_NEAR(out.unlimited_mps, 0.033, kTol);
  EXPECT_NEAR(out.velocity_mps, 0.025, kTol);
}

TEST_F(FollowerVelocityTest, CompressionWhileCrabbingTowardSlowsDown) {
  ASSERT_TRUE(dut->begin_motion(MotionAxis::kCrab, Direction::kPositive, FollowerSide::kRight, kVb, kVb));
  const PiStep out = dut->step(follower_wrench(-8.0, 0.9));  // s = +1: 0.02 − 0.013
  EXPECT_NEAR(out.unlimited_mps, 0.007, kTol);
  EXPECT_NEAR(out.velocity_mps, 0.015, kTol);
}

TEST_F(FollowerVelocityTest, ReferencesPersistAcrossMotionsUntilRecaptured) {
  ASSERT_TRUE(dut->begin_motion(MotionAxis::kDrive, Direction::kPositive, FollowerSide::kRight, kVb, kVb));
  dut->step(follower_wrench(-6.0, 2.0));
  dut->end_motion();
  ASSERT_TRUE(dut->begin_motion(MotionAxis::kDrive, Direction::kNegative, FollowerSide::kRight, kVb, 0.0));
  EXPECT_NEAR(dut->reference().torque_z0_nm, 1.5, kTol);
  EXPECT_NEAR(dut->reference().force_y0_n, -6.0, kTol);
  ASSERT_TRUE(dut->capture_reference(follower_wrench(0.0, 0.0)));
  EXPECT_NEAR(dut->reference().torque_z0_nm, 0.0, kTol);
}

TEST_F(FollowerVelocityTest, NonFiniteCaptureKeepsTheReference) {
  Wrench bad = initial;
  bad.torque_nm.z() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(dut->capture_reference(bad));
  EXPECT_NEAR(dut->reference().torque_z0_nm, 1.5, kTol);
  EXPECT_FALSE(dut->set_reference({std::numeric_limits<double>::infinity(), 0.0}));
  EXPECT_TRUE(dut->has_reference());
}

TEST_F(FollowerVelocityTest, NonFiniteWrenchHoldsTheVelocityEvenInUnusedComponents) {
  ASSERT_TRUE(dut->begin_motion(MotionAxis::kDrive, Direction::kPositive, FollowerSide::kRight, kVb, kVb));
  ASSERT_NEAR(dut->step(follower_wrench(-6.0, 1.9)).velocity_mps, 0.016, kTol);
  Wrench bad = initial;
  bad.force_n.x() = std::numeric_limits<double>::infinity();  // F_X is not in Eq. 5
  const PiStep out = dut->step(bad);
  EXPECT_EQ(out.status, PiStatus::kHeldNonFinite);
  EXPECT_NEAR(out.velocity_mps, 0.016, kTol);
}

TEST_F(FollowerVelocityTest, EndMotionCommandsZero) {
  ASSERT_TRUE(dut->begin_motion(MotionAxis::kCrab, Direction::kPositive, FollowerSide::kLeft, kVb, kVb));
  dut->end_motion();
  EXPECT_FALSE(dut->in_motion());
  EXPECT_EQ(dut->step(initial).velocity_mps, 0.0);
}

TEST_F(FollowerVelocityTest, InvalidMotionIsRejected) {
  EXPECT_FALSE(dut->begin_motion(MotionAxis::kDrive, Direction::kPositive, FollowerSide::kRight, -kVb));
  EXPECT_FALSE(dut->in_motion());
}

TEST(FollowerVelocityConstructionTest, InvalidConfigThrowsNamingTheKey) {
  ControlConfig config;
  config.lateral_force_lever_arm_m = 2.0;
  RCC_EXPECT_THROW_MATCHING(FollowerVelocityController c(config), ConfigError,
                            R"(control\.lateral_force_lever_arm_m = 2 is out of range; accepted: \[-1, 1\] m)");
  config = ControlConfig{};
  config.crab.ki_cmps_per_unit = -0.05;
  RCC_EXPECT_THROW_MATCHING(FollowerVelocityController c(config), ConfigError,
                            R"(control\.crab\.ki_cmps_per_lbf = -0\.05)");
}

}  // namespace
}  // namespace rcc::core
