// Eq. 4 and Eq. 7 against hand-computed values, for both of the paper's gain sets: the
// proportional and integral terms, the ΣE clamp, the step limit in both directions, the sign s
// and the handling of non-finite errors. Velocities are in m/s and errors in N·m or N; the paper's
// gains are in (cm/s) per lbf·in and per lbf (control_config.h), so the errors below are written
// as multiples of those units and the hand-computed velocities stay round.
#include "rcc/core/pi_velocity.h"

#include <cmath>
#include <limits>
#include <optional>

#include <gtest/gtest.h>

#include "regex_expect.h"
#include "test_numbers.h"

namespace rcc::core {
namespace {

using test_numbers::kInfinity;
using test_numbers::kNaN;
using test_numbers::kTol;
using test_numbers::kVb;

constexpr double kLbf = 4.4482216152605;       // N in one lbf
constexpr double kLbfIn = kLbf * 0.0254;        // N·m in one lbf·in

// Drive: K_P 0.4 (cm/s)/(lbf·in) = 0.004 (m/s) per lbf·in of E_D, K_I 0, ΣE_MAX 0, ΔV_MAX 0.5 cm/s
// = 0.005 m/s.
class DrivePiTest : public ::testing::Test {
 protected:
  void SetUp() override { dut.emplace(paper_drive_gains(), "control.drive"); }
  std::optional<PiVelocityLaw> dut;
};

// Crab: K_P 0.6 (cm/s)/lbf = 0.006 (m/s) per lbf, K_I 0.05 (cm/s)/lbf = 0.0005 (m/s) per lbf,
// ΣE_MAX 6 lbf (ΣE is kept in N: 6·kLbf). ΔV_MAX is raised to 10 cm/s here so that Eq. 4 shows
// unlimited; CrabPiStepLimitTest sets 0.5 cm/s (the limit's behaviour, with round numbers; the
// crab's default is 1.0).
class CrabPiTest : public ::testing::Test {
 protected:
  void SetUp() override {
    PiGainsConfig gains = paper_crab_gains();
    gains.max_step_cmps = 10.0;
    dut.emplace(gains, "control.crab");
    ASSERT_TRUE(dut->begin(+1, kVb, kVb));
  }
  std::optional<PiVelocityLaw> dut;
};

class CrabPiStepLimitTest : public ::testing::Test {
 protected:
  void SetUp() override {
    PiGainsConfig gains = paper_crab_gains();
    gains.max_step_cmps = 0.5;
    dut.emplace(gains, "control.crab");
  }
  std::optional<PiVelocityLaw> dut;
};

TEST(PiGainsSiTest, ConvertsTheCrabGainsPerPoundForceToMetresPerSecondPerNewton) {
  PiGainsConfig gains = paper_crab_gains();
  gains.base_speed_cmps = 2.0;
  const PiGainsSi si = to_si(gains);
  EXPECT_NEAR(si.kp_mps_per_unit, 0.006 / kLbf, kTol);  // 0.00135 (m/s)/N
  EXPECT_NEAR(si.ki_mps_per_unit, 0.0005 / kLbf, kTol);
  EXPECT_NEAR(si.integral_max, 6.0 * kLbf, kTol);  // 6 lbf = 26.69 N
  EXPECT_NEAR(si.max_step_mps, 0.01, kTol);  // the crab's ΔV_MAX, 1.0 cm/s per tick
  EXPECT_NEAR(si.base_speed_mps, 0.02, kTol);
}

TEST(PiGainsSiTest, ConvertsTheDriveGainPerPoundForceInchToMetresPerSecondPerNewtonMetre) {
  const PiGainsSi si = to_si(paper_drive_gains());
  EXPECT_NEAR(si.kp_mps_per_unit, 0.035403, 1e-6);  // 0.4 (cm/s)/(lbf·in) = 3.5403 (cm/s)/(N·m)
  EXPECT_EQ(si.integral_max, 0.0);
}

TEST(PiGainsSiTest, GainsPerNewtonMetreAreOnlyScaledFromCentimetres) {
  PiGainsConfig gains;  // error unit N·m
  gains.kp_cmps_per_unit = 0.4;
  gains.integral_max = 2.0;
  const PiGainsSi si = to_si(gains);
  EXPECT_NEAR(si.kp_mps_per_unit, 0.004, kTol);
  EXPECT_NEAR(si.integral_max, 2.0, kTol);
}

TEST_F(DrivePiTest, ProportionalTermWithNegativeSignSlowsForPositiveError) {
  ASSERT_TRUE(dut->begin(-1, kVb, kVb));
  const PiStep out = dut->step(1.0 * kLbfIn);  // 0.02 − 0.004·1
  EXPECT_EQ(out.status, PiStatus::kUpdated);
  EXPECT_NEAR(out.unlimited_mps, 0.016, kTol);
  EXPECT_NEAR(out.velocity_mps, 0.016, kTol);
  EXPECT_FALSE(out.rate_limited);
  EXPECT_NEAR(dut->last_velocity_mps(), 0.016, kTol);
}

TEST_F(DrivePiTest, ProportionalTermWithPositiveSign) {
  ASSERT_TRUE(dut->begin(+1, kVb, kVb));
  EXPECT_NEAR(dut->step(-0.5 * kLbfIn).velocity_mps, 0.018, kTol);  // 0.02 + 0.004·(−0.5)
  EXPECT_NEAR(dut->step(0.75 * kLbfIn).velocity_mps, 0.023, kTol);  // 0.02 + 0.004·0.75
}

TEST_F(DrivePiTest, ZeroErrorCommandsTheBaseSpeed) {
  ASSERT_TRUE(dut->begin(-1, kVb, kVb));
  EXPECT_NEAR(dut->step(0.0).velocity_mps, kVb, kTol);
}

TEST_F(DrivePiTest, ZeroIntegralLimitKeepsTheIntegralAtZeroEvenWithIntegralGain) {
  PiGainsConfig gains = paper_drive_gains();
  gains.ki_cmps_per_unit = 1.0;  // would add 0.01 m/s per lbf·in of ΣE, but ΣE_MAX = 0
  dut.emplace(gains);
  ASSERT_TRUE(dut->begin(-1, kVb, kVb));
  for (int i = 0; i < 5; ++i) {
    const PiStep out = dut->step(1.0 * kLbfIn);
    EXPECT_EQ(out.integral, 0.0);
    EXPECT_NEAR(out.velocity_mps, 0.016, kTol);
  }
}

TEST_F(DrivePiTest, StepLimitRampsUpFromRest) {
  ASSERT_TRUE(dut->begin(+1, kVb, 0.0));
  const double expected[] = {0.005, 0.010, 0.015, 0.020, 0.020};
  for (double v : expected) EXPECT_NEAR(dut->step(0.0).velocity_mps, v, kTol);
}

TEST_F(DrivePiTest, StepLimitRampsDownAndMayCrossZero) {
  ASSERT_TRUE(dut->begin(-1, kVb, kVb));
  // V_NEW = 0.02 − 0.004·10 = −0.02 every tick; V falls by ΔV_MAX = 0.005 per tick.
  const double expected[] = {0.015, 0.010, 0.005, 0.0, -0.005, -0.010, -0.015, -0.020, -0.020};
  for (double v : expected) {
    const PiStep out = dut->step(10.0 * kLbfIn);
    EXPECT_NEAR(out.unlimited_mps, -0.02, kTol);
    EXPECT_NEAR(out.velocity_mps, v, kTol);
  }
}

TEST_F(DrivePiTest, StepLimitFlagsOnlyLimitedTicks) {
  ASSERT_TRUE(dut->begin(-1, kVb, kVb));
  EXPECT_TRUE(dut->step(10.0 * kLbfIn).rate_limited);   // wants −0.04 m/s in one tick
  ASSERT_TRUE(dut->begin(-1, kVb, kVb));
  EXPECT_FALSE(dut->step(1.0 * kLbfIn).rate_limited);   // wants −0.004 m/s
}

TEST_F(DrivePiTest, AChangeOfExactlyTheStepLimitIsNotLimited) {
  const double step = dut->gains().max_step_mps;
  ASSERT_TRUE(dut->begin(+1, step, 0.0));
  const PiStep out = dut->step(0.0);
  EXPECT_FALSE(out.rate_limited);
  EXPECT_EQ(out.velocity_mps, step);
}

TEST_F(DrivePiTest, NonFiniteErrorHoldsTheLastVelocity) {
  ASSERT_TRUE(dut->begin(-1, kVb, kVb));
  ASSERT_NEAR(dut->step(1.0 * kLbfIn).velocity_mps, 0.016, kTol);
  for (double bad : {kNaN, kInfinity, -kInfinity}) {
    const PiStep out = dut->step(bad);
    EXPECT_EQ(out.status, PiStatus::kHeldNonFinite);
    EXPECT_NEAR(out.velocity_mps, 0.016, kTol);
    EXPECT_TRUE(std::isfinite(out.unlimited_mps));
  }
  EXPECT_NEAR(dut->step(2.0 * kLbfIn).velocity_mps, 0.012, kTol);  // resumes from V_LAST
}

TEST_F(DrivePiTest, CommandsZeroBeforeBeginAndAfterEnd) {
  PiStep out = dut->step(1.0 * kLbfIn);
  EXPECT_EQ(out.status, PiStatus::kNotInMotion);
  EXPECT_EQ(out.velocity_mps, 0.0);
  ASSERT_TRUE(dut->begin(-1, kVb, kVb));
  dut->step(1.0 * kLbfIn);
  dut->end();
  out = dut->step(1.0 * kLbfIn);
  EXPECT_EQ(out.status, PiStatus::kNotInMotion);
  EXPECT_EQ(out.velocity_mps, 0.0);
  EXPECT_EQ(dut->last_velocity_mps(), 0.0);
}

TEST_F(DrivePiTest, BeginRejectsInvalidArgumentsAndChangesNothing) {
  EXPECT_FALSE(dut->begin(0, kVb, 0.0));
  EXPECT_FALSE(dut->begin(2, kVb, 0.0));
  EXPECT_FALSE(dut->begin(1, -0.01, 0.0));
  EXPECT_FALSE(dut->begin(1, kNaN, 0.0));
  EXPECT_FALSE(dut->begin(1, kInfinity, 0.0));
  EXPECT_FALSE(dut->begin(1, kVb, kNaN));
  EXPECT_FALSE(dut->in_motion());
  EXPECT_EQ(dut->step(0.0).velocity_mps, 0.0);
}

TEST(PiVelocityLawConstructionTest, InvalidGainThrowsNamingTheKey) {
  PiGainsConfig gains = paper_crab_gains();
  gains.kp_cmps_per_unit = -0.6;
  RCC_EXPECT_THROW_MATCHING(PiVelocityLaw law(gains, "control.crab"), ConfigError,
                            R"(control\.crab\.kp_cmps_per_lbf = -0\.6 is out of range; accepted: \[0, 100\])");
  gains = paper_drive_gains();
  gains.max_step_cmps = kNaN;
  RCC_EXPECT_THROW_MATCHING(PiVelocityLaw law(gains, "control.drive"), ConfigError,
                            R"(control\.drive\.max_step_cmps = nan is not a finite)");
}

TEST_F(CrabPiTest, ProportionalAndIntegralTerms) {
  // ΣE = 2, 4, 6: V_NEW = 0.02 + 0.006·2 + 0.0005·ΣE
  const double expected[] = {0.033, 0.034, 0.035};
  const double integral[] = {2.0 * kLbf, 4.0 * kLbf, 6.0 * kLbf};  // ΣE in N
  for (int i = 0; i < 3; ++i) {
    const PiStep out = dut->step(2.0 * kLbf);
    EXPECT_NEAR(out.integral, integral[i], kTol);
    EXPECT_NEAR(out.velocity_mps, expected[i], kTol);
  }
}

TEST_F(CrabPiTest, IntegralClampsAtPlusSigmaEMax) {
  for (int i = 0; i < 3; ++i) dut->step(2.0 * kLbf);  // ΣE = 6
  const PiStep out = dut->step(2.0 * kLbf);           // ΣE would be 8
  EXPECT_NEAR(out.integral, 6.0 * kLbf, kTol);
  EXPECT_NEAR(out.velocity_mps, 0.035, kTol);  // 0.02 + 0.012 + 0.003
}

TEST_F(CrabPiTest, IntegralClampsAtMinusSigmaEMax) {
  dut->step(-4.0 * kLbf);                    // ΣE = −4
  PiStep out = dut->step(-4.0 * kLbf);       // ΣE = −8 -> −6
  EXPECT_NEAR(out.integral, -6.0 * kLbf, kTol);
  out = dut->step(-4.0 * kLbf);
  EXPECT_NEAR(out.integral, -6.0 * kLbf, kTol);
  EXPECT_NEAR(out.velocity_mps, -0.007, kTol);  // 0.02 − 0.024 − 0.003
}

TEST_F(CrabPiTest, ClampedIntegralDoesNotWindUp) {
  for (int i = 0; i < 50; ++i) dut->step(10.0 * kLbf);  // saturated at +6
  const PiStep out = dut->step(-1.0 * kLbf);            // ΣE = 5, not 499
  EXPECT_NEAR(out.integral, 5.0 * kLbf, kTol);
  EXPECT_NEAR(out.velocity_mps, 0.0165, kTol);   // 0.02 − 0.006 + 0.0025
}

TEST_F(CrabPiTest, NegativeSignAppliesToBothTerms) {
  ASSERT_TRUE(dut->begin(-1, kVb, kVb));
  EXPECT_NEAR(dut->step(2.0 * kLbf).velocity_mps, 0.007, kTol);  // 0.02 − (0.012 + 0.001)
}

TEST_F(CrabPiTest, BeginResetsTheIntegral) {
  dut->step(5.0 * kLbf);
  ASSERT_NEAR(dut->integral(), 5.0 * kLbf, kTol);
  ASSERT_TRUE(dut->begin(+1, kVb, kVb));
  EXPECT_EQ(dut->integral(), 0.0);
  EXPECT_NEAR(dut->step(0.0).velocity_mps, kVb, kTol);
}

TEST_F(CrabPiTest, NonFiniteErrorLeavesTheIntegralUnchanged) {
  dut->step(3.0 * kLbf);
  EXPECT_EQ(dut->step(kNaN).status, PiStatus::kHeldNonFinite);
  EXPECT_NEAR(dut->integral(), 3.0 * kLbf, kTol);
}

TEST_F(CrabPiStepLimitTest, LimitsAnIncreaseToTheStep) {
  ASSERT_TRUE(dut->begin(+1, kVb, kVb));
  const PiStep out = dut->step(2.0 * kLbf);  // V_NEW 0.033, V_LAST 0.02
  EXPECT_NEAR(out.unlimited_mps, 0.033, kTol);
  EXPECT_NEAR(out.velocity_mps, 0.025, kTol);
  EXPECT_TRUE(out.rate_limited);
  EXPECT_NEAR(out.integral, 2.0 * kLbf, kTol);  // the integral still accumulates
}

TEST_F(CrabPiStepLimitTest, LimitsADecreaseToTheStep) {
  ASSERT_TRUE(dut->begin(+1, kVb, kVb));
  const PiStep out = dut->step(-2.0 * kLbf);  // V_NEW 0.02 − 0.012 − 0.001 = 0.007
  EXPECT_NEAR(out.unlimited_mps, 0.007, kTol);
  EXPECT_NEAR(out.velocity_mps, 0.015, kTol);
  EXPECT_TRUE(out.rate_limited);
}

}  // namespace
}  // namespace rcc::core
