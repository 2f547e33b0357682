// The formation steering law (formation_steering.h) alone: each channel's clamp, slew,
// anti-windup and non-finite hold; each sign case for both sides; its config's rejection.
#include "rcc/core/formation_steering.h"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "rcc/core/params.h"
#include "regex_expect.h"

namespace rcc::core {
namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
constexpr double kDriveSpeed = 0.024;  // m/s, V_B of a drive

SteeringChannelConfig channel(double kp, double ki, double integral_max, double max, double step) {
  SteeringChannelConfig c;
  c.kp = kp, c.ki = ki, c.integral_max = integral_max, c.max = max, c.max_step = step;
  return c;
}

TEST(SteeringChannel, OutputChangesByAtMostItsStepPerTick) {
  SteeringChannel ch(channel(1.0, 0.0, 0.0, 0.5, 0.01));
  double last = 0.0;
  for (int i = 0; i < 10; ++i) {
    const double out = ch.step(0.3);
    EXPECT_NEAR(out - last, 0.01, 1e-12) << "tick " << i;
    last = out;
  }
}

TEST(SteeringChannel, OutputSaturatesAtItsMax) {
  SteeringChannel ch(channel(1.0, 0.1, 100.0, 0.05, 0.01));
  for (int i = 0; i < 50; ++i) ch.step(10.0);
  EXPECT_DOUBLE_EQ(ch.output(), 0.05);
  for (int i = 0; i < 50; ++i) ch.step(-10.0);
  EXPECT_DOUBLE_EQ(ch.output(), -0.05);
}

TEST(SteeringChannel, IntegralDoesNotWindUpWhileSaturated) {
  // K_P·E alone saturates: the integral must not grow, so the output leaves saturation on the
  // first tick the error reverses (within the slew).
  SteeringChannel ch(channel(0.1, 0.01, 1000.0, 0.05, 1.0));
  for (int i = 0; i < 200; ++i) ch.step(1.0);
  EXPECT_DOUBLE_EQ(ch.output(), 0.05);
  EXPECT_LT(ch.integral(), 1.0) << "ΣE grew while the output was saturated";
  EXPECT_LT(ch.step(-0.2), 0.0) << "a reversed error must reverse the output at once";
}

TEST(SteeringChannel, IntegralIsClampedToItsLimit) {
  SteeringChannel ch(channel(0.0, 0.001, 5.0, 1.0, 1.0));
  for (int i = 0; i < 100; ++i) ch.step(1.0);
  EXPECT_DOUBLE_EQ(ch.integral(), 5.0);
  EXPECT_NEAR(ch.output(), 0.005, 1e-12);
}

TEST(SteeringChannel, NonFiniteErrorHoldsOutputAndIntegral) {
  SteeringChannel ch(channel(0.1, 0.01, 10.0, 1.0, 1.0));
  ch.step(1.0);
  const double out = ch.output(), sum = ch.integral();
  EXPECT_EQ(ch.step(kNan), out);
  EXPECT_EQ(ch.step(std::numeric_limits<double>::infinity()), out);
  EXPECT_EQ(ch.integral(), sum);
}

class FormationSteeringTest : public ::testing::Test {
 protected:
  SteeringInput input(SteeredMotion motion, FollowerSide side) const {
    SteeringInput in;
    in.motion = motion;
    in.side = side;
    in.speed_mps = kDriveSpeed;
    return in;
  }
  SteeringConfig config;
  FormationSteering law{config};
};

TEST_F(FormationSteeringTest, DriveCrabsAlongTheLateralForceOnEitherSide) {
  for (FollowerSide side : {FollowerSide::kLeft, FollowerSide::kRight}) {
    for (double e : {2.0, -2.0}) {
      law.begin();
      SteeringInput in = input(SteeredMotion::kDrive, side);
      in.spacing_error_n = e;
      const SteeringStep step = law.step(in);
      EXPECT_GT(step.dvy_mps * e, 0.0) << "moving along F_Y relieves it, side " << static_cast<int>(side);
      EXPECT_EQ(step.dvx_mps, 0.0) << "a drive's along-track error is the speed law's";
    }
  }
}

TEST_F(FormationSteeringTest, CrabSteersBackAFollowerAheadOnEitherSide) {
  // Ahead twists the follower's wrist T_Z > 0 on the right, < 0 on the left (correction_sign.h).
  const struct {
    FollowerSide side;
    double e_d;
  } ahead[] = {{FollowerSide::kRight, 0.5}, {FollowerSide::kLeft, -0.5}};
  for (const auto& c : ahead) {
    law.begin();
    SteeringInput in = input(SteeredMotion::kCrab, c.side);
    in.drive_error_nm = c.e_d;
    in.leader_drive_error_nm = c.e_d;  // ahead twists both wrists alike: no heading error
    const SteeringStep step = law.step(in);
    EXPECT_LT(step.dvx_mps, 0.0) << "a follower ahead must drive back";
    EXPECT_EQ(step.dvy_mps, 0.0) << "a crab's spacing is the speed law's";
    EXPECT_EQ(step.dyaw_radps, 0.0);
  }
}

TEST_F(FormationSteeringTest, TurnSteersAlongTheArcAndAcrossIt) {
  SteeringInput in = input(SteeredMotion::kTurn, FollowerSide::kRight);
  in.drive_error_nm = 0.5;
  in.leader_drive_error_nm = 0.5;
  in.spacing_error_n = -3.0;
  const SteeringStep step = law.step(in);
  EXPECT_LT(step.dvx_mps, 0.0);
  EXPECT_LT(step.dvy_mps, 0.0);
}

TEST_F(FormationSteeringTest, HeadingDifferenceTurnsTheFollowerBackInEveryMotion) {
  // Follower yawed counter-clockwise of the leader: its own wrist twisted clockwise (E_D,F < 0),
  // the leader's counter-clockwise (E_D,L > 0): it must yaw clockwise.
  for (SteeredMotion m : {SteeredMotion::kDrive, SteeredMotion::kCrab, SteeredMotion::kTurn}) {
    for (FollowerSide side : {FollowerSide::kLeft, FollowerSide::kRight}) {
      law.begin();
      SteeringInput in = input(m, side);
      in.drive_error_nm = -0.3;
      in.leader_drive_error_nm = 0.3;
      EXPECT_LT(law.step(in).dyaw_radps, 0.0) << "motion " << static_cast<int>(m);
    }
  }
}

TEST_F(FormationSteeringTest, CorrectionsScaleWithSpeedAndVanishAtRest) {
  SteeringInput in = input(SteeredMotion::kDrive, FollowerSide::kRight);
  in.spacing_error_n = 2.0;
  in.leader_drive_error_nm = 0.4;
  in.speed_mps = 0.0;
  const SteeringStep rest = law.step(in);
  EXPECT_EQ(rest.dvy_mps, 0.0);
  EXPECT_EQ(rest.dyaw_radps, 0.0);
  EXPECT_GT(rest.crab_angle_rad, 0.0) << "the angle still follows the error";
  in.speed_mps = kDriveSpeed;
  const SteeringStep moving = law.step(in);
  EXPECT_NEAR(moving.dvy_mps, kDriveSpeed * std::tan(moving.crab_angle_rad), 1e-15);
  EXPECT_NEAR(moving.dyaw_radps, kDriveSpeed * moving.curvature_per_m, 1e-15);
}

TEST_F(FormationSteeringTest, UnknownLeaderErrorHoldsHeadingAndAlongButNotSpacing) {
  SteeringInput in = input(SteeredMotion::kDrive, FollowerSide::kRight);
  in.spacing_error_n = 1.0;
  in.leader_drive_error_nm = 0.4;
  const SteeringStep first = law.step(in);
  in.leader_drive_error_nm = kNan;
  in.spacing_error_n = 3.0;
  const SteeringStep second = law.step(in);
  EXPECT_TRUE(second.held);
  EXPECT_EQ(second.curvature_per_m, first.curvature_per_m) << "heading held";
  EXPECT_GT(second.crab_angle_rad, first.crab_angle_rad) << "spacing still steered";
}

TEST_F(FormationSteeringTest, NonFiniteSpeedCommandsNothing) {
  SteeringInput in = input(SteeredMotion::kDrive, FollowerSide::kRight);
  in.spacing_error_n = 5.0;
  in.speed_mps = kNan;
  const SteeringStep step = law.step(in);
  EXPECT_EQ(step.dvy_mps, 0.0);
  EXPECT_TRUE(std::isfinite(step.dyaw_radps));
}

TEST_F(FormationSteeringTest, BeginClearsTheChannels) {
  SteeringInput in = input(SteeredMotion::kDrive, FollowerSide::kRight);
  in.spacing_error_n = 5.0;
  for (int i = 0; i < 20; ++i) law.step(in);
  law.begin();
  in.spacing_error_n = 0.0;
  in.speed_mps = kDriveSpeed;
  EXPECT_EQ(law.step(in).dvy_mps, 0.0);
}

TEST(SteeringConfigTest, ANegativeGainIsRejectedByName) {
  SteeringConfig config;
  config.heading.kp = -0.1;
  RCC_EXPECT_THROW_MATCHING(FormationSteering{config}, ConfigError, "control\\.steering\\.heading\\.kp");
}

TEST(SteeringConfigTest, LawNamesRoundTripAndAnUnknownOneIsRefused) {
  EXPECT_EQ(formation_law_named("paper"), FormationLaw::kPaper);
  EXPECT_EQ(formation_law_named(formation_law_name(FormationLaw::kSteering)), FormationLaw::kSteering);
  RCC_EXPECT_THROW_MATCHING(formation_law_named("pid"), ConfigError, "\"pid\".*\"paper\", \"steering\"");
}

}  // namespace
}  // namespace rcc::core
