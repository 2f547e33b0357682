// The fault schedule (simulation-only fault injection): each F/T fault corrupts exactly the
// samples of its window and rover, the link faults drop messages only inside theirs, the draws
// are seeded, the config's faults survive a new world and the commanded ones do not, and a bad
// fault is refused with a reason naming the field.
#include "rcc/core/fault_schedule.h"

#include <cmath>

#include <gtest/gtest.h>

namespace rcc::core {
namespace {

constexpr double kPeriodS = 0.005;  // the F/T period

Wrench nominal(double f_y = 2.0) {
  Wrench w;
  w.force_n = {1.0, f_y, -30.0};
  w.torque_nm = {0.1, -0.1, 0.3};
  return w;
}

FaultSchedule with(FaultKind kind, int rover, double start_s, double duration_s, double magnitude) {
  FaultSchedule schedule(FaultsConfig{}, 7);
  EXPECT_TRUE(schedule.add(FaultSpec{kind, rover, start_s, duration_s, magnitude}));
  return schedule;
}

TEST(FaultScheduleTest, DefaultConfigSchedulesNothing) {
  FaultSchedule schedule(FaultsConfig{}, 1);
  EXPECT_EQ(schedule.size(), 0);
  Wrench w = nominal();
  for (int i = 0; i < 1000; ++i) EXPECT_TRUE(schedule.apply_ft(0, i * kPeriodS, w));
  EXPECT_EQ(w.force_n.y(), 2.0);
  EXPECT_FALSE(schedule.link_drops(1.0));
  EXPECT_FALSE(schedule.abort_due(1.0e5));
}

TEST(FaultScheduleTest, SpikeAddsItsForceOnlyInsideItsWindowAndOnlyToItsRover) {
  FaultSchedule schedule = with(FaultKind::kFtSpikeForceY, 1, 1.0, 2 * kPeriodS, 100.0);
  for (int i = 190; i < 210; ++i) {
    const double t = i * kPeriodS;
    Wrench srr = nominal(), srr2k = nominal();
    schedule.apply_ft(0, t, srr);
    schedule.apply_ft(1, t, srr2k);
    EXPECT_EQ(srr.force_n.y(), 2.0);
    const bool inside = i == 200 || i == 201;
    EXPECT_DOUBLE_EQ(srr2k.force_n.y(), inside ? 102.0 : 2.0) << "t = " << t;
  }
}

TEST(FaultScheduleTest, StuckFreezesTheValueAtItsStartThenReleases) {
  FaultSchedule schedule = with(FaultKind::kFtStuck, 0, 1.0, 0.5, 0.0);
  Wrench first = nominal(7.0);
  schedule.apply_ft(0, 1.0, first);
  EXPECT_EQ(first.force_n.y(), 7.0);
  for (int i = 1; i < 100; ++i) {
    Wrench w = nominal(7.0 + i);
    schedule.apply_ft(0, 1.0 + i * kPeriodS, w);
    EXPECT_EQ(w.force_n.y(), 7.0);
  }
  Wrench after = nominal(-3.0);
  schedule.apply_ft(0, 1.5, after);
  EXPECT_EQ(after.force_n.y(), -3.0);
}

TEST(FaultScheduleTest, NanDriftAndDropout) {
  FaultSchedule nan = with(FaultKind::kFtNan, 0, 1.0, 0.1, 0.0);
  Wrench w = nominal();
  nan.apply_ft(0, 1.05, w);
  EXPECT_TRUE(std::isnan(w.force_n.y()));

  FaultSchedule drift = with(FaultKind::kFtDriftTorqueZ, 0, 1.0, 10.0, 0.5);
  Wrench d = nominal();
  drift.apply_ft(0, 3.0, d);
  EXPECT_DOUBLE_EQ(d.torque_nm.z(), 0.3 + 0.5 * 2.0);  // rate x elapsed

  FaultSchedule dropout = with(FaultKind::kFtDropout, 1, 1.0, 0.1, 0.0);
  Wrench x = nominal();
  EXPECT_TRUE(dropout.apply_ft(0, 1.05, x));
  EXPECT_FALSE(dropout.apply_ft(1, 1.05, x));
  EXPECT_TRUE(dropout.apply_ft(1, 1.10, x));
}

TEST(FaultScheduleTest, LinkOutageDropsEveryMessageOfItsWindowAndLossIsSeeded) {
  FaultSchedule outage = with(FaultKind::kLinkOutage, -1, 2.0, 1.0, 0.0);
  EXPECT_FALSE(outage.link_drops(1.9));
  EXPECT_TRUE(outage.link_drops(2.0));
  EXPECT_TRUE(outage.link_drops(2.9));
  EXPECT_FALSE(outage.link_drops(3.0));

  FaultSchedule a = with(FaultKind::kLinkLoss, -1, 0.0, 1000.0, 0.5);
  FaultSchedule b = with(FaultKind::kLinkLoss, -1, 0.0, 1000.0, 0.5);
  int lost = 0;
  for (int i = 0; i < 10000; ++i) {
    const bool da = a.link_drops(i * 0.1);
    EXPECT_EQ(da, b.link_drops(i * 0.1));
    lost += da;
  }
  EXPECT_NEAR(lost, 5000, 250);  // p = 0.5, 5 sigma
}

TEST(FaultScheduleTest, ConfigFaultsSurviveANewWorldAndCommandedOnesDoNot) {
  FaultsConfig config;
  config.entries[static_cast<int>(FaultKind::kFtNan)].duration_s = 0.1;
  config.entries[static_cast<int>(FaultKind::kFtNan)].rover = "srr2k";
  FaultSchedule schedule(config, 3);
  ASSERT_EQ(schedule.size(), 1);
  EXPECT_EQ(schedule.at(0).rover, 1);
  schedule.add(FaultSpec{FaultKind::kExecutiveAbort, -1, 5.0, 0.0, 0.0});
  EXPECT_TRUE(schedule.abort_due(5.0));
  schedule.new_world(4);
  EXPECT_EQ(schedule.size(), 1);
  EXPECT_FALSE(schedule.abort_due(5.0));
}

TEST(FaultScheduleTest, VisionFaultsAreQueriedPerRoverAndTime) {
  FaultSchedule schedule = with(FaultKind::kVisionGlare, 0, 1.0, 1.0, 250.0);
  schedule.add(FaultSpec{FaultKind::kCameraYaw, 1, 0.0, 10.0, 0.02});
  EXPECT_EQ(schedule.glare_radius_px(0, 1.5), 250.0);
  EXPECT_EQ(schedule.glare_radius_px(0, 2.5), 0.0);
  EXPECT_EQ(schedule.glare_radius_px(1, 1.5), 0.0);
  EXPECT_EQ(schedule.camera_yaw_error_rad(1, 5.0), 0.02);
  EXPECT_EQ(schedule.camera_baseline_error(1, 5.0), 0.0);
}

TEST(FaultScheduleTest, CheckFaultNamesWhatIsWrong) {
  FaultSpec spec;
  EXPECT_EQ(check_fault("ft_spike_force_y", "srr2k", 2.0, 0.1, 80.0, 1.0, &spec), "");
  EXPECT_EQ(spec.kind, FaultKind::kFtSpikeForceY);
  EXPECT_EQ(spec.rover, 1);
  EXPECT_NE(check_fault("ft_spkie", "srr", 2.0, 0.1, 0.0, 0.0, nullptr).find("is not a fault; accepted: ft_stuck"),
            std::string::npos);
  EXPECT_NE(check_fault("ft_nan", "", 2.0, 0.1, 0.0, 0.0, nullptr).find("rover = \"\" is not a rover"),
            std::string::npos);
  EXPECT_NE(check_fault("link_outage", "srr", 2.0, 0.1, 0.0, 0.0, nullptr).find("not per rover"),
            std::string::npos);
  EXPECT_NE(check_fault("ft_nan", "srr", 0.5, 0.1, 0.0, 1.0, nullptr).find("fault_start_s = 0.5 s is out of range"),
            std::string::npos);
  double clock_s = 0.0;  // the world's clock as 20 steps of 5 ms add up: not exactly 0.1
  for (int i = 0; i < 20; ++i) clock_s += 0.005;
  EXPECT_NE(check_fault("ft_nan", "srr", 0.0, 0.1, 0.0, clock_s, nullptr).find("accepted: [0.1 (the world's clock now)"),
            std::string::npos) << "the clock is shown to the µs the messages carry";
  EXPECT_NE(check_fault("ft_nan", "srr", 2.0, 0.0, 0.0, 0.0, nullptr).find("fault_duration_s = 0"),
            std::string::npos);
  EXPECT_NE(check_fault("wheel_slip", "srr", 2.0, 1.0, 1.5, 0.0, nullptr).find("traction_scale) = 1.5 is out of range"),
            std::string::npos);
  EXPECT_NE(check_fault("ft_nan", "srr", 2.0, 1.0, 3.0, 0.0, nullptr).find("has none"), std::string::npos);
  EXPECT_NE(check_fault("ft_nan", "srr", NAN, 1.0, 0.0, 0.0, nullptr).find("not a finite number"),
            std::string::npos);
  EXPECT_EQ(check_fault("executive_abort", "", 2.0, 0.0, 0.0, 0.0, nullptr), "");
  EXPECT_NE(check_fault("executive_abort", "", 2.0, 1.0, 0.0, 0.0, nullptr).find("an instant"),
            std::string::npos);
}

}  // namespace
}  // namespace rcc::core
