// The pit under the wheels: a tyre's width lifts a rover standing across furrows by what the
// highest point under each footprint stands above the ground under the wheel's centre; each
// world seed rakes its pit in its own direction when the furrows' heading is drawn.
#include <cmath>

#include <gtest/gtest.h>

#include "world_test_support.h"

namespace rcc::sim {
namespace {

using namespace world_testing;

constexpr double kSrrWidthM = 0.09;    // the suggested widths (docs/world.md, "Wheels")
constexpr double kSrr2kWidthM = 0.12;

/// Ideal sand with furrows only, along x (across every axle), 6 mm RMS: the ground varies
/// across the wheels only.
WorldConfig furrowed_pit() {
  WorldConfig c = ideal_config();
  c.furrows.rms_m = 0.006;
  c.terrain.pad_radius_m = 0.0;
  return c;
}

/// The mean over a rover's four wheels of how far the highest ground within ±w/2 of the wheel
/// centre, across the axle (y, all wheels straight), stands above the ground under the centre.
double expected_lift_m(const World& w, RoverId rover, const RoverConfig& rc) {
  const core::Pose3 p = w.chassis_pose(rover);
  double sum = 0.0;
  for (double sx : {-0.5, 0.5}) {
    for (double sy : {-0.5, 0.5}) {
      const Eigen::Vector3d c = p.position_m + p.orientation * Eigen::Vector3d(sx * rc.wheelbase_m, sy * rc.track_m, 0.0);
      const double centre = w.terrain_height(c.x(), c.y());
      double top = centre;
      for (int k = -20; k <= 20; ++k) {
        top = std::max(top, w.terrain_height(c.x(), c.y() + k / 40.0 * rc.wheel_width_m));
      }
      sum += (top - centre) / 4.0;
    }
  }
  return sum;
}

// Standing across the furrows, each wheel of width w rests on the highest point under its
// footprint: the chassis stands higher than on wheels of no width by the mean of its four
// wheels' lifts (the same sinkage under the same loads).
TEST_F(WorldTest, AWideTyreLiftsARoverStandingAcrossFurrowsByItsFootprintsHighestPoint) {
  WorldConfig narrow = furrowed_pit();
  WorldConfig wide = narrow;
  wide.srr.wheel_width_m = kSrrWidthM;
  wide.srr2k.wheel_width_m = kSrr2kWidthM;
  World a(narrow, kDt);
  World b(wide, kDt);
  for (auto [rover, rc] : {std::pair{RoverId::kSrr, wide.srr}, std::pair{RoverId::kSrr2k, wide.srr2k}}) {
    const double rise = b.chassis_pose(rover).position_m.z() - a.chassis_pose(rover).position_m.z();
    const double lift = expected_lift_m(a, rover, rc);
    EXPECT_GT(lift, 2.0e-4) << "the furrows must reach under the footprints";
    EXPECT_NEAR(rise, lift, 0.15 * lift + 1.0e-4) << "rover " << static_cast<int>(rover);
  }
}

// heading_sigma_rad = 0: every pit is raked along heading_rad, exactly. σ > 0: each seed draws
// its own heading, the same for the same seed, within a few σ of heading_rad.
TEST_F(WorldTest, EachSeedRakesItsPitInItsOwnDirectionWhenTheHeadingIsDrawn) {
  WorldConfig c = furrowed_pit();
  c.furrows.heading_rad = 0.3;
  for (int seed : {1, 2, 3}) {
    c.seed = seed;
    EXPECT_EQ(World(c, kDt).furrow_heading_rad(), 0.3);
  }
  c.furrows.heading_sigma_rad = 0.1;
  c.seed = 1;
  const double first = World(c, kDt).furrow_heading_rad();
  EXPECT_EQ(World(c, kDt).furrow_heading_rad(), first);
  c.seed = 2;
  const double second = World(c, kDt).furrow_heading_rad();
  EXPECT_NE(first, second);
  for (double h : {first, second}) {
    EXPECT_NE(h, 0.3);
    EXPECT_LT(std::abs(h - 0.3), 0.5);
  }
}

/// The direction the pit's ridges run (rad, modulo π): normal to the mean direction of the
/// height gradient over a 10 m square (the structure tensor's principal axis, turned by 90°).
double ridge_heading_rad(const World& w) {
  double jxx = 0.0, jxy = 0.0, jyy = 0.0;
  const double e = 0.02;
  for (int i = 0; i < 100; ++i) {
    for (int j = 0; j < 100; ++j) {
      const double x = -5.0 + 0.1 * i + 0.013, y = -5.0 + 0.1 * j + 0.007;
      const double gx = w.terrain_height(x + e, y) - w.terrain_height(x - e, y);
      const double gy = w.terrain_height(x, y + e) - w.terrain_height(x, y - e);
      jxx += gx * gx;
      jxy += gx * gy;
      jyy += gy * gy;
    }
  }
  return 0.5 * std::atan2(2.0 * jxy, jxx - jyy) - M_PI / 2.0;
}

/// a − b folded into [−π/2, π/2): ridges have no sense of direction.
double ridge_difference(double a, double b) {
  return std::remainder(a - b, M_PI);
}

// The drawn heading is the pit's: its ridges run along it, not along heading_rad.
TEST_F(WorldTest, TheRidgesRunAlongTheDrawnHeading) {
  WorldConfig c = furrowed_pit();
  c.furrows.heading_sigma_rad = 0.3;
  c.seed = 5;
  World w(c, kDt);
  const double drawn = w.furrow_heading_rad();
  ASSERT_GT(std::abs(drawn), 0.1) << "this seed must draw a heading clear of heading_rad";
  EXPECT_NEAR(ridge_difference(ridge_heading_rad(w), drawn), 0.0, 0.02);
}

}  // namespace
}  // namespace rcc::sim
