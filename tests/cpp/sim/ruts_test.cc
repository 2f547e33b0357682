// The ruts' law (cpp/sim/src/ruts.h): each pass of a loaded wheel sinks the sand by a share of what
// is left to compact, z_n = z_max·(1 − q^n) with q = 1 − z_1/z_max; the rut runs under the wheel's
// path, as wide as its tyre (one grid spacing for a disc), and deeper where the sand is looser.
#include <cmath>

#include <gtest/gtest.h>

#include "ruts.h"

namespace rcc::sim::detail {
namespace {

constexpr double kSpacingM = 0.025;  // the default height map's
constexpr double kSizeM = 4.0;
constexpr int kSamples = 161;        // kSizeM / kSpacingM + 1
constexpr double kFirstM = 0.004;    // z_1
constexpr double kMaxM = 0.01;       // z_max
constexpr double kRadiusM = 0.075;   // SRR's wheel
constexpr double kStepM = 1.0e-4;    // a wheel's roll per 5 ms step at 2 cm/s

RutMap ruts() {
  RutConfig c;
  c.depth_m = kFirstM;
  c.max_depth_m = kMaxM;
  return RutMap(c, kSamples, kSpacingM, kSizeM);
}

/// A wheel rolled along +x (or −x when `to` < `from`) at y = y_m, in steps of kStepM.
void roll_along_x(RutMap& map, double from, double to, double y_m, double width_m = 0.0,
                  double sinkage_factor = 1.0) {
  const int steps = static_cast<int>(std::lround(std::abs(to - from) / kStepM));
  const double step = (to - from) / steps;
  for (int k = 1; k <= steps; ++k) {
    WheelRoll roll;
    roll.x_m = from + k * step;
    roll.y_m = y_m;
    roll.travel_m = step;  // along d = +x: negative when it backs
    roll.radius_m = kRadiusM;
    roll.width_m = width_m;
    roll.sinkage_factor = sinkage_factor;
    map.compact(roll);
  }
}

// One pass sinks z_1, the second z_1·q more, and many passes approach z_max without passing it.
TEST(Ruts, EachPassSinksTheSandLessThanTheOneBeforeTowardItsSaturation) {
  RutMap map = ruts();
  const double q = 1.0 - kFirstM / kMaxM;
  double previous = 0.0, previous_gain = kMaxM;
  for (int n = 1; n <= 12; ++n) {
    roll_along_x(map, -1.0, 1.0, 0.0);
    const double depth = map.depth_m(0.0, 0.0);
    EXPECT_NEAR(depth, kMaxM * (1.0 - std::pow(q, n)), 0.01 * kFirstM) << "after pass " << n;
    EXPECT_LT(depth - previous, previous_gain) << "pass " << n << " sinks less than the one before";
    EXPECT_LE(depth, kMaxM);
    previous_gain = depth - previous;
    previous = depth;
  }
  EXPECT_GT(previous, 0.99 * kMaxM);
}

// Driving forward and backing over the same strip is two passes: the rut is z_1·(1 + q) deep.
TEST(Ruts, BackingOverTheSameStripIsASecondPass) {
  RutMap once = ruts(), twice = ruts();
  roll_along_x(once, -1.0, 1.0, 0.0);
  roll_along_x(twice, -1.0, 1.0, 0.0);
  roll_along_x(twice, 1.0, -1.0, 0.0);
  const double q = 1.0 - kFirstM / kMaxM;
  for (double x : {-0.5, 0.0, 0.5}) {
    EXPECT_NEAR(once.depth_m(x, 0.0), kFirstM, 0.01 * kFirstM) << x;
    EXPECT_NEAR(twice.depth_m(x, 0.0), kFirstM * (1.0 + q), 0.01 * kFirstM) << x;
  }
}

// The rut runs where the wheel went: none before the wheel's start, ahead of its front
// half-contact or beside it (the tyre's width and a grid spacing to either side): a tyre of 12 cm
// ruts 5 cm to either side of its path where a disc does not.
TEST(Ruts, TheRutRunsUnderTheWheelsPathAsWideAsItsTyre) {
  RutMap disc = ruts(), tyre = ruts();
  roll_along_x(disc, -1.0, 0.5, 0.0);
  roll_along_x(tyre, -1.0, 0.5, 0.0, 0.12);
  EXPECT_EQ(disc.depth_m(-1.2, 0.0), 0.0) << "behind the start";
  EXPECT_EQ(disc.depth_m(0.5 + 0.5 * kRadiusM + kSpacingM, 0.0), 0.0) << "ahead of the front contact";
  for (double beside : {-0.05, 0.05}) {
    EXPECT_EQ(disc.depth_m(0.0, beside), 0.0);
    EXPECT_NEAR(tyre.depth_m(0.0, beside), kFirstM, 0.01 * kFirstM);
    EXPECT_EQ(tyre.depth_m(0.0, 2.5 * beside), 0.0);
  }
}

// Looser sand (a larger sinkage factor) ruts deeper in proportion; a wheel that does not roll
// compacts nothing.
TEST(Ruts, LooseSandRutsDeeperAndAWheelAtRestLeavesNone) {
  RutMap firm = ruts(), loose = ruts(), rest = ruts();
  roll_along_x(firm, -1.0, 1.0, 0.0, 0.0, 1.0);
  roll_along_x(loose, -1.0, 1.0, 0.0, 0.0, 1.5);
  EXPECT_NEAR(loose.depth_m(0.0, 0.0), 1.5 * firm.depth_m(0.0, 0.0), 1e-12);
  WheelRoll still;
  still.radius_m = kRadiusM;
  for (int k = 0; k < 1000; ++k) rest.compact(still);
  EXPECT_EQ(rest.depth_m(0.0, 0.0), 0.0);
}

}  // namespace
}  // namespace rcc::sim::detail
