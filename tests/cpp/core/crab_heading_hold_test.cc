// The crab's heading hold (crab_heading_hold.h): a chassis yawed counter-clockwise of its start is
// turned back clockwise and vice versa, the correction scales with the crab's speed (none at
// rest), is bounded and slewed, the integral takes a steady slip to zero error on a simulated
// chassis, and a non-finite gyro or speed holds or zeroes it.
#include "rcc/core/crab_heading_hold.h"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

namespace rcc::core {
namespace {

constexpr double kCrabSpeed = 0.015;  // m/s, the crab's V_B
SteeringChannelConfig defaults() { return SteeringConfig{}.crab_heading; }

TEST(CrabHeadingHoldTest, AChassisYawedCounterClockwiseIsTurnedBackClockwise) {
  CrabHeadingHold hold(defaults());
  hold.begin(0.3);
  EXPECT_LT(hold.yaw_rate_radps(0.3 + 0.01, kCrabSpeed), 0.0) << "ψ above the start: clockwise";
  CrabHeadingHold other(defaults());
  other.begin(0.3);
  EXPECT_GT(other.yaw_rate_radps(0.3 - 0.01, kCrabSpeed), 0.0) << "ψ below the start: counter-clockwise";
  CrabHeadingHold still(defaults());
  still.begin(-1.0);
  EXPECT_EQ(still.yaw_rate_radps(-1.0, kCrabSpeed), 0.0) << "on its starting heading: no correction";
}

TEST(CrabHeadingHoldTest, AtRestNothingTurnsAndTheCorrectionScalesWithSpeed) {
  CrabHeadingHold resting(defaults()), slow(defaults()), fast(defaults());
  for (CrabHeadingHold* h : {&resting, &slow, &fast}) h->begin(0.0);
  EXPECT_EQ(resting.yaw_rate_radps(0.02, 0.0), 0.0) << "a yaw rate at rest would steer the wheels off the crab";
  const double at_slow = slow.yaw_rate_radps(0.02, kCrabSpeed);
  EXPECT_NEAR(fast.yaw_rate_radps(0.02, 2.0 * kCrabSpeed), 2.0 * at_slow, 1e-15);
  CrabHeadingHold odd(defaults());
  odd.begin(0.0);
  EXPECT_EQ(odd.yaw_rate_radps(0.02, std::numeric_limits<double>::quiet_NaN()), 0.0);
  EXPECT_EQ(odd.yaw_rate_radps(0.02, -kCrabSpeed), 0.0) << "a negative speed is no speed";
}

TEST(CrabHeadingHoldTest, TheCorrectionIsSlewedAndClamped) {
  const SteeringChannelConfig c = defaults();
  CrabHeadingHold hold(c);
  hold.begin(0.0);
  EXPECT_NEAR(hold.yaw_rate_radps(1.0, kCrabSpeed), -kCrabSpeed * c.max_step, 1e-15) << "the first tick: max_step";
  double rate = 0.0;
  for (int i = 0; i < 100; ++i) rate = hold.yaw_rate_radps(1.0, kCrabSpeed);
  EXPECT_NEAR(rate, -kCrabSpeed * c.max, 1e-15) << "a large error saturates at max";
}

TEST(CrabHeadingHoldTest, ASteadySlipIsHeldToZeroHeadingError) {
  // A chassis whose wheels' slip yaws it by 0.23 rad per metre of crab (Table III trial 854 at
  // seed 27183: 0.2°/s at 1.5 cm/s), integrated at 10 Hz over a 0.45 m crab.
  const double slip_rad_per_m = 0.23, dt_s = 0.1;
  CrabHeadingHold hold(defaults());
  hold.begin(0.0);
  double yaw = 0.0, largest = 0.0;
  for (int i = 0; i < 300; ++i) {
    yaw += (slip_rad_per_m * kCrabSpeed + hold.yaw_rate_radps(yaw, kCrabSpeed)) * dt_s;
    largest = std::max(largest, std::abs(yaw));
  }
  EXPECT_LT(std::abs(yaw), 1.0e-4) << "the integral removes the steady slip";
  EXPECT_LT(largest, 0.3 * M_PI / 180.0) << "the heading stays within 0.3° of its start throughout";
}

TEST(CrabHeadingHoldTest, ANonFiniteGyroHoldsTheLastCorrection) {
  CrabHeadingHold hold(defaults());
  hold.begin(0.0);
  const double before = hold.yaw_rate_radps(0.05, kCrabSpeed);
  EXPECT_EQ(hold.yaw_rate_radps(std::numeric_limits<double>::quiet_NaN(), kCrabSpeed), before);
}

}  // namespace
}  // namespace rcc::core
