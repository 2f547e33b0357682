// The errors of each rover's build (see rcc/sim/hardware_errors.h for the law).
#include "rcc/sim/hardware_errors.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>

#include "random.h"

namespace rcc::sim {
namespace {

constexpr std::uint64_t kStreamHardware = 11;
constexpr std::uint64_t kStreamSite = 12;
constexpr double kTruncateSigmas = 3.0;

/// N(0, 1) truncated at ±3 by redrawing: a build outside its tolerance is rejected.
double truncated_normal(detail::Gaussian& gauss) {
  for (;;) {
    const double n = gauss.normal();
    if (std::abs(n) <= kTruncateSigmas) return n;
  }
}

Eigen::Matrix3d gain_matrix(detail::Gaussian& gauss, double gain_sigma, double coupling_sigma) {
  Eigen::Matrix3d g = Eigen::Matrix3d::Identity();
  for (int i = 0; i < 3; ++i) g(i, i) += gain_sigma * truncated_normal(gauss);
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      if (i != j) g(i, j) = coupling_sigma * truncated_normal(gauss);
    }
  }
  return g;
}

RoverHardwareErrors draw_rover(const HardwareErrorConfig& c, detail::Gaussian& gauss) {
  const double k = c.scale;
  RoverHardwareErrors e;
  e.camera_x_m = k * c.camera_position_sigma_m * truncated_normal(gauss);
  e.camera_y_m = k * c.camera_position_sigma_m * truncated_normal(gauss);
  e.camera_z_m = k * c.camera_position_sigma_m * truncated_normal(gauss);
  e.camera_roll_rad = k * c.camera_angle_sigma_rad * truncated_normal(gauss);
  e.camera_pitch_rad = k * c.camera_angle_sigma_rad * truncated_normal(gauss);
  e.camera_yaw_rad = k * c.camera_angle_sigma_rad * truncated_normal(gauss);
  e.baseline_fraction = k * c.stereo_baseline_sigma * truncated_normal(gauss);
  e.focal_length_fraction = k * c.focal_length_sigma * truncated_normal(gauss);
  e.force_gain = gain_matrix(gauss, k * c.ft_gain_sigma, k * c.ft_coupling_sigma);
  e.torque_gain = gain_matrix(gauss, k * c.ft_gain_sigma, k * c.ft_coupling_sigma);
  e.wheel_radius_fraction = k * c.wheel_radius_sigma * truncated_normal(gauss);
  e.lever_arm_m = k * c.lever_arm_sigma_m * truncated_normal(gauss);
  e.arm_reach_m = k * c.arm_sigma_m * truncated_normal(gauss);
  e.gripper_offset_y_m = k * c.arm_sigma_m * truncated_normal(gauss);
  e.carry_height_m = k * c.arm_sigma_m * truncated_normal(gauss);
  return e;
}

SiteErrors draw_site(const HardwareErrorConfig& c, detail::Gaussian& gauss) {
  const double p = c.scale * c.site_position_sigma_m;
  const double h = c.scale * c.site_heading_sigma_rad;
  SiteErrors e;
  e.storage_x_m = p * truncated_normal(gauss);
  e.storage_y_m = p * truncated_normal(gauss);
  e.storage_yaw_rad = h * truncated_normal(gauss);
  e.structure_x_m = p * truncated_normal(gauss);
  e.structure_y_m = p * truncated_normal(gauss);
  e.structure_yaw_rad = h * truncated_normal(gauss);
  return e;
}

void add_site_errors(WorldConfig& world, const SiteErrors& e) {
  world.storage.x_m += e.storage_x_m;
  world.storage.y_m += e.storage_y_m;
  world.storage.yaw_rad += e.storage_yaw_rad;
  world.structure.x_m += e.structure_x_m;
  world.structure.y_m += e.structure_y_m;
  world.structure.yaw_rad += e.structure_yaw_rad;
}

void add_arm_errors(RoverConfig& rover, const RoverHardwareErrors& e) {
  rover.wheel_radius_bias += e.wheel_radius_fraction;
  rover.arm_reach_m += e.arm_reach_m;
  rover.gripper_offset_y_m += e.gripper_offset_y_m;
  rover.carry_height_m += e.carry_height_m;
}

}  // namespace

HardwareErrors draw_hardware_errors(const HardwareErrorConfig& config) {
  HardwareErrors out;
  if (!(config.scale > 0.0)) return out;
  out.drawn = true;
  const auto seed = static_cast<std::uint64_t>(config.hardware_seed);
  for (int r = 0; r < core::kRoverCount; ++r) {
    detail::Gaussian gauss(detail::mix_seed(seed, kStreamHardware + 100 * static_cast<std::uint64_t>(r)));
    out.rovers[static_cast<std::size_t>(r)] = draw_rover(config, gauss);
  }
  detail::Gaussian site(detail::mix_seed(seed, kStreamSite));
  out.site = draw_site(config, site);
  return out;
}

WorldConfig as_built(const WorldConfig& world, const HardwareErrors& errors) {
  WorldConfig built = world;
  if (!errors.drawn) return built;
  add_arm_errors(built.srr, errors.of(core::RoverId::kSrr));
  add_arm_errors(built.srr2k, errors.of(core::RoverId::kSrr2k));
  add_site_errors(built, errors.site);
  return built;
}

core::StereoCameraConfig camera_as_built(const core::StereoCameraConfig& design,
                                         const HardwareErrors& errors, core::RoverId rover) {
  core::StereoCameraConfig built = design;
  if (!errors.drawn) return built;
  const RoverHardwareErrors& e = errors.of(rover);
  Eigen::Isometry3d delta = Eigen::Isometry3d::Identity();
  delta.translate(Eigen::Vector3d(e.camera_x_m, e.camera_y_m, e.camera_z_m));
  delta.rotate(Eigen::AngleAxisd(e.camera_yaw_rad, Eigen::Vector3d::UnitZ()) *
               Eigen::AngleAxisd(e.camera_pitch_rad, Eigen::Vector3d::UnitY()) *
               Eigen::AngleAxisd(e.camera_roll_rad, Eigen::Vector3d::UnitX()));
  const Eigen::Isometry3d rig = delta * design.chassis_from_rig();
  const Eigen::Matrix3d& r = rig.linear();
  built.mount_x_m = rig.translation().x();
  built.mount_y_m = rig.translation().y();
  built.mount_z_m = rig.translation().z();
  // Z-Y-X angles of r = Rz(yaw) Ry(pitch) Rx(roll) (stereo_camera.h), |pitch| < 90°.
  built.mount_pitch_rad = -std::asin(std::clamp(r(2, 0), -1.0, 1.0));
  built.mount_roll_rad = std::atan2(r(2, 1), r(2, 2));
  built.mount_yaw_rad = std::atan2(r(1, 0), r(0, 0));
  built.baseline_m = design.baseline_m * (1.0 + e.baseline_fraction);
  built.fx_px = design.fx_px * (1.0 + e.focal_length_fraction);
  built.fy_px = design.fy_px * (1.0 + e.focal_length_fraction);
  return built;
}

}  // namespace rcc::sim
