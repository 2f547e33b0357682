// Room: the wrist F/T sensor (see ft_sensor.h for the model).
#include "ft_sensor.h"

#include <algorithm>
#include <cmath>

namespace rcc::sim::detail {

double quantise(double value, double step) {
  return step > 0.0 ? step * std::round(value / step) : value;
}

FtSensor::FtSensor(const FtSensorConfig& config, std::uint64_t bias_seed, std::uint64_t noise_seed)
    : cfg_(config), noise_(noise_seed) {
  Gaussian bias(bias_seed);
  for (int k = 0; k < 3; ++k) offset_.force_n[k] = cfg_.force_bias_sigma_n * bias.normal();
  for (int k = 0; k < 3; ++k) offset_.torque_nm[k] = cfg_.torque_bias_sigma_nm * bias.normal();
}

double FtSensor::force_noise_sigma_n() const {
  return cfg_.force_noise_density_n_per_rthz * std::sqrt(cfg_.sample_rate_hz / 2.0);
}

double FtSensor::torque_noise_sigma_nm() const {
  return cfg_.torque_noise_density_nm_per_rthz * std::sqrt(cfg_.sample_rate_hz / 2.0);
}

void FtSensor::set_gain(const Eigen::Matrix3d& force_gain, const Eigen::Matrix3d& torque_gain) {
  gained_ = true;
  force_gain_ = force_gain;
  torque_gain_ = torque_gain;
}

core::Wrench FtSensor::read(const core::Wrench& input, double now_s) {
  core::Wrench wrench = input;
  if (gained_) {
    wrench.force_n = force_gain_ * input.force_n;
    wrench.torque_nm = torque_gain_ * input.torque_nm;
  }
  const double elapsed = read_before_ ? std::max(now_s - last_read_s_, 0.0) : 0.0;
  last_read_s_ = now_s;
  read_before_ = true;
  const double root = std::sqrt(elapsed);
  for (int k = 0; k < 3; ++k) offset_.force_n[k] += cfg_.force_drift_n_per_rts * root * noise_.normal();
  for (int k = 0; k < 3; ++k) {
    offset_.torque_nm[k] += cfg_.torque_drift_nm_per_rts * root * noise_.normal();
  }
  const double sf = force_noise_sigma_n(), st = torque_noise_sigma_nm();
  core::Wrench out;
  for (int k = 0; k < 3; ++k) {
    const double f = wrench.force_n[k] + offset_.force_n[k] + sf * noise_.normal();
    out.force_n[k] = quantise(std::clamp(f, -cfg_.force_range_n, cfg_.force_range_n),
                              cfg_.force_resolution_n);
    const double t = wrench.torque_nm[k] + offset_.torque_nm[k] + st * noise_.normal();
    out.torque_nm[k] = quantise(std::clamp(t, -cfg_.torque_range_nm, cfg_.torque_range_nm),
                                cfg_.torque_resolution_nm);
  }
  return out;
}

}  // namespace rcc::sim::detail
