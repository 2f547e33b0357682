// The errors of each rover's build, drawn from [world.errors] (sim::HardwareErrorConfig): where the
// world as built differs from the design the software believes (config/*.toml's nominal values).
//
// Law: per rover r, each quantity q is σ_q · scale · n, n ~ N(0, 1) truncated at ±3 (redrawn
// beyond), drawn in a fixed order from the stream mix_seed(hardware_seed, 11 + 100·r): the same
// hardware seed gives the same rover whatever the world's seed, and a world reset does not
// change it. The site (the storage rack's and the structure's placement against the site map,
// config world.storage and world.structure) is drawn the same way from its own stream
// mix_seed(hardware_seed, 12): storage x, y, yaw, then structure x, y, yaw. scale 0 draws
// nothing: every error is 0 and as_built() returns its input unchanged, so the world is the
// nominal one bit for bit.
//
// Who reads them: the world (as_built: arm, wheels, lever arm, the rack's and the structure's
// placement; the F/T gains in its sensor model) and the simulated plant's renderer
// (camera_as_built), and tests and truth reports. Never the executive's control code (cpp/core,
// cpp/executive) or the supervisor's decisions: a test (tests/python/test_belief_truth.py) fails
// if they name them.
//
// Frames: the camera's error is a small rigid motion of its rig in the chassis frame,
// chassis_from_rig(as built) = Trans(x, y, z) · Rz(yaw) Ry(pitch) Rx(roll) · chassis_from_rig(design).
#pragma once

#include <array>

#include <Eigen/Core>

#include "rcc/core/plant.h"
#include "rcc/core/stereo_camera.h"
#include "rcc/sim/world_config.h"

namespace rcc::sim {

struct RoverHardwareErrors {
  // Camera rig pose error in the chassis frame.
  double camera_x_m = 0.0, camera_y_m = 0.0, camera_z_m = 0.0;
  double camera_roll_rad = 0.0, camera_pitch_rad = 0.0, camera_yaw_rad = 0.0;
  double baseline_fraction = 0.0;      // baseline as built = design · (1 + this)
  double focal_length_fraction = 0.0;  // fx, fy as built = design · (1 + this)
  // F/T sensor: reading = G · wrench, G = I + diag(gain) + coupling (off-diagonal), forces and
  // torques each their own 3 × 3.
  Eigen::Matrix3d force_gain = Eigen::Matrix3d::Identity();
  Eigen::Matrix3d torque_gain = Eigen::Matrix3d::Identity();
  double wheel_radius_fraction = 0.0;  // added to the rover's wheel_radius_bias
  double lever_arm_m = 0.0;            // added to world.wrist.sensor_to_grasp_m for this rover
  double arm_reach_m = 0.0;            // added to the rover's arm_reach_m
  double gripper_offset_y_m = 0.0;     // ... gripper_offset_y_m
  double carry_height_m = 0.0;         // ... carry_height_m
};

// Where the site stands against its map: added to world.storage and world.structure.
struct SiteErrors {
  double storage_x_m = 0.0, storage_y_m = 0.0, storage_yaw_rad = 0.0;
  double structure_x_m = 0.0, structure_y_m = 0.0, structure_yaw_rad = 0.0;
};

struct HardwareErrors {
  std::array<RoverHardwareErrors, core::kRoverCount> rovers{};  // by core::RoverId
  SiteErrors site{};
  bool drawn = false;  // false: scale 0, every error 0

  const RoverHardwareErrors& of(core::RoverId id) const {
    return rovers[static_cast<std::size_t>(id)];
  }
};

/// The draws of `config` (see the header comment).
HardwareErrors draw_hardware_errors(const HardwareErrorConfig& config);

/// `world` with the drawn arm, wheel-radius errors in its rovers and the drawn site (storage and
/// structure moved and turned about their centres; the lever arm and the F/T gains are per rover
/// inside the world: World reads them from hardware_errors()). Unchanged when nothing is drawn.
WorldConfig as_built(const WorldConfig& world, const HardwareErrors& errors);

/// The camera as built: `design` with the rover's mount, baseline and focal-length errors (its
/// calib_* kept: the renderer ignores them). `design` itself when nothing is drawn.
core::StereoCameraConfig camera_as_built(const core::StereoCameraConfig& design,
                                         const HardwareErrors& errors, core::RoverId rover);

}  // namespace rcc::sim
