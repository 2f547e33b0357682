// The team's motions in the ODE world: each test states the kinematics or the wrench it
// expects when the rovers drive, crab and turn, together or one alone.
#include <cmath>
#include <tuple>

#include <gtest/gtest.h>

#include "world_test_support.h"

namespace rcc::sim {
namespace {

using namespace world_testing;

// Both rovers follow the same profile (start together, same speed): the beam stays square to
// the team, so the wrench stays near its value at rest (T_Z within 0.5 N·m, F_Y within 5 N).
TEST_F(WorldTest, FormationHeldWhenBothFollowTheSameProfile) {
  const core::Wrench rest_l = averaged(RoverId::kSrr, 0.5);
  const core::Wrench rest_r = averaged(RoverId::kSrr2k, 0.5);
  drive(RoverId::kSrr, kSpeed);
  drive(RoverId::kSrr2k, kSpeed);
  run(20.0);
  const core::Wrench l = averaged(RoverId::kSrr, 1.0);
  const core::Wrench r = averaged(RoverId::kSrr2k, 1.0);
  EXPECT_NEAR(l.torque_nm.z(), rest_l.torque_nm.z(), 0.5);
  EXPECT_NEAR(r.torque_nm.z(), rest_r.torque_nm.z(), 0.5);
  EXPECT_NEAR(l.force_n.y(), rest_l.force_n.y(), 5.0);
  EXPECT_NEAR(r.force_n.y(), rest_r.force_n.y(), 5.0);
  EXPECT_NEAR(chassis_x(RoverId::kSrr) - chassis_x(RoverId::kSrr2k), 
              dut->truth().rovers[0].chassis.position_m.x() - dut->truth().rovers[1].chassis.position_m.x(), 1e-12);
}

/// One rover drives alone by `distance` (m, + forward); returns T_Z of the right rover (SRR2K)
/// and of the left rover (SRR) relative to rest, after `distance` and after twice `distance`.
struct TorqueGrowth {
  double right_first, right_second, left_first, left_second;
};

class TorqueSignTest : public WorldTest,
                       public ::testing::WithParamInterface<std::tuple<RoverId, double>> {};

// The beam yaws when one end runs ahead: the rover on the right (−y) ahead turns the beam
// counter-clockwise seen from above, and the wrists resist, so the beam exerts a positive
// (counter-clockwise) T_Z on both grippers; the right rover behind, or the left rover ahead,
// gives a negative T_Z. The torque grows with the offset (the wrists are springs).
TEST_P(TorqueSignTest, SignAndGrowthOfTzWhenOneRoverRunsAheadOrBehind) {
  const auto [mover, direction] = GetParam();
  const double rest_l = averaged(RoverId::kSrr, 0.5).torque_nm.z();
  const double rest_r = averaged(RoverId::kSrr2k, 0.5).torque_nm.z();
  drive(mover, direction * kSpeed);
  run(0.5);  // 1 cm
  stop_all();
  const double first_l = averaged(RoverId::kSrr, 0.5).torque_nm.z() - rest_l;
  const double first_r = averaged(RoverId::kSrr2k, 0.5).torque_nm.z() - rest_r;
  drive(mover, direction * kSpeed);
  run(0.5);  // 2 cm
  stop_all();
  const double second_l = averaged(RoverId::kSrr, 0.5).torque_nm.z() - rest_l;
  const double second_r = averaged(RoverId::kSrr2k, 0.5).torque_nm.z() - rest_r;
  // right rover ahead (or left behind): +; right behind (or left ahead): −
  const double expected_sign = (mover == RoverId::kSrr2k ? 1.0 : -1.0) * direction;
  for (double tz : {first_l, first_r, second_l, second_r}) {
    EXPECT_GT(expected_sign * tz, 0.3) << "T_Z " << tz;
  }
  EXPECT_GT(expected_sign * second_r, 1.5 * expected_sign * first_r) << "T_Z grows with offset";
  EXPECT_GT(expected_sign * second_l, 1.5 * expected_sign * first_l) << "T_Z grows with offset";
}

INSTANTIATE_TEST_SUITE_P(
    FollowerOnEitherSide, TorqueSignTest,
    ::testing::Values(std::make_tuple(RoverId::kSrr2k, 1.0),    // right rover ahead
                      std::make_tuple(RoverId::kSrr2k, -1.0),   // right rover behind
                      std::make_tuple(RoverId::kSrr, 1.0),      // left rover ahead
                      std::make_tuple(RoverId::kSrr, -1.0)));   // left rover behind

// Crab with the wheels at 90°: when the right rover crabs right alone, the spacing opens and the
// beam, stretched, pulls each gripper toward the other rover: F_Y > 0 on the right rover (pulled
// left), F_Y < 0 on the left rover. Closing the spacing pushes them apart: the signs flip.
TEST_F(WorldTest, SignOfFyWhenSpacingOpensOrClosesDuringACrab) {
  steer_all(-M_PI / 2.0);
  const double rest_l = averaged(RoverId::kSrr, 0.5).force_n.y();
  const double rest_r = averaged(RoverId::kSrr2k, 0.5).force_n.y();
  drive(RoverId::kSrr2k, 0.0, -kSpeed);  // right rover crabs right: spacing opens by 1 cm
  run(0.5);
  stop_all();
  const double open_l = averaged(RoverId::kSrr, 0.5).force_n.y() - rest_l;
  const double open_r = averaged(RoverId::kSrr2k, 0.5).force_n.y() - rest_r;
  EXPECT_GT(open_r, 3.0);
  EXPECT_LT(open_l, -3.0);
  drive(RoverId::kSrr2k, 0.0, kSpeed);  // back, and 1 cm further: spacing closes
  run(1.0);
  stop_all();
  const double closed_l = averaged(RoverId::kSrr, 0.5).force_n.y() - rest_l;
  const double closed_r = averaged(RoverId::kSrr2k, 0.5).force_n.y() - rest_r;
  EXPECT_LT(closed_r, -3.0);
  EXPECT_GT(closed_l, 3.0);
}

// Crab: both rovers with the wheels at +90° move the team sideways (+y) at the commanded speed
// and not forward.
TEST_F(WorldTest, CrabMovesTheTeamSideways) {
  const double y0 = chassis_y(RoverId::kSrr), x0 = chassis_x(RoverId::kSrr);
  const double y1 = chassis_y(RoverId::kSrr2k);
  drive(RoverId::kSrr, 0.0, kSpeed);
  drive(RoverId::kSrr2k, 0.0, kSpeed);
  run(3.0 + 10.0);  // steering to 90° (rate limited), then 10 s of crab
  const double moved = chassis_y(RoverId::kSrr) - y0;
  EXPECT_NEAR(moved, 0.20, 0.03);
  EXPECT_NEAR(chassis_y(RoverId::kSrr2k) - y1, moved, 0.01);
  EXPECT_NEAR(chassis_x(RoverId::kSrr) - x0, 0.0, 0.01);
}

// Ackermann turn of the team about the beam centre: each rover drives the rigid-body velocity
// w × (p − c), front and rear wheels counter-steered about c; the team yaws by the commanded
// angle and the beam centre (the pivot) stays put.
TEST_F(WorldTest, AckermannTurnYawsAboutTheExpectedPoint) {
  const Eigen::Vector3d c = carried_beam().pose.position_m;
  const double w = 0.01;  // rad/s
  for (RoverId r : {RoverId::kSrr, RoverId::kSrr2k}) {
    const Eigen::Vector3d p = dut->chassis_pose(r).position_m - c;  // team yaw is 0 at start
    drive(r, -w * p.y(), w * p.x(), w);
  }
  const double yaw0 = dut->chassis_pose(RoverId::kSrr).yaw_rad();
  run(3.0);  // steering settles, the wheels wait for it
  run(8.7);  // about 5 degrees
  stop_all();
  run(0.5);
  const double turned_l = dut->chassis_pose(RoverId::kSrr).yaw_rad() - yaw0;
  const double turned_r = dut->chassis_pose(RoverId::kSrr2k).yaw_rad();
  EXPECT_NEAR(turned_l, 0.087, 0.02);
  EXPECT_NEAR(turned_r, turned_l, 0.01);
  const Eigen::Vector3d moved = carried_beam().pose.position_m - c;
  EXPECT_LT(std::hypot(moved.x(), moved.y()), 0.02) << "the pivot moved " << moved.transpose();
}

// The gyro heading follows the chassis: through the 5° team turn each rover's gyro heading
// change equals its true yaw change within the gyro's bias and random walk over the 12 s
// (8°/h and 0.34°/√h: under 0.1 mrad, well inside the 1 mrad asked), where the wheel odometry's
// yaw comes from the wheels alone.
TEST_F(WorldTest, GyroHeadingFollowsTheChassisThroughATurn) {
  const Eigen::Vector3d c = carried_beam().pose.position_m;
  const double w = 0.01;  // rad/s
  for (RoverId r : {RoverId::kSrr, RoverId::kSrr2k}) {
    const Eigen::Vector3d p = dut->chassis_pose(r).position_m - c;
    drive(r, -w * p.y(), w * p.x(), w);
  }
  const double yaw0[2] = {dut->chassis_pose(RoverId::kSrr).yaw_rad(), dut->chassis_pose(RoverId::kSrr2k).yaw_rad()};
  const double gyro0[2] = {dut->odometry(RoverId::kSrr).gyro_yaw_rad, dut->odometry(RoverId::kSrr2k).gyro_yaw_rad};
  run(11.7);
  stop_all();
  run(0.5);
  for (int r = 0; r < 2; ++r) {
    const RoverId id = r == 0 ? RoverId::kSrr : RoverId::kSrr2k;
    const double turned = dut->chassis_pose(id).yaw_rad() - yaw0[r];
    EXPECT_GT(turned, 0.05);
    EXPECT_NEAR(dut->odometry(id).gyro_yaw_rad - gyro0[r], turned, 1e-3) << core::rover_name(id);
  }
}

// Standing still, a gyro's heading walks off by its bias: drawn per rover from the seed (with
// a bias of σ 0.01 rad/s and no noise, 10 s give each rover its own ~0.1 rad), and reset to 0 with
// the odometry.
TEST_F(WorldTest, GyroBiasIsDrawnPerRoverAndIntegratesStandingStill) {
  WorldConfig c;
  c.gyro.bias_sigma_radps = 0.01;
  c.gyro.angle_random_walk_rad_per_rts = 0.0;
  make(c);
  dut->reset_odometry(RoverId::kSrr);
  dut->reset_odometry(RoverId::kSrr2k);
  const double yaw0 = dut->chassis_pose(RoverId::kSrr).yaw_rad();
  run(10.0);
  const double a = dut->odometry(RoverId::kSrr).gyro_yaw_rad, b = dut->odometry(RoverId::kSrr2k).gyro_yaw_rad;
  EXPECT_NEAR(dut->chassis_pose(RoverId::kSrr).yaw_rad(), yaw0, 1e-3) << "the rover stood still";
  EXPECT_GT(std::abs(a), 1e-3);
  EXPECT_GT(std::abs(b), 1e-3);
  EXPECT_GT(std::abs(a - b), 1e-4) << "each rover its own bias";
  EXPECT_LT(std::max(std::abs(a), std::abs(b)), 0.5) << "10 s of a 4-sigma bias at most";
}

// On sand a driven wheel needs traction against rolling resistance, and traction means slip:
// a drive the odometry measures as 300 cm covers less ground. With the seeded terrain and the
// seeded wheel-radius errors, the shortfall is a few per cent and differs from seed to seed.
TEST_F(WorldTest, SlipMakesACommanded300cmDriveFallShortBySeededAmount) {
  double shortfall[2];
  for (int k = 0; k < 2; ++k) {
    WorldConfig c;  // the calibrated defaults
    c.seed = 11 + k;
    make(c);
    const double x0 = chassis_x(RoverId::kSrr);
    drive(RoverId::kSrr, kSpeed);
    drive(RoverId::kSrr2k, kSpeed);
    while (dut->odometry(RoverId::kSrr).x_m < 3.0) run(0.5);
    stop_all();
    run(0.5);
    shortfall[k] = 3.0 - (chassis_x(RoverId::kSrr) - x0);
    EXPECT_GT(shortfall[k], 0.01) << "seed " << c.seed;
    EXPECT_LT(shortfall[k], 0.20) << "seed " << c.seed;
  }
  EXPECT_GT(std::abs(shortfall[0] - shortfall[1]), 1e-4) << "seeded: differs between seeds";
}

}  // namespace
}  // namespace rcc::sim
