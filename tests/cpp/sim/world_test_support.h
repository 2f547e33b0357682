// What the world's tests share (world_*_test.cc): the default physics step, the ideal and the
// quiet-sensor worlds, noise measures of a series, the twist of both wrists while driving, and
// the WorldTest fixture (a world to step, drive, steer and read).
//
// Conventions (rcc/core/wrench.h): the wrench the beam exerts on the gripper, sensor frame x
// forward, y left, z up. SRR is on the left of the beam (+y), SRR2K on the right (−y).
#pragma once

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "rcc/sim/world.h"

namespace rcc::sim::world_testing {

using core::RoverId;

constexpr double kDt = 0.005;   // the default physics step (config/rcc.toml)
constexpr double kSpeed = 0.02;  // m/s: 5 × the base speed, so the kinematic checks run quickly
constexpr double kLiveTwistChangeNm = 0.1;  // N·m: a twist that moves (~0.5 N·m in 4 s under way at V_B)

/// A flat, error-free world: the checks of signs and kinematics then see only the commanded
/// motion, not the seeded terrain and kinematic errors.
inline WorldConfig ideal_config() {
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
inline WorldConfig quiet_sensor_config() {
  WorldConfig c;
  c.ft_sensor.force_noise_density_n_per_rthz = 0.0;
  c.ft_sensor.torque_noise_density_nm_per_rthz = 0.0;
  c.ft_sensor.force_drift_n_per_rts = 0.0;
  c.ft_sensor.torque_drift_nm_per_rts = 0.0;
  c.ft_sensor.force_resolution_n = 0.0;
  c.ft_sensor.torque_resolution_nm = 0.0;
  return c;
}

inline double stddev(const std::vector<double>& v) {
  double m = 0.0;
  for (double x : v) m += x / static_cast<double>(v.size());
  double s = 0.0;
  for (double x : v) s += (x - m) * (x - m) / static_cast<double>(v.size());
  return std::sqrt(s);
}

/// σ of the sample-to-sample differences / √2: the white part of a series.
inline double white_sigma(const std::vector<double>& v) {
  std::vector<double> d;
  for (std::size_t i = 1; i < v.size(); ++i) d.push_back(v[i] - v[i - 1]);
  return stddev(d) / std::sqrt(2.0);
}

/// σ of the second differences / √6: the white part with the series' slope taken out too.
inline double curvature_sigma(const std::vector<double>& v) {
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

inline DrivingTwist twist_while_driving(const std::string& stepper) {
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

}  // namespace rcc::sim::world_testing
