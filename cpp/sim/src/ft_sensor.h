// Room: the wrist F/T sensor (internal to rcc_sim).
//
// A small six-axis strain-gauge cell of the ATI Mini45 class (FtSensorConfig). The sensor's
// input is the wrench carried by its compliant element (the wrist springs' deflection, see
// arm.cc): no solver residual reaches it. Per sample, for each axis:
//   reading = quantise(clamp(G · wrench + bias + drift + noise, ±range), resolution)
// G: the cell's gain and cross-axis coupling as built (identity unless set_gain).
// bias: N(0, bias_sigma) drawn once per run; drift: a random walk, its increment over the time
// since the previous sample N(0, drift·√Δt); noise: white, σ = density · √(rate / 2) (the
// sensor's band is its Nyquist band); quantise: round to the nearest count.
#pragma once

#include <cstdint>

#include "random.h"
#include "rcc/core/wrench.h"
#include "rcc/sim/world_config.h"

namespace rcc::sim::detail {

class FtSensor {
 public:
  FtSensor(const FtSensorConfig& config, std::uint64_t bias_seed, std::uint64_t noise_seed);

  /// One sample of `wrench` (sensor frame) at world time now_s.
  core::Wrench read(const core::Wrench& wrench, double now_s);
  /// The cell as built: its reading of a wrench is (force_gain · F, torque_gain · T) before the
  /// bias, drift, noise, range and counts (hardware_errors.h). Unset: the identity, exactly.
  void set_gain(const Eigen::Matrix3d& force_gain, const Eigen::Matrix3d& torque_gain);
  /// Per-sample white-noise σ of the force and torque axes (N, N·m).
  double force_noise_sigma_n() const;
  double torque_noise_sigma_nm() const;

 private:
  FtSensorConfig cfg_;
  core::Wrench offset_;  // bias + drift so far
  Gaussian noise_;
  double last_read_s_ = 0.0;
  bool read_before_ = false;
  bool gained_ = false;
  Eigen::Matrix3d force_gain_ = Eigen::Matrix3d::Identity();
  Eigen::Matrix3d torque_gain_ = Eigen::Matrix3d::Identity();
};

/// Rounds `value` to the nearest multiple of `step` (no rounding when step is 0).
double quantise(double value, double step);

}  // namespace rcc::sim::detail
