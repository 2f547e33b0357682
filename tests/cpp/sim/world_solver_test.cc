// The wrist wrench and the solver: the reading comes from the springs' deflection, not the
// solver's joint feedback; the direct stepper leaves the twist smooth where QuickStep leaves a
// residual, and its LCP failures are regularised and counted.
#include <algorithm>
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "world_test_support.h"

namespace rcc::sim {
namespace {

using namespace world_testing;

// The wrench is read from the wrist springs' deflection, not from the solver's joint feedback: at
// rest with the sensor's own noise off, neither wrist's T_Z wanders by more than 0.02 N·m (the
// joint feedback of SRR2K carried ~0.3 N·m of solver-made white noise).
TEST(WristWrench, NoSolverNoiseAtRestWithTheSensorNoiseOff) {
  World w(quiet_sensor_config(), kDt);
  for (int i = 0; i < static_cast<int>(4.0 / kDt); ++i) w.step(kDt);  // 4 s: the landing has died away
  for (RoverId r : {RoverId::kSrr, RoverId::kSrr2k}) {
    std::vector<double> tz;
    for (int i = 0; i < static_cast<int>(2.0 / kDt); ++i) {  // 2 s at the F/T rate (one step per sample)
      w.step(kDt);
      tz.push_back(w.read_wrench(r).torque_nm.z());
    }
    EXPECT_LE(stddev(tz), 0.02) << "rover " << static_cast<int>(r);
  }
}

// While driving, neither wrist's T_Z carries white noise beyond 0.02 N·m (an unconverged solver adds
// ~0.3 N·m to SRR2K's joint feedback). The two levels are compared in the calibration report
// (its solver-noise row: the driving white σ within 1.5 × the one at rest).
TEST(WristWrench, NeitherWristCarriesSolverNoiseWhileDriving) {
  WorldConfig c = quiet_sensor_config();
  c.terrain.roughness_rms_m = 0.0;
  c.furrows.rms_m = 0.0;
  World w(c, kDt);
  for (RoverId r : {RoverId::kSrr, RoverId::kSrr2k}) w.command_body_velocity(r, {0.004, 0.0, 0.0});
  for (int i = 0; i < static_cast<int>(4.0 / kDt); ++i) w.step(kDt);  // 4 s: under way
  std::vector<double> tz[2];
  for (int i = 0; i < static_cast<int>(10.0 / kDt); ++i) {  // 10 s at the F/T rate
    w.step(kDt);
    for (int r = 0; r < 2; ++r) tz[r].push_back(w.read_wrench(static_cast<RoverId>(r)).torque_nm.z());
  }
  EXPECT_LE(white_sigma(tz[0]), 0.02);
  EXPECT_LE(white_sigma(tz[1]), 0.02);
}

// A converged solve leaves the twist smooth. With world.solver.stepper = "direct" (dWorldStep) and
// the sensor's noise off, the second differences of each wrist's T_Z while driving at V_B on the
// default sand are ~1e-6 N·m: the deflection is a smooth function of time (the first differences
// are its slope). QuickStep at 40 sweeps leaves 3-7e-4 N·m there (docs/world.md). The reading
// is live: it follows the twist spring's torque sample by sample, and that torque moves.
TEST(WristWrench, TheDirectStepperLeavesTheTwistSmoothWhileDriving) {
  const DrivingTwist twist = twist_while_driving("direct");
  for (int r = 0; r < 2; ++r) {
    const std::vector<double>& tz = twist.reading[r];
    const std::vector<double>& spring_tz = twist.spring[r];
    for (std::size_t i = 1; i < tz.size(); ++i) {
      // the sensor's bias is constant with its drift off: the reading moves as the spring's torque
      ASSERT_NEAR(tz[i] - tz[0], spring_tz[i] - spring_tz[0], 1e-9) << "rover " << r << ", sample " << i;
    }
    const auto [lo, hi] = std::minmax_element(spring_tz.begin(), spring_tz.end());
    EXPECT_GT(*hi - *lo, kLiveTwistChangeNm) << "rover " << r << ": the twist moves while driving";
    EXPECT_LE(curvature_sigma(tz), 5e-5) << "rover " << r;
  }
}

// The stepper switch works both ways: QuickStep at its 40 sweeps leaves its residual
// in the same drive (second differences of T_Z 3-7e-4 N·m, seeds 1-12; docs/world.md), more than
// the direct step leaves by over an order of magnitude.
TEST(WristWrench, QuickStepLeavesItsResidualInTheTwistWhileDriving) {
  const DrivingTwist twist = twist_while_driving("quickstep");
  for (int r = 0; r < 2; ++r) EXPECT_GE(curvature_sigma(twist.reading[r]), 1e-4) << "rover " << r;
}

// Dantzig's LCP needs every friction row regularised: a team at rest with the direct stepper fails
// no step with the rest-slip floor (direct_rest_slip_speed_mps), and without it the failures are
// counted (6 % of the steps at rest, seeds 1-12; docs/world.md), not hidden.
TEST(DirectStepper, TheRestSlipFloorKeepsTheLcpSolvableAndFailuresAreCounted) {
  WorldConfig c;
  c.seed = 3;
  c.solver.stepper = "direct";
  World floored(c, kDt);
  for (int i = 0; i < static_cast<int>(10.0 / kDt); ++i) floored.step(kDt);
  EXPECT_EQ(floored.solver_failed_steps(), 0);
  c.solver.direct_rest_slip_speed_mps = 0.0;
  World bare(c, kDt);
  for (int i = 0; i < static_cast<int>(10.0 / kDt); ++i) bare.step(kDt);
  EXPECT_GT(bare.solver_failed_steps(), 0);
  EXPECT_LT(bare.solver_failed_steps(), bare.step_count());
}

// Twist spring law: the T_Z the world reports is k_yaw times the wrist's twist (its deflection).
TEST(WristWrench, TorqueIsTheTwistSpringTimesItsDeflection) {
  WorldConfig c = ideal_config();
  World w(c, kDt);
  w.command_body_velocity(RoverId::kSrr2k, {0.01, 0.0, 0.0});
  for (int i = 0; i < static_cast<int>(1.0 / kDt); ++i) w.step(kDt);  // 1 s: the follower 1 cm ahead
  w.command_body_velocity(RoverId::kSrr2k, {0.0, 0.0, 0.0});
  for (int i = 0; i < static_cast<int>(1.0 / kDt); ++i) w.step(kDt);
  const core::PlantTruth t = w.truth();
  const double twist = t.rovers[1].wrist_deflection[1];
  EXPECT_GT(twist, 0.0) << "the follower ahead turns the beam counter-clockwise";
  EXPECT_NEAR(t.rovers[1].wrist_wrench.torque_nm.z(), c.wrist.yaw_stiffness_nm_per_rad * twist, 1e-9);
  // and the solver's joint feedback agrees on the sign and within 25 % on average (at the stiff
  // wrist it read ~16 % lower; the spring's deflection is what a strain-gauge cell measures)
  double joint = 0.0;
  const int n = static_cast<int>(1.0 / kDt);
  for (int i = 0; i < n; ++i) {
    w.step(kDt);
    joint += w.joint_wrench(RoverId::kSrr2k).torque_nm.z() / n;
  }
  const double spring = w.true_wrench(RoverId::kSrr2k).torque_nm.z();
  EXPECT_NEAR(joint, spring, 0.25 * spring);
}

// With the dampers in the reading, T_Z = k·θ + c·θ̇ and F_Y = k·s + c·ṡ, the rates from the
// deflection over the step: while the follower pulls ahead the twist grows and the damper adds
// to the spring; once both stand and the twist has settled the reading is the spring's again.
TEST(WristWrench, WithTheDampersTheReadingAddsTheirForceToTheSprings) {
  WorldConfig c = ideal_config();
  c.wrist.reading_includes_damping = true;
  World w(c, kDt);
  w.command_body_velocity(RoverId::kSrr2k, {0.01, 0.0, 0.0});
  double before = 0.0;
  for (int i = 0; i < static_cast<int>(0.5 / kDt); ++i) {
    before = w.truth().rovers[1].wrist_deflection[1];
    w.step(kDt);
  }
  const core::PlantTruth moving = w.truth();
  const double twist = moving.rovers[1].wrist_deflection[1];
  const double rate = (twist - before) / kDt;
  EXPECT_GT(rate, 0.0) << "the follower ahead twists the wrist further counter-clockwise";
  EXPECT_NEAR(moving.rovers[1].wrist_wrench.torque_nm.z(),
              c.wrist.yaw_stiffness_nm_per_rad * twist + c.wrist.yaw_damping_nms_per_rad * rate, 1e-9);
  w.command_body_velocity(RoverId::kSrr2k, {0.0, 0.0, 0.0});
  for (int i = 0; i < static_cast<int>(3.0 / kDt); ++i) w.step(kDt);
  const core::PlantTruth resting = w.truth();
  const double spring = c.wrist.yaw_stiffness_nm_per_rad * resting.rovers[1].wrist_deflection[1];
  EXPECT_NEAR(resting.rovers[1].wrist_wrench.torque_nm.z(), spring, 0.01 * std::abs(spring) + 1e-4);
  EXPECT_GT(std::abs(moving.rovers[1].wrist_wrench.torque_nm.z() - c.wrist.yaw_stiffness_nm_per_rad * twist),
            0.01) << "moving, the damper's share is not negligible";
}

}  // namespace
}  // namespace rcc::sim
