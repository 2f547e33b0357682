// The averager: the mean of exactly N samples, exactly one output per N samples, partial ticks
// discarded on reset, non-finite samples not hidden.
#include "rcc/core/ft_averager.h"

#include <limits>
#include <optional>

#include <gtest/gtest.h>

#include "test_numbers.h"

#include "rcc/core/control_config.h"
#include "regex_expect.h"

namespace rcc::core {
namespace {

using test_numbers::kTol;


Wrench sample(double k) {
  Wrench w;
  w.force_n = {k, -2.0 * k, 10.0};
  w.torque_nm = {0.5, 0.0, 0.1 * k};
  return w;
}

class FtAveragerTest : public ::testing::Test {
 protected:
  void SetUp() override { dut.emplace(TimingConfig{}.ft_samples_per_action); }
  std::optional<FtAverager> dut;
};

TEST_F(FtAveragerTest, DefaultIsTwentySamplesPerTick) { EXPECT_EQ(dut->samples_per_tick(), 20); }

TEST_F(FtAveragerTest, MeanOfTwentySamples) {
  for (int k = 1; k < 20; ++k) ASSERT_FALSE(dut->add(sample(k)));
  ASSERT_TRUE(dut->add(sample(20)));
  // mean of 1..20 = 10.5
  EXPECT_NEAR(dut->mean().force_n.x(), 10.5, kTol);
  EXPECT_NEAR(dut->mean().force_n.y(), -21.0, kTol);
  EXPECT_NEAR(dut->mean().force_n.z(), 10.0, kTol);
  EXPECT_NEAR(dut->mean().torque_nm.x(), 0.5, kTol);
  EXPECT_NEAR(dut->mean().torque_nm.z(), 1.05, kTol);
}

TEST_F(FtAveragerTest, ExactlyOneOutputPerTwentySamples) {
  int outputs = 0;
  for (int i = 0; i < 200; ++i) {
    const bool ready = dut->add(sample(i));
    EXPECT_EQ(ready, i % 20 == 19) << "sample " << i;
    outputs += ready ? 1 : 0;
  }
  EXPECT_EQ(outputs, 10);
  EXPECT_EQ(dut->ticks(), 10);
}

TEST_F(FtAveragerTest, TicksDoNotOverlap) {
  for (int k = 0; k < 20; ++k) dut->add(sample(1.0));
  for (int k = 0; k < 19; ++k) dut->add(sample(3.0));
  EXPECT_NEAR(dut->mean().force_n.x(), 1.0, kTol);  // the previous tick's mean until complete
  ASSERT_TRUE(dut->add(sample(3.0)));
  EXPECT_NEAR(dut->mean().force_n.x(), 3.0, kTol);  // no sample of the first tick in it
}

TEST_F(FtAveragerTest, PartialTickIsPendingAndGivesNoOutput) {
  for (int k = 0; k < 15; ++k) EXPECT_FALSE(dut->add(sample(k)));
  EXPECT_EQ(dut->pending(), 15);
  EXPECT_EQ(dut->ticks(), 0);
  EXPECT_EQ(dut->mean().force_n.x(), 0.0);
}

TEST_F(FtAveragerTest, ResetDiscardsAPartialTick) {
  for (int k = 0; k < 15; ++k) dut->add(sample(100.0));
  dut->reset();
  EXPECT_EQ(dut->pending(), 0);
  for (int k = 0; k < 19; ++k) ASSERT_FALSE(dut->add(sample(2.0)));
  ASSERT_TRUE(dut->add(sample(2.0)));
  EXPECT_NEAR(dut->mean().force_n.x(), 2.0, kTol);
}

TEST_F(FtAveragerTest, NonFiniteSampleMakesThatTickNonFiniteOnly) {
  for (int k = 0; k < 19; ++k) dut->add(sample(1.0));
  Wrench bad = sample(1.0);
  bad.torque_nm.z() = std::numeric_limits<double>::quiet_NaN();
  ASSERT_TRUE(dut->add(bad));
  EXPECT_FALSE(dut->mean().all_finite());
  for (int k = 0; k < 19; ++k) dut->add(sample(1.0));
  ASSERT_TRUE(dut->add(sample(1.0)));
  EXPECT_TRUE(dut->mean().all_finite());  // the next tick starts clean
}

TEST_F(FtAveragerTest, OneSamplePerTickPassesSamplesThrough) {
  dut.emplace(1);
  EXPECT_TRUE(dut->add(sample(7.0)));
  EXPECT_NEAR(dut->mean().force_n.x(), 7.0, kTol);
}

TEST(FtAveragerConstructionTest, RejectsOutOfRangeSampleCounts) {
  RCC_EXPECT_THROW_MATCHING(FtAverager a(0), ConfigError,
                            R"(timing\.ft_samples_per_action = 0 is out of range; accepted: \[1, 1000\])");
  EXPECT_THROW(FtAverager(1001), ConfigError);
}

}  // namespace
}  // namespace rcc::core
