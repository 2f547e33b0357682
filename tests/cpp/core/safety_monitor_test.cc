// The safety monitor: a spike does not stop the rover, a sustained excursion over 4.0 N·m or
// 44.6 N (either sign) does, exactly at the threshold does not count, a non-finite sample stops
// it at once, and the stop latches until reset.
#include "rcc/core/safety_monitor.h"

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


Wrench make_wrench(double f_y, double t_z) {
  Wrench w;
  w.force_n = {5.0, f_y, -30.0};
  w.torque_nm = {1.0, -1.0, t_z};
  return w;
}

struct AxisCase {
  const char* name;
  SafetyAxis axis;
  double threshold;
  Wrench (*at)(double value);  // a wrench with this value on the axis, nominal elsewhere
};

const AxisCase kAxes[] = {
    {"torque_z", SafetyAxis::kTorqueZ, 4.0, [](double v) { return make_wrench(0.0, v); }},
    {"force_y", SafetyAxis::kForceY, 44.6, [](double v) { return make_wrench(v, 0.0); }},
};

class SafetyMonitorTest : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_EQ(config.max_torque_z_nm, 4.0);
    ASSERT_EQ(config.max_force_y_n, 44.6);
    config.stuck_samples = 0;  // synthetic noiseless samples: the stuck check has its own tests
    dut.emplace(config);
    n = config.sustain_samples;
  }
  bool feed(const Wrench& w, int count) {
    bool tripped = false;
    for (int i = 0; i < count; ++i) tripped = dut->check(w);
    return tripped;
  }
  SafetyConfig config;
  std::optional<SafetyMonitor> dut;
  int n = 0;
};

TEST_F(SafetyMonitorTest, NominalWrenchNeverTrips) {
  EXPECT_FALSE(feed(make_wrench(20.0, 1.5), 1000));
  EXPECT_EQ(dut->reason().axis, SafetyAxis::kNone);
}

TEST_F(SafetyMonitorTest, SingleSampleSpikeDoesNotTripEitherAxisOrSign) {
  for (const AxisCase& a : kAxes) {
    for (double sign : {+1.0, -1.0}) {
      dut->reset();
      EXPECT_FALSE(dut->check(a.at(sign * 10.0 * a.threshold))) << a.name;
      EXPECT_FALSE(feed(a.at(0.0), 3 * n)) << a.name;
      EXPECT_FALSE(dut->tripped()) << a.name << " sign " << sign;
    }
  }
}

TEST_F(SafetyMonitorTest, ExcursionOneSampleShorterThanTheWindowDoesNotTrip) {
  for (const AxisCase& a : kAxes) {
    for (double sign : {+1.0, -1.0}) {
      dut->reset();
      EXPECT_FALSE(feed(a.at(sign * 1.5 * a.threshold), n - 1)) << a.name;
      EXPECT_FALSE(dut->check(a.at(0.0)));
      EXPECT_FALSE(feed(a.at(sign * 1.5 * a.threshold), n - 1)) << a.name;  // count restarted
      EXPECT_FALSE(dut->tripped());
    }
  }
}

TEST_F(SafetyMonitorTest, SustainedExcursionTripsOnBothAxesAndSigns) {
  for (const AxisCase& a : kAxes) {
    for (double sign : {+1.0, -1.0}) {
      dut->reset();
      const double value = sign * 1.2 * a.threshold;
      EXPECT_FALSE(feed(a.at(value), n - 1)) << a.name;
      EXPECT_TRUE(dut->check(a.at(value))) << a.name << " sign " << sign;
      const SafetyStop& stop = dut->reason();
      EXPECT_EQ(stop.axis, a.axis);
      EXPECT_DOUBLE_EQ(stop.value, value);
      EXPECT_DOUBLE_EQ(stop.threshold, a.threshold);
      EXPECT_EQ(stop.samples, n);
      EXPECT_EQ(stop.sample_index, n - 1);
    }
  }
}

TEST_F(SafetyMonitorTest, SignAlternationIsStillASustainedMagnitude) {
  for (int i = 0; i < n; ++i) dut->check(make_wrench(0.0, i % 2 == 0 ? 5.0 : -5.0));
  EXPECT_TRUE(dut->tripped());
  EXPECT_EQ(dut->reason().axis, SafetyAxis::kTorqueZ);
}

TEST_F(SafetyMonitorTest, ExactlyAtTheThresholdDoesNotCount) {
  for (const AxisCase& a : kAxes) {
    for (double sign : {+1.0, -1.0}) {
      dut->reset();
      EXPECT_FALSE(feed(a.at(sign * a.threshold), 10 * n)) << a.name;
    }
  }
}

TEST_F(SafetyMonitorTest, JustAboveTheThresholdTripsAndJustBelowDoesNot) {
  for (const AxisCase& a : kAxes) {
    for (double sign : {+1.0, -1.0}) {
      const double above = std::nextafter(a.threshold, kInfinity);
      const double below = std::nextafter(a.threshold, 0.0);
      dut->reset();
      EXPECT_FALSE(feed(a.at(sign * below), 10 * n)) << a.name;
      dut->reset();
      EXPECT_TRUE(feed(a.at(sign * (a.threshold + 1e-6)), n)) << a.name;
      dut->reset();
      EXPECT_TRUE(feed(a.at(sign * above), n)) << a.name;
    }
  }
}

TEST_F(SafetyMonitorTest, AxesCountSeparately) {
  // Alternating torque and force excursions: neither is sustained.
  for (int i = 0; i < 10 * n; ++i) {
    dut->check(i % 2 == 0 ? make_wrench(0.0, 5.0) : make_wrench(50.0, 0.0));
  }
  EXPECT_FALSE(dut->tripped());
}

TEST_F(SafetyMonitorTest, NonFiniteSampleTripsAtOnce) {
  const double bad_values[] = {kNaN, kInfinity, -kInfinity};
  for (double bad : bad_values) {
    for (int component = 0; component < 6; ++component) {
      dut->reset();
      Wrench w = make_wrench(0.0, 0.0);
      (component < 3 ? w.force_n : w.torque_nm)[component % 3] = bad;
      EXPECT_TRUE(dut->check(w)) << "component " << component << " = " << bad;
      EXPECT_EQ(dut->reason().axis, SafetyAxis::kNonFinite);
      EXPECT_EQ(dut->reason().samples, 1);
      EXPECT_FALSE(std::isfinite(dut->reason().value));
    }
  }
}

TEST_F(SafetyMonitorTest, NonFiniteReasonNamesTheComponent) {
  Wrench w = make_wrench(0.0, 0.0);
  w.torque_nm.z() = kNaN;
  dut->check(w);
  EXPECT_STREQ(dut->reason().component, "torque_nm.z");
  EXPECT_TRUE(rcc::testing::ContainsRegex(describe(dut->reason()),
                                         R"(torque_nm\.z = nan is not finite)"));
}

TEST_F(SafetyMonitorTest, StopLatchesUntilReset) {
  ASSERT_TRUE(feed(make_wrench(-50.0, 0.0), n));
  const SafetyStop first = dut->reason();
  EXPECT_TRUE(feed(make_wrench(0.0, 0.0), 100));      // back to nominal: still stopped
  EXPECT_TRUE(feed(make_wrench(0.0, 9.0), 2 * n));    // a later torque excursion: first reason kept
  EXPECT_EQ(dut->reason().axis, first.axis);
  EXPECT_EQ(dut->reason().value, first.value);
  dut->reset();
  EXPECT_FALSE(dut->tripped());
  EXPECT_EQ(dut->torque_count(), 0);
  EXPECT_FALSE(dut->check(make_wrench(0.0, 0.0)));
}

TEST_F(SafetyMonitorTest, ResetClearsAPartialCount) {
  feed(make_wrench(0.0, 5.0), n - 1);
  dut->reset();
  EXPECT_FALSE(feed(make_wrench(0.0, 5.0), n - 1));
}

TEST_F(SafetyMonitorTest, DescribeGivesAxisValueThresholdAndSamples) {
  feed(make_wrench(0.0, -4.5), n);
  EXPECT_TRUE(rcc::testing::ContainsRegex(describe(dut->reason()),
                                         R"(\|torque_nm\.z\| = 4\.5 > 4 for 10 samples)"));
}

TEST_F(SafetyMonitorTest, WindowOfOneTripsOnTheFirstExcursion) {
  config.sustain_samples = 1;
  dut.emplace(config);
  EXPECT_TRUE(dut->check(make_wrench(45.0, 0.0)));
}

TEST(SafetyMonitorConstructionTest, InvalidConfigThrowsNamingTheKey) {
  SafetyConfig config;
  config.sustain_samples = 0;
  RCC_EXPECT_THROW_MATCHING(SafetyMonitor m(config), ConfigError,
                            R"(safety\.sustain_samples = 0 is out of range; accepted: \[1, 10000\])");
  config = SafetyConfig{};
  config.max_force_y_n = kNaN;
  EXPECT_THROW(SafetyMonitor m(config), ConfigError);
}

// A relief move after a stop starts with the wrist beyond its limit: moving it back under the
// limit must not trip again, twisting it further past the allowance must, and the limits come
// back once the relief ends.
TEST_F(SafetyMonitorTest, AReliefMoveMayBringAWristBackUnderItsLimitButNotTwistItFurther) {
  const Wrench stuck = make_wrench(0.0, 4.2);          // left beyond 4 N·m by a stop
  dut->allow_relief(stuck);
  EXPECT_DOUBLE_EQ(dut->torque_threshold_nm(), 4.2 + kReliefMarginTorqueNm);
  EXPECT_DOUBLE_EQ(dut->force_threshold_n(), 44.6);    // F_Y was far under its limit
  EXPECT_FALSE(feed(stuck, 5 * n));                    // where the stop left it
  EXPECT_FALSE(feed(make_wrench(0.0, 3.0), 5 * n));    // relieved
  EXPECT_TRUE(feed(make_wrench(0.0, 4.6), n));         // twisted further than the allowance
  EXPECT_EQ(dut->reason().axis, SafetyAxis::kTorqueZ);
  EXPECT_DOUBLE_EQ(dut->reason().threshold, 4.5);
}

TEST_F(SafetyMonitorTest, AReliefAllowanceIsCappedAndEndsWithTheRelief) {
  dut->allow_relief(make_wrench(-60.0, -9.0));
  EXPECT_DOUBLE_EQ(dut->torque_threshold_nm(), kReliefCap * 4.0);
  EXPECT_DOUBLE_EQ(dut->force_threshold_n(), kReliefCap * 44.6);
  dut->reset();                                         // a reset keeps the allowance
  EXPECT_DOUBLE_EQ(dut->torque_threshold_nm(), kReliefCap * 4.0);
  dut->end_relief();
  EXPECT_TRUE(feed(make_wrench(0.0, 4.2), n));          // the limit again
  dut->reset();
  dut->allow_relief(make_wrench(kNaN, kNaN));           // nothing finite to relieve from
  EXPECT_DOUBLE_EQ(dut->torque_threshold_nm(), 4.0);
}

}  // namespace
}  // namespace rcc::core
