// The rovers' builds ([world.errors], rcc/sim/hardware_errors.h): scale 0 is the nominal world bit
// for bit; a build depends on its hardware seed, not on the world's seed; the draws have their
// configured σ and stay within ±3σ; the world and the cameras as built carry exactly the draws;
// the storage rack and the structure stand at the site map plus the site's draw; each F/T cell's
// zero offset follows the hardware seed.
#include <cmath>
#include <cstdint>
#include <vector>

#include <gtest/gtest.h>

#include "rcc/sim/hardware_errors.h"
#include "world_test_support.h"

namespace rcc::sim {
namespace {

using namespace world_testing;

std::uint64_t drive_hash(const WorldConfig& c, double seconds) {
  World w(c, kDt);
  w.command_body_velocity(RoverId::kSrr, {kSpeed, 0.0, 0.0});
  w.command_body_velocity(RoverId::kSrr2k, {kSpeed, 0.0, 0.0});
  std::uint64_t h = 14695981039346656037ull;
  for (int i = 0; i < static_cast<int>(seconds / kDt); ++i) {
    w.step(kDt);
    if (i % 20 == 0) h = hash_truth(w.truth(), h);
  }
  return h;
}

HardwareErrorConfig scale_one(int hardware_seed) {
  HardwareErrorConfig c;
  c.scale = 1.0;
  c.hardware_seed = hardware_seed;
  return c;
}

// Scale 0: nothing is drawn, the hardware seed has no effect, and the world is the one without
// the section (the same truth, bit for bit, over a 5 s drive).
TEST(HardwareErrorsTest, ScaleZeroIsTheNominalWorldBitForBit) {
  WorldConfig nominal;
  WorldConfig other_build = nominal;
  other_build.errors.hardware_seed = 12345;
  EXPECT_FALSE(draw_hardware_errors(other_build.errors).drawn);
  EXPECT_EQ(drive_hash(nominal, 5.0), drive_hash(other_build, 5.0));
  WorldConfig built = nominal;
  built.errors = scale_one(1);
  EXPECT_NE(drive_hash(built, 5.0), drive_hash(nominal, 5.0)) << "scale 1 builds another world";
}

// A rover's build is fixed by its hardware seed: another world seed (a reset, another trial)
// keeps it, another hardware seed changes it.
TEST(HardwareErrorsTest, TheBuildFollowsTheHardwareSeedNotTheWorldSeed) {
  WorldConfig a;
  a.errors = scale_one(5);
  WorldConfig b = a;
  b.seed = a.seed + 17;
  const World wa(a, kDt), wb(b, kDt);
  const RoverHardwareErrors& ea = wa.hardware_errors().of(RoverId::kSrr2k);
  const RoverHardwareErrors& eb = wb.hardware_errors().of(RoverId::kSrr2k);
  EXPECT_EQ(ea.camera_yaw_rad, eb.camera_yaw_rad);
  EXPECT_EQ(ea.arm_reach_m, eb.arm_reach_m);
  EXPECT_EQ(ea.force_gain, eb.force_gain);
  const HardwareErrors other = draw_hardware_errors(scale_one(6));
  EXPECT_NE(other.of(RoverId::kSrr2k).camera_yaw_rad, ea.camera_yaw_rad);
  EXPECT_NE(wa.hardware_errors().of(RoverId::kSrr).camera_yaw_rad, ea.camera_yaw_rad)
      << "each rover draws its own build";
}

// Over 400 builds each drawn quantity has its configured σ (within 12 %, the sampling error of
// 400 draws of a ±3σ-truncated normal is ~4 %) and never exceeds 3σ.
TEST(HardwareErrorsTest, DrawsHaveTheConfiguredSigmaAndStayWithinThreeSigma) {
  const HardwareErrorConfig c = scale_one(0);
  std::vector<double> camera_x, camera_yaw, baseline, ft_gain, coupling, arm, site_xy, site_yaw;
  for (int seed = 1; seed <= 200; ++seed) {
    const HardwareErrors e = draw_hardware_errors(scale_one(seed));
    const SiteErrors& s = e.site;
    for (double v : {s.storage_x_m, s.storage_y_m, s.structure_x_m, s.structure_y_m}) {
      site_xy.push_back(v / c.site_position_sigma_m);
    }
    site_yaw.push_back(s.storage_yaw_rad / c.site_heading_sigma_rad);
    site_yaw.push_back(s.structure_yaw_rad / c.site_heading_sigma_rad);
    for (const RoverHardwareErrors& r : e.rovers) {
      camera_x.push_back(r.camera_x_m / c.camera_position_sigma_m);
      camera_yaw.push_back(r.camera_yaw_rad / c.camera_angle_sigma_rad);
      baseline.push_back(r.baseline_fraction / c.stereo_baseline_sigma);
      ft_gain.push_back((r.force_gain(1, 1) - 1.0) / c.ft_gain_sigma);
      coupling.push_back(r.torque_gain(0, 2) / c.ft_coupling_sigma);
      arm.push_back(r.arm_reach_m / c.arm_sigma_m);
    }
  }
  for (const std::vector<double>* v :
       {&camera_x, &camera_yaw, &baseline, &ft_gain, &coupling, &arm, &site_xy, &site_yaw}) {
    double s2 = 0.0, worst = 0.0;
    for (double x : *v) {
      s2 += x * x / static_cast<double>(v->size());
      worst = std::max(worst, std::abs(x));
    }
    EXPECT_NEAR(std::sqrt(s2), 0.986, 0.12);  // σ of N(0, 1) truncated at ±3
    EXPECT_LE(worst, 3.0);
  }
}

// The camera as built is the design's rig moved by the drawn rigid error in the chassis frame,
// its baseline and focal lengths scaled by theirs.
TEST(HardwareErrorsTest, TheCameraAsBuiltIsTheDesignMovedByTheDraw) {
  const HardwareErrors errors = draw_hardware_errors(scale_one(3));
  const core::StereoCameraConfig design;
  const core::StereoCameraConfig built = camera_as_built(design, errors, RoverId::kSrr);
  const RoverHardwareErrors& e = errors.of(RoverId::kSrr);
  Eigen::Isometry3d delta = Eigen::Isometry3d::Identity();
  delta.translate(Eigen::Vector3d(e.camera_x_m, e.camera_y_m, e.camera_z_m));
  delta.rotate(Eigen::AngleAxisd(e.camera_yaw_rad, Eigen::Vector3d::UnitZ()) *
               Eigen::AngleAxisd(e.camera_pitch_rad, Eigen::Vector3d::UnitY()) *
               Eigen::AngleAxisd(e.camera_roll_rad, Eigen::Vector3d::UnitX()));
  const Eigen::Matrix4d expected = (delta * design.chassis_from_rig()).matrix();
  EXPECT_TRUE(built.chassis_from_rig().matrix().isApprox(expected, 1e-12));
  EXPECT_DOUBLE_EQ(built.baseline_m, design.baseline_m * (1.0 + e.baseline_fraction));
  EXPECT_DOUBLE_EQ(built.fx_px, design.fx_px * (1.0 + e.focal_length_fraction));
  EXPECT_GT((built.chassis_from_rig().translation() - design.chassis_from_rig().translation()).norm(), 0.0);
  const HardwareErrors none = draw_hardware_errors(HardwareErrorConfig{});
  const core::StereoCameraConfig same = camera_as_built(design, none, RoverId::kSrr);
  EXPECT_EQ(same.mount_pitch_rad, design.mount_pitch_rad);
  EXPECT_EQ(same.baseline_m, design.baseline_m);
}

// The world is built with the drawn arm and wheels (its config is the as-built one), and its F/T
// cell reads the drawn gain times the wrist's wrench (noise, drift and counts off).
TEST(HardwareErrorsTest, TheWorldCarriesTheDrawnArmWheelsAndSensorGain) {
  WorldConfig c = quiet_sensor_config();
  c.ft_sensor.force_bias_sigma_n = 0.0;
  c.ft_sensor.torque_bias_sigma_nm = 0.0;
  c.errors = scale_one(9);
  World w(c, kDt);
  const RoverHardwareErrors& e = w.hardware_errors().of(RoverId::kSrr2k);
  EXPECT_DOUBLE_EQ(w.config().srr2k.arm_reach_m, c.srr2k.arm_reach_m + e.arm_reach_m);
  EXPECT_DOUBLE_EQ(w.config().srr2k.carry_height_m, c.srr2k.carry_height_m + e.carry_height_m);
  EXPECT_DOUBLE_EQ(w.config().srr2k.wheel_radius_bias, c.srr2k.wheel_radius_bias + e.wheel_radius_fraction);
  w.command_body_velocity(RoverId::kSrr2k, {kSpeed, 0.0, 0.0});  // the follower ahead: a twist
  for (int i = 0; i < 400; ++i) w.step(kDt);
  const core::Wrench truth = w.true_wrench(RoverId::kSrr2k);
  const core::Wrench read = w.read_wrench(RoverId::kSrr2k);
  ASSERT_GT(truth.torque_nm.norm(), 0.1);
  EXPECT_TRUE(read.force_n.isApprox(e.force_gain * truth.force_n, 1e-9));
  EXPECT_TRUE(read.torque_nm.isApprox(e.torque_gain * truth.torque_nm, 1e-9));
}

// Each F/T cell's zero offset belongs to the cell, as built: a world reset (another world seed)
// keeps it, as the paper's repetitions keep their sensors and references (§4.1); another hardware
// seed is another cell. Read at rest with noise, drift and counts off: reading − truth = offset.
core::Wrench zero_offset(int world_seed, int hardware_seed, RoverId rover) {
  WorldConfig c = quiet_sensor_config();
  c.seed = world_seed;
  c.errors.hardware_seed = hardware_seed;
  World w(c, kDt);
  w.step(kDt);
  const core::Wrench read = w.read_wrench(rover), truth = w.true_wrench(rover);
  return core::Wrench{read.force_n - truth.force_n, read.torque_nm - truth.torque_nm};
}

TEST(HardwareErrorsTest, TheSensorsZeroOffsetFollowsTheHardwareSeedNotTheWorldSeed) {
  for (RoverId rover : {RoverId::kSrr, RoverId::kSrr2k}) {
    const core::Wrench a = zero_offset(3, 5, rover), reset = zero_offset(4, 5, rover);
    const core::Wrench other = zero_offset(3, 6, rover);
    EXPECT_LT((a.force_n - reset.force_n).norm(), 1e-9);
    EXPECT_LT((a.torque_nm - reset.torque_nm).norm(), 1e-12);
    EXPECT_GT(a.force_n.norm(), 0.05) << "σ 0.5 N per axis: a cell has an offset";
    EXPECT_GT((a.force_n - other.force_n).norm(), 0.05) << "another build, another offset";
  }
  EXPECT_GT((zero_offset(3, 5, RoverId::kSrr).force_n - zero_offset(3, 5, RoverId::kSrr2k).force_n).norm(), 0.05)
      << "each rover its own cell";
}

// The site: at scale 1 the stored beams and the structure's walls stand where the site map puts
// them moved and turned by the site's draw (±10 cm, ±2° at most); at scale 0 exactly at the map.
TEST(HardwareErrorsTest, TheStorageAndTheStructureStandAtTheMapPlusTheSiteDraw) {
  for (const double scale : {0.0, 1.0}) {
    WorldConfig c;
    c.errors = scale_one(4);
    c.errors.scale = scale;
    const World w(c, kDt);
    const SiteErrors& e = w.hardware_errors().site;
    if (scale == 0.0) {
      EXPECT_EQ(e.storage_x_m, 0.0);
      EXPECT_EQ(e.structure_yaw_rad, 0.0);
    } else {
      EXPECT_GT(std::hypot(e.storage_x_m, e.storage_y_m), 0.0);
      EXPECT_GT(std::abs(e.structure_yaw_rad), 0.0);
    }
    for (double v : {e.storage_x_m, e.storage_y_m, e.structure_x_m, e.structure_y_m}) EXPECT_LE(std::abs(v), 0.1);
    for (double v : {e.storage_yaw_rad, e.structure_yaw_rad}) EXPECT_LE(std::abs(v), 2.0 * M_PI / 180.0 + 1e-12);
    const double storage_yaw = c.storage.yaw_rad + e.storage_yaw_rad;
    const Eigen::Vector2d storage(c.storage.x_m + e.storage_x_m, c.storage.y_m + e.storage_y_m);
    const Eigen::Vector2d structure(c.structure.x_m + e.structure_x_m, c.structure.y_m + e.structure_y_m);
    const double structure_yaw = c.structure.yaw_rad + e.structure_yaw_rad;
    int stored = 0;
    Eigen::Vector2d walls = Eigen::Vector2d::Zero();
    for (const core::BeamState& b : w.truth().beams) {
      const Eigen::Vector2d p = b.pose.position_m.head<2>();
      if (b.where == "storage") {
        const double along = (stored - (c.storage.count - 1) / 2.0) * c.storage.spacing_m;
        const Eigen::Vector2d expected = storage + along * Eigen::Vector2d(std::cos(storage_yaw), std::sin(storage_yaw));
        EXPECT_NEAR((p - expected).norm(), 0.0, 1e-6) << "stored beam " << stored << " at scale " << scale;
        EXPECT_NEAR(b.pose.yaw_rad(), storage_yaw, 1e-6);
        ++stored;
      } else if (b.where == "structure" && b.course == 0) {
        walls += p / 4.0;
        if (b.id == 0) {
          EXPECT_NEAR(b.pose.yaw_rad(), structure_yaw, 1e-9) << "wall 0 at scale " << scale;
        }
      }
    }
    EXPECT_EQ(stored, c.storage.count);
    EXPECT_NEAR((walls - structure).norm(), 0.0, 1e-9) << "the structure's centre at scale " << scale;
    EXPECT_NEAR(w.structure_slot_pose(0).yaw_rad(), structure_yaw, 1e-12);
  }
}

}  // namespace
}  // namespace rcc::sim
