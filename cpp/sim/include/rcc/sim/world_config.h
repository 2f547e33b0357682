// [world]: every parameter of the simulated world (cpp/sim), declared once with key, range and
// unit (rcc/core/params.h). config/world.toml restates the defaults with how each was found.
// This header includes no ODE: rcc_config reads it into RccConfig like any other section.
//
// Frames: world z up; the team starts with the beam centre at (start_x_m, start_y_m) heading
// start_yaw_rad, SRR on the left (+y) and SRR2K on the right (−y) of the beam, as in Fig. 1 and
// §4.1 (leader SRR, follower on the right).
#pragma once

#include <string>

#include "rcc/core/beam_geometry.h"
#include "rcc/core/params.h"
#include "rcc/sim/terrain_config.h"

namespace rcc::sim {

/// ODE stepper settings. Determinism needs: one thread, a fixed step, and ODE's random generator
/// (QuickStep reorders constraints with it) seeded from `WorldConfig::seed` and saved/restored
/// around every step, so several worlds in one process do not disturb each other.
/// stepper: "direct" (the default: dWorldStep, ODE's Dantzig LCP, converged when it succeeds; a
/// step on which it fails is counted, World::solver_failed_steps) or "quickstep" (projected
/// Gauss-Seidel, quickstep_iterations sweeps: an unconverged answer whose residual shows in the
/// wrists; config/scenarios/quickstep_world.toml; docs/world.md).
/// direct_rest_slip_speed_mps: with the direct stepper, the least speed a wheel's force-dependent
/// slip is computed at (contact.cc), so that a wheel at rest keeps a regularised friction row.
struct SolverConfig {
  std::string stepper = "direct";
  double direct_rest_slip_speed_mps = 1.0e-5;
  int quickstep_iterations = 40;
  double sor_w = 1.3;
  double gravity_mps2 = 9.81;
  /// Stiffness and damping of the "rigid" joint rows (arm, axles, grasp): ERP/CFM from k, c.
  double joint_stiffness_n_per_m = 2.0e6;
  double joint_damping_ns_per_m = 2.0e4;
  /// Settling run at construction (bodies start ~1 cm above ground); time restarts at 0 after it.
  double settle_time_s = 1.0;
  /// A free beam (neither carried nor held) slower than rest_speed_mps and rest_rate_radps for
  /// rest_steps physics steps in a row comes to rest: ODE disables it, skips its rows until a
  /// contact with a moving body or a gripper wakes it, and its pose stays as it was. 0: never.
  double rest_speed_mps = 1.0e-3;
  double rest_rate_radps = 5.0e-3;
  int rest_steps = 40;

  template <class V>
  void visit(V& v) {
    v.text("stepper", stepper, {"quickstep", "direct"});
    v.real("direct_rest_slip_speed_mps", direct_rest_slip_speed_mps, {0.0, 0.01}, "m/s");
    v.integer("quickstep_iterations", quickstep_iterations, {1, 500});
    v.real("sor_w", sor_w, {0.1, 2.0});
    v.real("gravity_mps2", gravity_mps2, {0.0, 30.0}, "m/s²");
    v.real("joint_stiffness_n_per_m", joint_stiffness_n_per_m, {1.0e2, 1.0e9}, "N/m");
    v.real("joint_damping_ns_per_m", joint_damping_ns_per_m, {0.0, 1.0e7}, "N·s/m");
    v.real("settle_time_s", settle_time_s, {0.0, 10.0}, "s");
    v.real("rest_speed_mps", rest_speed_mps, {0.0, 0.1}, "m/s");
    v.real("rest_rate_radps", rest_rate_radps, {0.0, 1.0}, "rad/s");
    v.integer("rest_steps", rest_steps, {0, 100000});
  }
};

/// The wheels' drive trains: the speed servo holds the commanded wheel speed only on average.
/// Each wheel's speed ripples once per revolution (hub run-out, a slightly eccentric tyre) and
/// at the gear-mesh frequency, with amplitudes and phases drawn per wheel from the seed
/// (amplitude = the fraction here × a uniform factor in [0.5, 1.5]).
struct WheelDriveConfig {
  double ripple_once_per_rev = 0.02;   // fraction of the wheel speed
  double ripple_gear_mesh = 0.01;      // fraction of the wheel speed
  int gear_mesh_per_rev = 12;          // ripple periods per wheel revolution

  template <class V>
  void visit(V& v) {
    v.real("ripple_once_per_rev", ripple_once_per_rev, {0.0, 0.5});
    v.real("ripple_gear_mesh", ripple_gear_mesh, {0.0, 0.5});
    v.integer("gear_mesh_per_rev", gear_mesh_per_rev, {1, 200});
  }
};

/// One rover: chassis, four steered and driven wheels, a two-joint arm (vertical lift, forward
/// extension), wrist and gripper. Defaults are SRR's; srr2k_defaults() gives SRR2K's.
struct RoverConfig {
  double chassis_mass_kg = 20.0;
  double chassis_length_m = 0.50;
  double chassis_width_m = 0.30;
  double chassis_height_m = 0.12;
  double wheel_radius_m = 0.075;
  double wheel_width_m = 0.0;  // tyre: stands on the highest ground ±w/2 across its axle; 0: a disc
  double wheel_mass_kg = 0.5;
  double wheelbase_m = 0.40;
  double track_m = 0.40;
  double chassis_above_axle_m = 0.05;  // chassis centre above the wheel centres
  /// Gripper (grasp point) lateral offset from the chassis centre line, + left. SRR2K's gripper
  /// is not in line with its body centre (Fig. 1).
  double gripper_offset_y_m = 0.0;
  /// Grasp point ahead of the chassis centre and above the ground, in the carry pose.
  double arm_reach_m = 0.50;
  double carry_height_m = 0.40;
  double arm_mass_kg = 2.0;
  double lift_min_m = -0.40, lift_max_m = 0.10;
  double extend_min_m = -0.05, extend_max_m = 0.35;
  double arm_speed_mps = 0.05;       // position servo rate limit (setpoint speed)
  double wheel_torque_limit_nm = 8.0;
  double steer_rate_limit_radps = 0.8;
  double steer_gain_per_s = 10.0;
  /// Systematic effective-radius error of this rover's wheels on sand (fraction, + = rolls
  /// farther than the nominal radius says); the per-run spread adds to it.
  double wheel_radius_bias = 0.0;

  template <class V>
  void visit(V& v) {
    v.real("chassis_mass_kg", chassis_mass_kg, {1.0, 500.0}, "kg");
    v.real("chassis_length_m", chassis_length_m, {0.1, 3.0}, "m");
    v.real("chassis_width_m", chassis_width_m, {0.1, 3.0}, "m");
    v.real("chassis_height_m", chassis_height_m, {0.02, 1.0}, "m");
    v.real("wheel_radius_m", wheel_radius_m, {0.02, 0.5}, "m");
    v.real("wheel_width_m", wheel_width_m, {0.0, 0.5}, "m");
    v.real("wheel_mass_kg", wheel_mass_kg, {0.05, 20.0}, "kg");
    v.real("wheelbase_m", wheelbase_m, {0.1, 3.0}, "m");
    v.real("track_m", track_m, {0.1, 3.0}, "m");
    v.real("chassis_above_axle_m", chassis_above_axle_m, {-0.5, 0.5}, "m");
    v.real("gripper_offset_y_m", gripper_offset_y_m, {-1.0, 1.0}, "m");
    v.real("arm_reach_m", arm_reach_m, {0.1, 2.0}, "m");
    v.real("carry_height_m", carry_height_m, {0.1, 2.0}, "m");
    v.real("arm_mass_kg", arm_mass_kg, {0.1, 50.0}, "kg");
    v.real("lift_min_m", lift_min_m, {-2.0, 0.0}, "m");
    v.real("lift_max_m", lift_max_m, {0.0, 2.0}, "m");
    v.real("extend_min_m", extend_min_m, {-1.0, 0.0}, "m");
    v.real("extend_max_m", extend_max_m, {0.0, 2.0}, "m");
    v.real("arm_speed_mps", arm_speed_mps, {0.001, 2.0}, "m/s");
    v.real("wheel_torque_limit_nm", wheel_torque_limit_nm, {0.01, 1000.0}, "N·m");
    v.real("steer_rate_limit_radps", steer_rate_limit_radps, {0.01, 20.0}, "rad/s");
    v.real("steer_gain_per_s", steer_gain_per_s, {0.1, 200.0}, "1/s");
    v.real("wheel_radius_bias", wheel_radius_bias, {-0.2, 0.2});
  }
};

inline RoverConfig srr_defaults() {
  RoverConfig c;
  c.wheel_radius_bias = -0.0006;
  return c;
}

inline RoverConfig srr2k_defaults() {
  RoverConfig c;
  c.chassis_mass_kg = 35.0;
  c.chassis_length_m = 0.70;
  c.chassis_width_m = 0.40;
  c.chassis_height_m = 0.15;
  c.wheel_radius_m = 0.10;
  c.wheel_mass_kg = 0.8;
  c.wheelbase_m = 0.55;
  c.track_m = 0.52;
  c.chassis_above_axle_m = 0.06;
  c.gripper_offset_y_m = 0.15;
  c.arm_reach_m = 0.60;
  c.arm_mass_kg = 3.0;
  c.wheel_torque_limit_nm = 12.0;
  c.wheel_radius_bias = 0.0006;
  return c;
}

/// Per-run kinematic errors drawn from the seed: the reason an open-loop rover drifts out of
/// formation. Per rover: one wheel-radius error (bias + spread) and one steering offset shared by
/// its four wheels; per wheel on top: a radius error (tyre and hub tolerance) and a steering
/// offset (toe).
struct KinematicErrorConfig {
  double wheel_radius_sigma = 0.001;       // fraction of the nominal radius, per rover
  double steering_offset_sigma_rad = 0.0005;  // per rover
  double wheel_radius_per_wheel_sigma = 0.0005;      // fraction, per wheel
  double steering_offset_per_wheel_sigma_rad = 0.0002;  // per wheel

  template <class V>
  void visit(V& v) {
    v.real("wheel_radius_sigma", wheel_radius_sigma, {0.0, 0.1});
    v.real("steering_offset_sigma_rad", steering_offset_sigma_rad, {0.0, 0.2}, "rad");
    v.real("wheel_radius_per_wheel_sigma", wheel_radius_per_wheel_sigma, {0.0, 0.1});
    v.real("steering_offset_per_wheel_sigma_rad", steering_offset_per_wheel_sigma_rad, {0.0, 0.2}, "rad");
  }
};

/// Each rover's yaw-rate gyro, integrated into a heading beside the wheel odometry: the chassis'
/// rate about world up + a constant bias drawn per rover from the seed + white noise. Defaults:
/// an ADIS16470-class MEMS gyro's datasheet, in-run bias stability 8°/h (the residual after the
/// standstill calibration a rover makes before it moves) and angle random walk 0.34°/√h.
struct GyroConfig {
  double bias_sigma_radps = 3.9e-5;             // 8°/h
  double angle_random_walk_rad_per_rts = 9.9e-5;  // 0.34°/√h

  template <class V>
  void visit(V& v) {
    v.real("bias_sigma_radps", bias_sigma_radps, {0.0, 0.1}, "rad/s");
    v.real("angle_random_walk_rad_per_rts", angle_random_walk_rad_per_rts, {0.0, 0.1}, "rad/√s");
  }
};

/// The compliant wrist between arm and gripper: a slide along the beam (F_Y) and a twist about the
/// vertical (T_Z), each a physical spring–damper, plus a stiffer two-axis tilt (roll, pitch). Both
/// pivots sit at the F/T sensor origin, sensor_to_grasp_m behind the grasp point.
struct WristConfig {
  double yaw_stiffness_nm_per_rad = 120.0;
  double yaw_damping_nms_per_rad = 20.0;
  double lateral_stiffness_n_per_m = 2350.0;
  double lateral_damping_ns_per_m = 300.0;
  double tilt_stiffness_nm_per_rad = 20.0;
  double tilt_damping_nms_per_rad = 2.0;
  /// x distance (sensor frame) from the sensor origin to the grasp point, as designed (each
  /// rover's build adds its drawn lever-arm error, [world.errors]); the controller believes
  /// control.lateral_force_lever_arm_m (Eq. 5's T_FY = l · F_Y).
  double sensor_to_grasp_m = 0.04;
  /// grip() attaches a beam end whose grasp point lies within this distance of the gripper's.
  double grasp_reach_m = 0.03;
  /// The F/T reading adds the dampers' force to the springs' (T_Z = k·θ + c·θ̇, F_Y = k·s + c·ṡ,
  /// rates from the deflection step to step), as a cell in series with both carries. Off: springs.
  bool reading_includes_damping = false;

  template <class V>
  void visit(V& v) {
    v.flag("reading_includes_damping", reading_includes_damping);
    v.real("yaw_stiffness_nm_per_rad", yaw_stiffness_nm_per_rad, {0.1, 1.0e6}, "N·m/rad");
    v.real("yaw_damping_nms_per_rad", yaw_damping_nms_per_rad, {0.0, 1.0e5}, "N·m·s/rad");
    v.real("lateral_stiffness_n_per_m", lateral_stiffness_n_per_m, {1.0, 1.0e7}, "N/m");
    v.real("lateral_damping_ns_per_m", lateral_damping_ns_per_m, {0.0, 1.0e6}, "N·s/m");
    v.real("tilt_stiffness_nm_per_rad", tilt_stiffness_nm_per_rad, {0.1, 1.0e6}, "N·m/rad");
    v.real("tilt_damping_nms_per_rad", tilt_damping_nms_per_rad, {0.0, 1.0e5}, "N·m·s/rad");
    v.real("sensor_to_grasp_m", sensor_to_grasp_m, {-1.0, 1.0}, "m");
    v.real("grasp_reach_m", grasp_reach_m, {0.001, 0.5}, "m");
  }
};

/// The wrist F/T sensor, modelled on a small six-axis strain-gauge cell of the ATI Mini45 class
/// (SI-290-10 calibration: ±290 N, ±10 N·m; counts of 1/8 N and 1/376 N·m). Per sample: the
/// strain of the compliant element (the wrench) + a bias (drawn per run) that drifts as a random
/// walk + white noise of the given density over the sampling band (σ = density · √(rate / 2)),
/// quantised to the resolution and saturated at the range. All draws from the one seed.
struct FtSensorConfig {
  double force_resolution_n = 0.125;
  double torque_resolution_nm = 1.0 / 376.0;
  double force_noise_density_n_per_rthz = 0.01;
  double torque_noise_density_nm_per_rthz = 0.0005;
  double force_bias_sigma_n = 0.5;
  double torque_bias_sigma_nm = 0.02;
  double force_drift_n_per_rts = 0.002;      // random-walk drift of the bias, N/√s
  double torque_drift_nm_per_rts = 0.0002;   // N·m/√s
  double force_range_n = 290.0;
  double torque_range_nm = 10.0;
  /// The sensor's own output rate (its filter's band is half of it); the executive reads it at
  /// the timing's F/T rate, 200 Hz by default.
  double sample_rate_hz = 200.0;

  template <class V>
  void visit(V& v) {
    v.real("force_resolution_n", force_resolution_n, {0.0, 10.0}, "N");
    v.real("torque_resolution_nm", torque_resolution_nm, {0.0, 1.0}, "N·m");
    v.real("force_noise_density_n_per_rthz", force_noise_density_n_per_rthz, {0.0, 10.0}, "N/√Hz");
    v.real("torque_noise_density_nm_per_rthz", torque_noise_density_nm_per_rthz, {0.0, 1.0}, "N·m/√Hz");
    v.real("force_bias_sigma_n", force_bias_sigma_n, {0.0, 100.0}, "N");
    v.real("torque_bias_sigma_nm", torque_bias_sigma_nm, {0.0, 10.0}, "N·m");
    v.real("force_drift_n_per_rts", force_drift_n_per_rts, {0.0, 10.0}, "N/√s");
    v.real("torque_drift_nm_per_rts", torque_drift_nm_per_rts, {0.0, 1.0}, "N·m/√s");
    v.real("force_range_n", force_range_n, {1.0, 1.0e4}, "N");
    v.real("torque_range_nm", torque_range_nm, {0.1, 1.0e3}, "N·m");
    v.real("sample_rate_hz", sample_rate_hz, {1.0, 1.0e5}, "Hz");
  }
};

/// The four-sided structure: four walls of stacked beams around (x_m, y_m); the front wall (the
/// one facing −x, toward the arriving team) is the one the team builds on. Each course is offset
/// laterally by ±lateral_offset_m from the one below (alternately), and its cones sit in the
/// holes of the one below.
struct StructureConfig {
  double x_m = 6.0;
  double y_m = 0.0;
  double yaw_rad = 0.0;
  double side_m = 2.3;           // distance between opposite walls' centre lines
  double lateral_offset_m = 0.10;
  int courses_built = 1;

  template <class V>
  void visit(V& v) {
    v.real("x_m", x_m, {-50.0, 50.0}, "m");
    v.real("y_m", y_m, {-50.0, 50.0}, "m");
    v.real("yaw_rad", yaw_rad, {-3.2, 3.2}, "rad");
    v.real("side_m", side_m, {0.5, 10.0}, "m");
    v.real("lateral_offset_m", lateral_offset_m, {0.0, 0.5}, "m");
    v.integer("courses_built", courses_built, {0, 10});
  }
};

/// Storage: beams lying across two supports, side by side along x, ready to be picked up.
struct StorageConfig {
  double x_m = -3.0;
  double y_m = 0.0;
  double yaw_rad = 0.0;  // the rack turned about its centre: beams along its y, supports along its x
  int count = 2;
  double spacing_m = 0.4;
  double support_height_m = 0.30;
  double support_gap_m = 0.12;  // each support this far inboard of the cone above it

  template <class V>
  void visit(V& v) {
    v.real("x_m", x_m, {-50.0, 50.0}, "m");
    v.real("y_m", y_m, {-50.0, 50.0}, "m");
    v.real("yaw_rad", yaw_rad, {-3.2, 3.2}, "rad");
    v.integer("count", count, {0, 10});
    v.real("spacing_m", spacing_m, {0.1, 5.0}, "m");
    v.real("support_height_m", support_height_m, {0.05, 2.0}, "m");
    v.real("support_gap_m", support_gap_m, {0.0, 0.6}, "m");
  }
};

/// [world.errors]: what a real build of each rover gets wrong against its design, drawn per rover
/// from hardware_seed (the rover's build: its own random stream, independent of the world's seed,
/// so it stays fixed across world resets and trials; a campaign varies it explicitly). Each draw
/// is N(0, σ · scale) truncated at ±3σ · scale; scale 0 draws nothing and builds the nominal
/// world exactly. The world (cpp/sim) and the renderer (its cameras as built) use the drawn
/// values; the software (the executive's control, the estimator, the supervisor) knows only the
/// nominal config and its own calibration (sim/hardware_errors.h). σ per quantity:
///   camera mount: position per axis (m), angle per axis (rad), in the chassis frame
///   stereo: baseline and focal length (fraction)
///   F/T: gain per axis (fraction), cross-axis coupling per off-diagonal term (fraction), within
///        the forces and within the torques
///   wheels: effective radius of the rover's four (fraction)
///   wrist: sensor-to-grasp lever arm (m)
///   arm: grasp point in the carry pose, per axis: reach, lateral offset, height (m)
///   site: the storage rack's and the structure's position per axis (m) and heading (rad), each
///        landmark its own draw (the site's stream, not a rover's)
struct HardwareErrorConfig {
  double scale = 0.0;
  int hardware_seed = 1;
  double camera_position_sigma_m = 0.002;
  double camera_angle_sigma_rad = 0.0035;
  double stereo_baseline_sigma = 0.001;
  double focal_length_sigma = 0.002;
  double ft_gain_sigma = 0.01;
  double ft_coupling_sigma = 0.005;
  double wheel_radius_sigma = 0.002;
  double lever_arm_sigma_m = 0.001;
  double arm_sigma_m = 0.002;
  double site_position_sigma_m = 0.1 / 3.0;                 // ±10 cm at the ±3σ truncation
  double site_heading_sigma_rad = 2.0 * 3.14159265358979323846 / 180.0 / 3.0;  // ±2°

  template <class V>
  void visit(V& v) {
    v.real("scale", scale, {0.0, 10.0});
    v.integer("hardware_seed", hardware_seed, {0, 2147483647});
    v.real("camera_position_sigma_m", camera_position_sigma_m, {0.0, 0.1}, "m");
    v.real("camera_angle_sigma_rad", camera_angle_sigma_rad, {0.0, 0.1}, "rad");
    v.real("stereo_baseline_sigma", stereo_baseline_sigma, {0.0, 0.1});
    v.real("focal_length_sigma", focal_length_sigma, {0.0, 0.1});
    v.real("ft_gain_sigma", ft_gain_sigma, {0.0, 0.2});
    v.real("ft_coupling_sigma", ft_coupling_sigma, {0.0, 0.2});
    v.real("wheel_radius_sigma", wheel_radius_sigma, {0.0, 0.05});
    v.real("lever_arm_sigma_m", lever_arm_sigma_m, {0.0, 0.05}, "m");
    v.real("arm_sigma_m", arm_sigma_m, {0.0, 0.05}, "m");
    v.real("site_position_sigma_m", site_position_sigma_m, {0.0, 0.5}, "m");
    v.real("site_heading_sigma_rad", site_heading_sigma_rad, {0.0, 0.1}, "rad");
  }
};

struct WorldConfig {
  int seed = 1;
  /// Start with a beam held by both grippers (the transport experiments of §4.1).
  bool start_grasped = true;
  double start_x_m = 0.0;
  double start_y_m = 0.0;
  double start_yaw_rad = 0.0;
  /// The rovers' wheels, chassis, arm links and wrists collide with the walls and the rack (a
  /// contact force stops them); false: their contacts are logged (World::contacts) but pass
  /// through. false keeps the worlds of Tables I-III and the single-beam mission, whose storage
  /// supports stand 1 cm inside the SRR's inner wheels (docs/build.md, "Robot collisions").
  bool robots_collide = false;
  SolverConfig solver;
  TerrainConfig terrain;
  FurrowConfig furrows;
  SoilConfig soil;
  RutConfig ruts;
  WheelDriveConfig wheel_drive;
  RoverConfig srr = srr_defaults();
  RoverConfig srr2k = srr2k_defaults();
  KinematicErrorConfig kinematic_error;
  GyroConfig gyro;
  WristConfig wrist;
  FtSensorConfig ft_sensor;
  StructureConfig structure;
  StorageConfig storage;
  core::BeamGeometry beam;
  HardwareErrorConfig errors;

  template <class V>
  void visit(V& v) {
    v.integer("seed", seed, {0, 2147483647});
    v.flag("start_grasped", start_grasped);
    v.real("start_x_m", start_x_m, {-50.0, 50.0}, "m");
    v.real("start_y_m", start_y_m, {-50.0, 50.0}, "m");
    v.real("start_yaw_rad", start_yaw_rad, {-3.2, 3.2}, "rad");
    v.flag("robots_collide", robots_collide);
    v.section("solver", solver);
    v.section("terrain", terrain);
    v.section("furrows", furrows);
    v.section("soil", soil);
    v.section("ruts", ruts);
    v.section("wheel_drive", wheel_drive);
    v.section("srr", srr);
    v.section("srr2k", srr2k);
    v.section("kinematic_error", kinematic_error);
    v.section("gyro", gyro);
    v.section("wrist", wrist);
    v.section("ft_sensor", ft_sensor);
    v.section("structure", structure);
    v.section("storage", storage);
    v.section("beam", beam);
    v.section("errors", errors);
  }
};

}  // namespace rcc::sim
