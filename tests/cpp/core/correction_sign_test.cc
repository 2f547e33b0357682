// The Fig. 4 sign table, case by case, and checked against the beam's geometry: a follower ahead
// (drive) must slow down, a compressed beam must push the follower along its motion (crab).
#include "rcc/core/correction_sign.h"

#include <cmath>

#include <gtest/gtest.h>

namespace rcc::core {
namespace {

struct SignCase {
  MotionAxis axis;
  Direction direction;
  FollowerSide side;
  int expected;
  const char* name;
};

// The table of correction_sign.h, restated.
constexpr SignCase kTable[] = {
    {MotionAxis::kDrive, Direction::kPositive, FollowerSide::kRight, -1, "drive fwd, right"},
    {MotionAxis::kDrive, Direction::kNegative, FollowerSide::kRight, +1, "drive back, right"},
    {MotionAxis::kDrive, Direction::kPositive, FollowerSide::kLeft, +1, "drive fwd, left"},
    {MotionAxis::kDrive, Direction::kNegative, FollowerSide::kLeft, -1, "drive back, left"},
    {MotionAxis::kCrab, Direction::kNegative, FollowerSide::kRight, -1, "crab right (away), right"},
    {MotionAxis::kCrab, Direction::kPositive, FollowerSide::kRight, +1, "crab left (toward), right"},
    {MotionAxis::kCrab, Direction::kPositive, FollowerSide::kLeft, +1, "crab left (away), left"},
    {MotionAxis::kCrab, Direction::kNegative, FollowerSide::kLeft, -1, "crab right (toward), left"},
};

int along(Direction d) { return d == Direction::kPositive ? 1 : -1; }
int y_side(FollowerSide s) { return s == FollowerSide::kLeft ? 1 : -1; }

class CorrectionSignTest : public ::testing::Test {
 protected:
  void SetUp() override { dut = &correction_sign; }
  int (*dut)(MotionAxis, Direction, FollowerSide) noexcept = nullptr;
};

TEST_F(CorrectionSignTest, EveryCaseMatchesTheTable) {
  for (const SignCase& c : kTable) {
    EXPECT_EQ(dut(c.axis, c.direction, c.side), c.expected) << c.name;
  }
}

TEST_F(CorrectionSignTest, IsAConstantExpression) {
  static_assert(correction_sign(MotionAxis::kDrive, Direction::kPositive, FollowerSide::kRight) == -1);
  SUCCEED();
}

// The yaw of the beam when the follower is `ahead_m` ahead of the leader along the direction of
// motion, from geometry alone: the beam runs from the right grasp point to the left one,
// nominally along +y; θ > 0 is counter-clockwise. The beam twists the gripper the same way, so
// T_Z has the sign of θ.
double beam_yaw_rad(Direction direction, FollowerSide side, double ahead_m, double spacing_m) {
  const double follower_x = along(direction) * ahead_m;
  // Vector from the right grasp point to the left one.
  const double vx = side == FollowerSide::kRight ? 0.0 - follower_x : follower_x - 0.0;
  const double vy = spacing_m;
  return std::atan2(-vx, vy);  // +y rotated by θ CCW is (−sin θ, cos θ)
}

TEST_F(CorrectionSignTest, DriveFollowerAheadSlowsDownAndBehindSpeedsUp) {
  const double torsional_stiffness_nm_per_rad = 50.0;
  for (const SignCase& c : kTable) {
    if (c.axis != MotionAxis::kDrive) continue;
    for (double ahead_m : {0.05, -0.05}) {
      const double t_z = torsional_stiffness_nm_per_rad * beam_yaw_rad(c.direction, c.side, ahead_m, 1.7);
      const double correction = dut(c.axis, c.direction, c.side) * t_z;  // s·E, E = T_Z here
      if (ahead_m > 0) {
        EXPECT_LT(correction, 0.0) << c.name << ": ahead must slow down";
      } else {
        EXPECT_GT(correction, 0.0) << c.name << ": behind must speed up";
      }
    }
  }
}

TEST_F(CorrectionSignTest, RightFollowerAheadDrivingForwardSeesCounterClockwiseTorque) {
  // Fig. 4 left, top: the follower (right) ahead yaws the beam counter-clockwise.
  EXPECT_GT(beam_yaw_rad(Direction::kPositive, FollowerSide::kRight, 0.05, 1.7), 0.0);
}

TEST_F(CorrectionSignTest, CrabCompressionSpeedsUpMovingAwayAndSlowsMovingToward) {
  const double stiffness_n_per_m = 500.0;
  for (const SignCase& c : kTable) {
    if (c.axis != MotionAxis::kCrab) continue;
    const bool moving_away = along(c.direction) == y_side(c.side);
    for (double spacing_error_m : {-0.01, 0.01}) {  // < 0: compression, > 0: tension
      // The beam pushes the follower away from the leader under compression, pulls it toward
      // the leader under tension; "away" is the follower's side.
      const double f_y = -stiffness_n_per_m * spacing_error_m * y_side(c.side);
      const double correction = dut(c.axis, c.direction, c.side) * f_y;
      const bool compression = spacing_error_m < 0;
      if (compression == moving_away) {
        EXPECT_GT(correction, 0.0) << c.name << (compression ? ", compression" : ", tension");
      } else {
        EXPECT_LT(correction, 0.0) << c.name << (compression ? ", compression" : ", tension");
      }
    }
  }
}

}  // namespace
}  // namespace rcc::core
