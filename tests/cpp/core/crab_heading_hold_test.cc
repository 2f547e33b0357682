// The crab's heading hold (crab_heading_hold.h): a chassis yawed counter-clockwise of its start is
// turned back clockwise and vice versa, the correction is bounded and slewed, the integral takes
// a steady slip rate to zero error on a simulated chassis, and a non-finite gyro holds.
#include "rcc/core/crab_heading_hold.h"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

namespace rcc::core {
namespace {

SteeringChannelConfig defaults() { return SteeringConfig{}.crab_heading; }

TEST(CrabHeadingHoldTest, AChassisYawedCounterClockwiseIsTurnedBackClockwise) {
  CrabHeadingHold hold(defaults());
  hold.begin(0.3);
  EXPECT_LT(hold.yaw_rate_radps(0.3 + 0.01), 0.0) << "ψ above the start: a negative (clockwise) yaw rate";
  CrabHeadingHold other(defaults());
  other.begin(0.3);
  EXPECT_GT(other.yaw_rate_radps(0.3 - 0.01), 0.0) << "ψ below the start: counter-clockwise";
  CrabHeadingHold still(defaults());
  still.begin(-1.0);
  EXPECT_EQ(still.yaw_rate_radps(-1.0), 0.0) << "on its starting heading: no correction";
}

TEST(CrabHeadingHoldTest, TheCorrectionIsSlewedAndClamped) {
  const SteeringChannelConfig c = defaults();
  CrabHeadingHold hold(c);
  hold.begin(0.0);
  EXPECT_NEAR(hold.yaw_rate_radps(1.0), -c.max_step, 1e-12) << "the first tick moves by max_step";
  double rate = 0.0;
  for (int i = 0; i < 100; ++i) rate = hold.yaw_rate_radps(1.0);
  EXPECT_NEAR(rate, -c.max, 1e-12) << "a large error saturates at max";
}

TEST(CrabHeadingHoldTest, ASteadySlipRateIsHeldToZeroHeadingError) {
  // A chassis whose wheels' slip yaws it at 0.2°/s (Table III trial 854 at seed 27183), its yaw
  // rate the slip plus the command, integrated at 10 Hz for 30 s.
  const double slip_radps = 0.2 * M_PI / 180.0, dt_s = 0.1;
  CrabHeadingHold hold(defaults());
  hold.begin(0.0);
  double yaw = 0.0, largest = 0.0;
  for (int i = 0; i < 300; ++i) {
    yaw += (slip_radps + hold.yaw_rate_radps(yaw)) * dt_s;
    largest = std::max(largest, std::abs(yaw));
  }
  EXPECT_LT(std::abs(yaw), 1.0e-4) << "the integral removes the steady slip";
  EXPECT_LT(largest, 0.25 * M_PI / 180.0) << "the heading stays within 0.25° of its start throughout";
}

TEST(CrabHeadingHoldTest, ANonFiniteGyroHoldsTheLastCorrection) {
  CrabHeadingHold hold(defaults());
  hold.begin(0.0);
  const double before = hold.yaw_rate_radps(0.05);
  EXPECT_EQ(hold.yaw_rate_radps(std::numeric_limits<double>::quiet_NaN()), before);
}

}  // namespace
}  // namespace rcc::core
