// The F/T sensor model (cpp/sim/src/ft_sensor.h): each test states the sensor property it expects.
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "ft_sensor.h"

namespace rcc::sim::detail {
namespace {

FtSensorConfig noiseless() {
  FtSensorConfig c;
  c.force_noise_density_n_per_rthz = 0.0;
  c.torque_noise_density_nm_per_rthz = 0.0;
  c.force_bias_sigma_n = 0.0;
  c.torque_bias_sigma_nm = 0.0;
  c.force_drift_n_per_rts = 0.0;
  c.torque_drift_nm_per_rts = 0.0;
  return c;
}

// Every reading is a whole number of counts: 1/8 N and 1/376 N·m for the Mini45 SI-290-10 class.
TEST(FtSensor, ReadingsAreWholeCountsOfTheResolution) {
  FtSensorConfig c;  // defaults: noise, bias, drift on
  FtSensor s(c, 1, 2);
  core::Wrench w;
  w.force_n = {1.01, -2.3, 30.07};
  w.torque_nm = {0.123, -0.456, 1.789};
  for (int i = 0; i < 100; ++i) {
    const core::Wrench r = s.read(w, i * 0.005);
    for (int k = 0; k < 3; ++k) {
      const double fc = r.force_n[k] / c.force_resolution_n;
      const double tc = r.torque_nm[k] / c.torque_resolution_nm;
      EXPECT_NEAR(fc, std::round(fc), 1e-9);
      EXPECT_NEAR(tc, std::round(tc), 1e-6);
    }
  }
}

// Without noise, a value is read to the nearest count, and saturates at the range.
TEST(FtSensor, QuantisesToTheNearestCountAndSaturates) {
  FtSensorConfig c = noiseless();
  FtSensor s(c, 1, 2);
  core::Wrench w;
  w.force_n = {0.06, 0.07, 1000.0};
  w.torque_nm = {1.0 / 376.0 * 0.49, 1.0 / 376.0 * 0.51, -50.0};
  const core::Wrench r = s.read(w, 0.0);
  EXPECT_DOUBLE_EQ(r.force_n.x(), 0.0);
  EXPECT_DOUBLE_EQ(r.force_n.y(), 0.125);
  EXPECT_DOUBLE_EQ(r.force_n.z(), 290.0);
  EXPECT_DOUBLE_EQ(r.torque_nm.x(), 0.0);
  EXPECT_NEAR(r.torque_nm.y(), 1.0 / 376.0, 1e-12);
  EXPECT_NEAR(r.torque_nm.z(), -10.0, 1.0 / 376.0);
}

// The white noise per sample is the noise density over the sensor's band: σ = d·√(rate/2).
TEST(FtSensor, NoisePerSampleFollowsTheNoiseDensity) {
  FtSensorConfig c = noiseless();
  c.force_resolution_n = 0.0;
  c.torque_resolution_nm = 0.0;
  c.force_noise_density_n_per_rthz = 0.02;
  c.torque_noise_density_nm_per_rthz = 0.001;
  FtSensor s(c, 1, 2);
  std::vector<double> f, t;
  for (int i = 0; i < 20000; ++i) {
    const core::Wrench r = s.read(core::Wrench{}, i * 0.005);
    f.push_back(r.force_n.y());
    t.push_back(r.torque_nm.z());
  }
  auto sd = [](const std::vector<double>& v) {
    double m = 0, q = 0;
    for (double x : v) m += x / v.size();
    for (double x : v) q += (x - m) * (x - m) / v.size();
    return std::sqrt(q);
  };
  EXPECT_NEAR(sd(f), 0.02 * std::sqrt(100.0), 0.01 * 0.2);
  EXPECT_NEAR(sd(t), 0.001 * std::sqrt(100.0), 0.0005 * 0.2);
}

// The bias drifts as a random walk: after time T its spread is drift·√T (over many sensors).
TEST(FtSensor, BiasDriftsAsARandomWalk) {
  FtSensorConfig c = noiseless();
  c.force_resolution_n = 0.0;
  c.force_drift_n_per_rts = 0.01;
  double sum2 = 0.0;
  const int sensors = 400;
  for (int k = 0; k < sensors; ++k) {
    FtSensor s(c, 1000 + k, 5000 + k);
    double last = 0.0;
    for (int i = 0; i <= 100; ++i) last = s.read(core::Wrench{}, i * 1.0).force_n.x();  // 100 s
    sum2 += last * last / sensors;
  }
  EXPECT_NEAR(std::sqrt(sum2), 0.01 * std::sqrt(100.0), 0.02);
}

}  // namespace
}  // namespace rcc::sim::detail
