// Physical checks of the ODE world (cpp/sim): each test states the physics it expects.
//
// Conventions (rcc/core/wrench.h): the wrench the beam exerts on the gripper, sensor frame x
// forward, y left, z up. SRR is on the left of the beam (+y), SRR2K on the right (−y).
#include <algorithm>
#include <cmath>
#include <vector>
#include <limits>
#include <memory>
#include <string>
#include <utility>

#include <gtest/gtest.h>

#include "rcc/sim/world.h"

namespace rcc::sim {
namespace {

using core::RoverId;

constexpr double kDt = 0.005;   // the default physics step (config/rcc.toml)
constexpr double kSpeed = 0.02;  // m/s: 5 × the base speed, so the kinematic checks run quickly
constexpr double kLiveTwistChangeNm = 0.1;  // N·m: a twist that moves (~0.5 N·m in 4 s under way at V_B)

/// A flat, error-free world: the checks of signs and kinematics then see only the commanded
/// motion, not the seeded terrain and kinematic errors.
WorldConfig ideal_config() {
  WorldConfig c;
  c.terrain.roughness_rms_m = 0.0;
  c.furrows.rms_m = 0.0;
  c.kinematic_error.wheel_radius_sigma = 0.0;
  c.kinematic_error.steering_offset_sigma_rad = 0.0;
  c.srr.wheel_radius_bias = 0.0;
  c.srr2k.wheel_radius_bias = 0.0;
  c.kinematic_error.wheel_radius_per_wheel_sigma = 0.0;
  c.kinematic_error.steering_offset_per_wheel_sigma_rad = 0.0;
  c.soil.slip_log_sigma = 0.0;
  c.soil.rolling_resistance_log_sigma = 0.0;
  c.soil.sinkage_log_sigma = 0.0;
  c.wheel_drive.ripple_once_per_rev = 0.0;
  c.wheel_drive.ripple_gear_mesh = 0.0;
  return c;
}

/// The default (disturbed) world with the F/T sensor's noise, drift and quantisation off: what is
/// left in a reading is the wrist's own deflection.
WorldConfig quiet_sensor_config() {
  WorldConfig c;
  c.ft_sensor.force_noise_density_n_per_rthz = 0.0;
  c.ft_sensor.torque_noise_density_nm_per_rthz = 0.0;
  c.ft_sensor.force_drift_n_per_rts = 0.0;
  c.ft_sensor.torque_drift_nm_per_rts = 0.0;
  c.ft_sensor.force_resolution_n = 0.0;
  c.ft_sensor.torque_resolution_nm = 0.0;
  return c;
}

double stddev(const std::vector<double>& v) {
  double m = 0.0;
  for (double x : v) m += x / static_cast<double>(v.size());
  double s = 0.0;
  for (double x : v) s += (x - m) * (x - m) / static_cast<double>(v.size());
  return std::sqrt(s);
}

/// σ of the sample-to-sample differences / √2: the white part of a series.
double white_sigma(const std::vector<double>& v) {
  std::vector<double> d;
  for (std::size_t i = 1; i < v.size(); ++i) d.push_back(v[i] - v[i - 1]);
  return stddev(d) / std::sqrt(2.0);
}

/// σ of the second differences / √6: the white part with the series' slope taken out too.
double curvature_sigma(const std::vector<double>& v) {
  std::vector<double> slope;
  for (std::size_t i = 1; i < v.size(); ++i) slope.push_back(v[i] - v[i - 1]);
  return white_sigma(slope) * std::sqrt(2.0 / 6.0);
}

/// Both wrists' T_Z while the team drives at 2.3 cm/s (about V_B) with the given stepper and the
/// sensor's noise off: 4 s to get under way, then 4 s at the F/T rate of the reading and of the
/// twist spring's own torque (truth), per rover (0 SRR, 1 SRR2K).
struct DrivingTwist {
  std::vector<double> reading[2];
  std::vector<double> spring[2];
};

DrivingTwist twist_while_driving(const std::string& stepper) {
  WorldConfig c = quiet_sensor_config();
  c.solver.stepper = stepper;
  World w(c, kDt);
  for (RoverId r : {RoverId::kSrr, RoverId::kSrr2k}) w.command_body_velocity(r, {0.023, 0.0, 0.0});
  for (int i = 0; i < static_cast<int>(4.0 / kDt); ++i) w.step(kDt);  // 4 s: under way
  DrivingTwist out;
  for (int i = 0; i < static_cast<int>(4.0 / kDt); ++i) {
    w.step(kDt);
    const core::PlantTruth t = w.truth();
    for (int r = 0; r < 2; ++r) {
      out.reading[r].push_back(w.read_wrench(static_cast<RoverId>(r)).torque_nm.z());
      out.spring[r].push_back(t.rovers[static_cast<std::size_t>(r)].wrist_wrench.torque_nm.z());
    }
  }
  return out;
}

class WorldTest : public ::testing::Test {
 protected:
  void make(const WorldConfig& c) {
    config = c;
    dut = std::make_unique<World>(config, kDt);
  }
  void SetUp() override { make(ideal_config()); }

  void run(double seconds) {
    const int n = static_cast<int>(std::lround(seconds / kDt));
    for (int i = 0; i < n; ++i) dut->step(kDt);
  }
  /// True wrench of `rover` averaged over `seconds` of running (one sample per step).
  core::Wrench averaged(RoverId rover, double seconds) {
    core::Wrench sum;
    const int n = static_cast<int>(std::lround(seconds / kDt));
    for (int i = 0; i < n; ++i) {
      dut->step(kDt);
      const core::Wrench w = dut->true_wrench(rover);
      sum.force_n += w.force_n / n;
      sum.torque_nm += w.torque_nm / n;
    }
    return sum;
  }
  void drive(RoverId rover, double vx, double vy = 0.0, double w = 0.0) {
    dut->command_body_velocity(rover, {vx, vy, w});
  }
  void stop_all() {
    drive(RoverId::kSrr, 0.0);
    drive(RoverId::kSrr2k, 0.0);
  }
  /// Turns all wheels of both rovers to `angle` (rad) without rolling and waits for them.
  void steer_all(double angle) {
    core::WheelCommand cmd;
    cmd.steer_rad = {angle, angle, angle, angle};
    dut->command_wheels(RoverId::kSrr, cmd);
    dut->command_wheels(RoverId::kSrr2k, cmd);
    run(3.0);
  }
  double chassis_x(RoverId r) const { return dut->chassis_pose(r).position_m.x(); }
  double chassis_y(RoverId r) const { return dut->chassis_pose(r).position_m.y(); }
  core::BeamState carried_beam() const {
    for (const core::BeamState& b : dut->beams()) {
      if (b.where == "carried") return b;
    }
    ADD_FAILURE() << "no carried beam";
    return {};
  }

  /// The team starts with the beam above the front wall's next slot, offset by `offset_y`; the arms
  /// lower it until its cone tips are 5 mm above the course below, and release it.
  core::BeamState place_beam(double offset_y) {
    WorldConfig c = ideal_config();
    {
      World probe(c, kDt);
      const core::Pose3 slot = probe.structure_slot_pose(c.structure.courses_built);
      c.start_x_m = slot.position_m.x();
      c.start_y_m = slot.position_m.y() + offset_y;
    }
    make(c);
    World& w = *dut;
    const core::Pose3 slot = w.structure_slot_pose(c.structure.courses_built);
    core::BeamState beam;
    for (const core::BeamState& b : w.beams()) {
      if (b.where == "carried") beam = b;
    }
    const double lower = slot.position_m.z() + c.beam.cone_height_m + 0.005 - beam.pose.position_m.z();
    for (RoverId r : {RoverId::kSrr, RoverId::kSrr2k}) w.command_arm(r, {lower, 0.0});
    for (int i = 0; i < static_cast<int>(9.0 / kDt); ++i) w.step(kDt);
    w.release(RoverId::kSrr);
    w.release(RoverId::kSrr2k);
    for (int i = 0; i < static_cast<int>(3.0 / kDt); ++i) w.step(kDt);
    return w.beams()[static_cast<std::size_t>(beam.id)];
  }

  WorldConfig config;
  std::unique_ptr<World> dut;
};

// At rest after settling, both wrists carry the beam: the vertical forces on the grippers add up
// to the beam's weight (the beam pulls the grippers down: F_z < 0 in the sensor frame).
TEST_F(WorldTest, WristsCarryTheBeamWeightAtRest) {
  const double fz = averaged(RoverId::kSrr, 0.5).force_n.z() + averaged(RoverId::kSrr2k, 0.5).force_n.z();
  EXPECT_NEAR(fz, -config.beam.mass_kg * config.solver.gravity_mps2, 2.0);
}

TEST_F(WorldTest, RejectsAStepOtherThanTheBuiltOne) {
  EXPECT_THROW(dut->step(0.5 * kDt), std::invalid_argument);
}

TEST_F(WorldTest, RejectsAnInvalidConfigNamingTheKey) {
  WorldConfig bad = ideal_config();
  bad.wrist.yaw_stiffness_nm_per_rad = -1.0;
  try {
    World w(bad, kDt);
    FAIL() << "expected ConfigError";
  } catch (const core::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("world.wrist.yaw_stiffness_nm_per_rad"), std::string::npos)
        << e.what();
  }
}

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

// Ten minutes of driving on the seeded terrain, 300 cm forward and back twice (formation
// open loop): no NaN, kinetic energy of a slow team (well under 1 J), joint forces bounded (no
// solver blow-up), wrist readings within a fraction of the sensor range.
TEST_F(WorldTest, NothingExplodesOverATenMinuteDrive) {
  make(WorldConfig{});
  double max_energy = 0.0, max_force = 0.0;
  for (int s = 0; s < 600; ++s) {
    const double v = (s / 150) % 2 == 0 ? kSpeed : -kSpeed;
    drive(RoverId::kSrr, v);
    drive(RoverId::kSrr2k, v);
    run(1.0);
    const core::PlantTruth t = dut->truth();
    max_energy = std::max(max_energy, t.kinetic_energy_j);
    max_force = std::max(max_force, t.max_joint_force_n);
    for (const core::RoverTruth& r : t.rovers) {
      ASSERT_TRUE(r.chassis.position_m.allFinite());
      ASSERT_TRUE(r.wrist_wrench.all_finite());
      ASSERT_LT(r.wrist_wrench.force_n.norm(), 150.0) << "at " << t.time_s << " s";
    }
  }
  EXPECT_LT(max_energy, 1.0);
  EXPECT_LT(max_force, 300.0);
}

// Storage: the team stands with its grippers above a stored beam's grasp points. Lowering the
// arms brings them within reach, grip attaches the beam and lifting carries it off the supports,
// the grippers holding its weight (F_z sums to −m·g); release lets it drop back onto the
// supports and the wrists read nothing.
TEST_F(WorldTest, GraspAndRelease) {
  WorldConfig c = ideal_config();
  c.start_grasped = false;
  c.start_x_m = c.storage.x_m + 0.5 * c.storage.spacing_m;  // the second of two stored beams
  c.start_y_m = c.storage.y_m;
  make(c);
  int id = -1;
  double stored_z = 0.0;
  for (const core::BeamState& b : dut->beams()) {
    if (b.where == "storage" && std::abs(b.pose.position_m.x() - c.start_x_m) < 0.01) {
      id = b.id;
      stored_z = b.pose.position_m.z();
    }
  }
  ASSERT_GE(id, 0);
  EXPECT_FALSE(dut->grip(RoverId::kSrr)) << "nothing within reach at carry height";
  for (RoverId r : {RoverId::kSrr, RoverId::kSrr2k}) {
    const double down = stored_z - dut->truth().rovers[static_cast<int>(r)].gripper.position_m.z();
    dut->command_arm(r, {down, 0.0});
  }
  run(4.0);
  ASSERT_TRUE(dut->grip(RoverId::kSrr));
  ASSERT_TRUE(dut->grip(RoverId::kSrr2k));
  for (RoverId r : {RoverId::kSrr, RoverId::kSrr2k}) dut->command_arm(r, {0.0, 0.0});
  run(4.0);
  const core::BeamState lifted = dut->beams()[static_cast<std::size_t>(id)];
  EXPECT_EQ(lifted.where, "carried");
  EXPECT_GT(lifted.pose.position_m.z(), stored_z + 0.05);
  const double fz = averaged(RoverId::kSrr, 0.5).force_n.z() + averaged(RoverId::kSrr2k, 0.5).force_n.z();
  EXPECT_NEAR(fz, -c.beam.mass_kg * c.solver.gravity_mps2, 3.0);

  dut->release(RoverId::kSrr);
  dut->release(RoverId::kSrr2k);
  run(2.0);
  const core::BeamState dropped = dut->beams()[static_cast<std::size_t>(id)];
  EXPECT_EQ(dropped.where, "free");
  EXPECT_NEAR(dropped.pose.position_m.z(), stored_z, 0.005) << "back on the supports";
  EXPECT_DOUBLE_EQ(dut->true_wrench(RoverId::kSrr).force_n.norm(), 0.0);
  EXPECT_FALSE(dut->truth().rovers[1].gripping);
}

// Within the capture tolerance (1 cm) the cones drop into the holes of the course below and the
// beam rests flush on it: seated, one course up.
TEST_F(WorldTest, PlacedBeamSeatsWhenAlignedWithinTolerance) {
  const core::BeamState b = place_beam(0.004);
  EXPECT_TRUE(b.seated);
  EXPECT_EQ(b.course, config.structure.courses_built);
  EXPECT_NEAR(b.pose.position_m.z(), dut->structure_slot_pose(config.structure.courses_built).position_m.z(), 0.003);
}

// 3 cm off, the cones land on the top face of the beam below: the beam rests on its cone tips,
// a cone height too high, and is not seated.
TEST_F(WorldTest, PlacedBeamDoesNotSeatWhen3cmOff) {
  const core::BeamState b = place_beam(0.03);
  EXPECT_FALSE(b.seated);
  EXPECT_NEAR(b.pose.position_m.z() - dut->structure_slot_pose(config.structure.courses_built).position_m.z(),
              config.beam.cone_height_m, 0.006);
}

// Same seed and config: bit-identical truth over a 60 s drive (the default direct step, one
// thread, ODE's random generator seeded per world and saved/restored around each step), even
// with another world stepping in between.
TEST_F(WorldTest, SameSeedGivesBitIdenticalTruth) {
  auto run_hash = [](World& w, World* other) {
    w.command_body_velocity(RoverId::kSrr, {kSpeed, 0.0, 0.0});
    w.command_body_velocity(RoverId::kSrr2k, {kSpeed, 0.0, 0.0});
    std::uint64_t h = 14695981039346656037ull;
    for (int i = 0; i < static_cast<int>(60.0 / kDt); ++i) {
      w.step(kDt);
      if (other) other->step(kDt);
      if (i % 40 == 0) h = hash_truth(w.truth(), h);
    }
    return h;
  };
  WorldConfig c;
  World a(c, kDt);
  World b(c, kDt);
  WorldConfig other_config;
  other_config.seed = 99;
  World other(other_config, kDt);
  const std::uint64_t ha = run_hash(a, nullptr);
  const std::uint64_t hb = run_hash(b, &other);
  EXPECT_EQ(ha, hb);
  WorldConfig d = c;
  d.seed = c.seed + 1;
  World e(d, kDt);
  EXPECT_NE(run_hash(e, nullptr), ha) << "a different seed gives a different world";
}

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

TEST_F(WorldTest, RejectsARoughnessBandBelowTheSamplingLimitNamingTheKey) {
  WorldConfig c;
  c.terrain.resolution_m = 0.05;
  c.terrain.shortest_wavelength_m = 0.06;
  try {
    World w(c, kDt);
    FAIL() << "accepted a band below 2 samples per wavelength";
  } catch (const core::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("world.terrain.shortest_wavelength_m"), std::string::npos) << e.what();
  }
}

TEST_F(WorldTest, RejectsFurrowsBelowTheSamplingLimitOrWithAnInvertedBandNamingTheKey) {
  WorldConfig below;
  below.furrows.shortest_wavelength_m = 0.04;  // < 2 × the 0.025 m resolution
  WorldConfig inverted;
  inverted.furrows.longest_wavelength_m = 0.1;  // < the 0.2 m shortest
  const std::pair<WorldConfig, std::string> cases[] = {
      {below, "world.furrows.shortest_wavelength_m"}, {inverted, "world.furrows.longest_wavelength_m"}};
  for (const auto& [config, key] : cases) {
    try {
      World w(config, kDt);
      ADD_FAILURE() << "accepted a furrow band that should name " << key;
    } catch (const core::ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace rcc::sim
