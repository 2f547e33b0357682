// The wrench statistics of a motion, on known samples: means and sample σ (n − 1) of the ticks
// inside the window, relative to the formation reference, Eq. 5's E_D, and the raw samples that
// went into each tick.
#include "rcc/executive/wrench_statistics.h"

#include <cmath>

#include <gtest/gtest.h>

#include "rover_ids.h"

namespace rcc::executive {
namespace {

using testing::kSrr;
using testing::kSrr2k;

core::Wrench wrench(double torque_z_nm, double force_y_n) {
  core::Wrench w;
  w.torque_nm.z() = torque_z_nm;
  w.force_n.y() = force_y_n;
  return w;
}

TEST(WrenchStatisticsTest, MeansAndSampleDeviationsOfTheTicksInsideTheWindow) {
  WrenchStatistics dut(16);
  const core::FormationReference zero;
  // Torque 1, 2, 3 N·m and force -1, 0, 1 N at t = 1, 2, 3 s: mean 2 and 0, σ 1 and 1.
  for (int i = 0; i < 3; ++i) {
    dut.close_tick(kSrr, 1.0 + i, wrench(1.0 + i, -1.0 + i), zero, 0.0);
  }
  const auto stats = dut.finish(1.0, 3.0);  // both ends inclusive
  EXPECT_EQ(stats[0].samples, 3);
  EXPECT_DOUBLE_EQ(stats[0].torque_z_mean_nm, 2.0);
  EXPECT_DOUBLE_EQ(stats[0].torque_z_std_nm, 1.0);
  EXPECT_DOUBLE_EQ(stats[0].force_y_mean_n, 0.0);
  EXPECT_DOUBLE_EQ(stats[0].force_y_std_n, 1.0);
  EXPECT_EQ(stats[0].window_start_s, 1.0);
  EXPECT_EQ(stats[0].window_end_s, 3.0);
  EXPECT_EQ(stats[1].samples, 0) << "SRR2K had no tick";
  EXPECT_EQ(stats[1].torque_z_mean_nm, 0.0);
  EXPECT_EQ(stats[1].window_end_s, 3.0);

  const auto inner = dut.finish(1.5, 2.5);
  EXPECT_EQ(inner[0].samples, 1);
  EXPECT_DOUBLE_EQ(inner[0].torque_z_mean_nm, 2.0);
  EXPECT_EQ(inner[0].torque_z_std_nm, 0.0) << "one tick: n - 1 is held at 1";
}

TEST(WrenchStatisticsTest, ValuesAreRelativeToTheReferenceAndTheDriveErrorIsEquationFive) {
  WrenchStatistics dut(16);
  const core::FormationReference reference{0.5, 2.0};  // T_Z0, F_Y0
  const double lever_arm_m = 0.04;
  dut.close_tick(kSrr2k, 1.0, wrench(1.5, 12.0), reference, lever_arm_m);
  dut.close_tick(kSrr2k, 2.0, wrench(2.5, 22.0), reference, lever_arm_m);
  const auto stats = dut.finish(0.0, 10.0);
  EXPECT_DOUBLE_EQ(stats[1].torque_z_mean_nm, 1.5);  // (1.0 + 2.0) / 2
  EXPECT_DOUBLE_EQ(stats[1].force_y_mean_n, 15.0);   // (10 + 20) / 2
  // E_D = T_Z - T_Z0 - l F_Y: 1.5 - 0.5 - 0.48 and 2.5 - 0.5 - 0.88.
  EXPECT_DOUBLE_EQ(stats[1].drive_error_mean_nm, ((1.5 - 0.5 - 0.48) + (2.5 - 0.5 - 0.88)) / 2.0);
  EXPECT_NEAR(stats[1].drive_error_std_nm, 0.6 / std::sqrt(2.0), 1e-12);  // two values 0.6 apart
}

TEST(WrenchStatisticsTest, PeaksAreOfTheAveragedWrenchOverTheWholeMotionNotTheReference) {
  WrenchStatistics dut(16);
  const core::FormationReference reference{0.5, 2.0};  // T_Z0, F_Y0: the peaks do not subtract them
  dut.close_tick(kSrr, 1.0, wrench(-3.2, 1.0), reference, 0.0);   // before the window
  dut.close_tick(kSrr, 5.0, wrench(0.8, -11.5), reference, 0.0);  // inside it
  dut.close_tick(kSrr, 9.0, wrench(1.1, 4.0), reference, 0.0);    // after it
  const auto stats = dut.finish(4.0, 6.0);
  EXPECT_EQ(stats[0].samples, 1);
  EXPECT_DOUBLE_EQ(stats[0].peak_torque_z_nm, 3.2) << "the largest |T_Z|, of a tick outside the window";
  EXPECT_DOUBLE_EQ(stats[0].peak_force_y_n, 11.5) << "the largest |F_Y|, negative";
  EXPECT_EQ(stats[1].peak_torque_z_nm, 0.0) << "SRR2K had no tick";
}

TEST(WrenchStatisticsTest, RawSamplesGoWithTheTickTheyPrecede) {
  WrenchStatistics dut(16);
  const core::FormationReference reference{1.0, 0.0};
  // Tick at t = 1 s from raw torques 0, 2 (relative -1, 1); tick at t = 5 s from 4, 6 (3, 5).
  dut.add_raw(kSrr, wrench(0.0, 0.0), reference);
  dut.add_raw(kSrr, wrench(2.0, 0.0), reference);
  dut.close_tick(kSrr, 1.0, wrench(1.0, 0.0), reference, 0.0);
  dut.add_raw(kSrr, wrench(4.0, 0.0), reference);
  dut.add_raw(kSrr, wrench(6.0, 0.0), reference);
  dut.close_tick(kSrr, 5.0, wrench(5.0, 0.0), reference, 0.0);
  ASSERT_EQ(dut.ticks(kSrr).size(), 2u);
  EXPECT_EQ(dut.ticks(kSrr)[0].raw.n, 2);
  EXPECT_DOUBLE_EQ(dut.ticks(kSrr)[0].raw.torque_z, 0.0);   // -1 + 1
  EXPECT_DOUBLE_EQ(dut.ticks(kSrr)[1].raw.torque_z, 8.0);   // 3 + 5
  const auto first = dut.finish(0.0, 2.0);
  EXPECT_EQ(first[0].raw_samples, 2);
  EXPECT_DOUBLE_EQ(first[0].torque_z_raw_std_nm, std::sqrt(2.0));  // values -1, 1
  const auto both = dut.finish(0.0, 10.0);
  EXPECT_EQ(both[0].raw_samples, 4);
  // Values -1, 1, 3, 5: mean 2, squares 1 + 1 + 9 + 25 = 36, σ² = (36 - 16) / 3.
  EXPECT_DOUBLE_EQ(both[0].torque_z_raw_std_nm, std::sqrt(20.0 / 3.0));
}

TEST(WrenchStatisticsTest, ClearStartsAMotionAfresh) {
  WrenchStatistics dut(16);
  dut.add_raw(kSrr, wrench(1.0, 1.0), {});
  dut.close_tick(kSrr, 1.0, wrench(1.0, 1.0), {}, 0.0);
  dut.add_raw(kSrr, wrench(1.0, 1.0), {});  // a raw sample of a tick never closed
  dut.clear();
  EXPECT_TRUE(dut.ticks(kSrr).empty());
  dut.close_tick(kSrr, 2.0, wrench(3.0, 0.0), {}, 0.0);
  const auto stats = dut.finish(0.0, 10.0);
  EXPECT_EQ(stats[0].samples, 1);
  EXPECT_EQ(stats[0].raw_samples, 0) << "the raw sample before clear() is gone";
  EXPECT_EQ(stats[0].torque_z_raw_std_nm, 0.0);
}

}  // namespace
}  // namespace rcc::executive
