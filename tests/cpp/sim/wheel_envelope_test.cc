// The ground a rigid wheel stands on (cpp/sim/src/wheel_envelope.h): a wheel of zero width is the
// envelope along its rolling direction alone; a tyre of width w stands on the highest point of
// the ground under its footprint, ±w/2 across the axle.
#include <cmath>

#include <gtest/gtest.h>

#include "wheel_envelope.h"

namespace rcc::sim::detail {
namespace {

// Ground that varies along and across any heading: bumps of a few mm at 0.1–1 m wavelengths.
double bumpy(double x, double y) {
  return 0.004 * std::sin(7.0 * x + 3.0 * y) + 0.003 * std::cos(11.0 * y - 2.0 * x) +
         0.002 * std::sin(31.0 * x * y);
}

// The rigid wheel of zero width: five points along d, the lift added to the ground's height.
double along_only(double cx, double cy, double dx, double dy, double r) {
  double z = -1e9;
  for (double f : {-0.5, -0.25, 0.0, 0.25, 0.5}) {
    const double s = f * r;
    const double lift = std::sqrt(r * r - s * s) - r;
    z = std::max(z, bumpy(cx + s * dx, cy + s * dy) + lift);
  }
  return z;
}

// Width 0 is the zero-width wheel to the last bit, whatever the ground does across the axle.
TEST(WheelEnvelope, AWheelOfZeroWidthStandsWhereTheRigidWheelAlongItsPathStands) {
  for (int k = 0; k < 50; ++k) {
    const double cx = -2.0 + 0.083 * k, cy = 1.0 - 0.047 * k, heading = 0.37 * k;
    const double dx = std::cos(heading), dy = std::sin(heading);
    for (double r : {0.075, 0.10}) {
      EXPECT_EQ(wheel_ground_z(bumpy, cx, cy, dx, dy, r, 0.0), along_only(cx, cy, dx, dy, r))
          << "at (" << cx << ", " << cy << ") heading " << heading;
    }
  }
}

// A tyre never stands lower than the same wheel without width (its footprint holds the other's).
TEST(WheelEnvelope, AWideTyreNeverStandsLowerThanTheZeroWidthWheel) {
  for (int k = 0; k < 50; ++k) {
    const double cx = 0.5 - 0.061 * k, cy = -1.0 + 0.029 * k, heading = -0.53 * k;
    const double dx = std::cos(heading), dy = std::sin(heading);
    EXPECT_GE(wheel_ground_z(bumpy, cx, cy, dx, dy, 0.075, 0.09),
              wheel_ground_z(bumpy, cx, cy, dx, dy, 0.075, 0.0));
  }
}

// A 2 cm step running along the rolling direction, 3 cm beside the wheel centre: a tyre wider
// than 6 cm reaches it and stands on top; a narrower one, or the zero-width wheel, stays below.
// Turned by 90° (rolling along y, the step beside it in −x) the same, across the turned axle.
TEST(WheelEnvelope, ATyreStraddlingAStepAcrossItsAxleStandsOnTheStep) {
  const double step_m = 0.02;
  auto left_step = [&](double, double y) { return y > 0.03 ? step_m : 0.0; };
  auto behind_step = [&](double x, double) { return x < -0.03 ? step_m : 0.0; };
  for (double r : {0.075, 0.10}) {
    EXPECT_EQ(wheel_ground_z(left_step, 0.0, 0.0, 1.0, 0.0, r, 0.0), 0.0);
    EXPECT_EQ(wheel_ground_z(left_step, 0.0, 0.0, 1.0, 0.0, r, 0.04), 0.0);
    EXPECT_EQ(wheel_ground_z(left_step, 0.0, 0.0, 1.0, 0.0, r, 0.08), step_m);
    EXPECT_EQ(wheel_ground_z(behind_step, 0.0, 0.0, 0.0, 1.0, r, 0.0), 0.0);
    EXPECT_EQ(wheel_ground_z(behind_step, 0.0, 0.0, 0.0, 1.0, r, 0.08), step_m);
  }
}

}  // namespace
}  // namespace rcc::sim::detail
