// The ruts in the world (world.ruts, cpp/sim/src/ruts.h): a team's drive leaves one pass of its
// front wheels and two where the rear wheels followed them in the same track, under the wheels and
// not beside them; the wheels stand in their ruts; ruts off, the sand is the pit's own; a world
// built again (a reset) is a fresh pit; only the rovers' wheels compact the sand.
#include <array>
#include <cmath>

#include <gtest/gtest.h>

#include "world_test_support.h"

namespace rcc::sim {
namespace {

using namespace world_testing;

constexpr double kFirstM = 0.004;  // z_1 (docs/ruts.md)
constexpr double kMaxM = 0.01;     // z_max
constexpr double kDriveS = 45.0;   // at kSpeed: 0.9 m, more than SRR2K's wheelbase and contact

/// Ideal (flat) sand with ruts and the suggested tyre widths: the ground is 0 but for the ruts.
WorldConfig rutted(WorldConfig c = ideal_config()) {
  c.ruts.depth_m = kFirstM;
  c.ruts.max_depth_m = kMaxM;
  c.srr.wheel_width_m = 0.09;
  c.srr2k.wheel_width_m = 0.12;
  return c;
}

/// Where one rover's wheels went in a drive along +x: its left track's y, the rear wheels' start
/// x, and how far the chassis went.
struct Tracks {
  double left_y_m = 0.0, right_y_m = 0.0, centre_y_m = 0.0;
  double rear_start_x_m = 0.0, travel_m = 0.0;
};

/// Drives both rovers kDriveS forward at kSpeed; the tracks of each (SRR, SRR2K).
std::array<Tracks, 2> drive_team(World& w) {
  std::array<Tracks, 2> out;
  const RoverConfig rc[2] = {w.config().srr, w.config().srr2k};
  for (int r = 0; r < 2; ++r) {
    const core::Pose3 p = w.chassis_pose(static_cast<RoverId>(r));
    out[r].centre_y_m = p.position_m.y();
    out[r].left_y_m = p.position_m.y() + rc[r].track_m / 2.0;
    out[r].right_y_m = p.position_m.y() - rc[r].track_m / 2.0;
    out[r].rear_start_x_m = p.position_m.x() - rc[r].wheelbase_m / 2.0;
    w.command_body_velocity(static_cast<RoverId>(r), {kSpeed, 0.0, 0.0});
  }
  for (int i = 0; i < static_cast<int>(kDriveS / kDt); ++i) w.step(kDt);
  for (int r = 0; r < 2; ++r) {
    out[r].travel_m = w.chassis_pose(static_cast<RoverId>(r)).position_m.x() -
                      (out[r].rear_start_x_m + rc[r].wheelbase_m / 2.0);
  }
  return out;
}

// Behind the rear wheels both wheels of a side have passed: the rut is z_1·(1 + q) deep; between
// the rear and the front wheels' ends only the front wheel has: z_1. Between the tracks and
// outside them the sand is untouched.
TEST_F(WorldTest, AStripDrivenTwiceHoldsADeeperRutThanOnceAndOnlyUnderTheWheels) {
  make(rutted());
  const std::array<Tracks, 2> tracks = drive_team(*dut);
  const double q = 1.0 - kFirstM / kMaxM;
  const RoverConfig rc[2] = {config.srr, config.srr2k};
  for (int r = 0; r < 2; ++r) {
    const Tracks& t = tracks[static_cast<std::size_t>(r)];
    const double wb = rc[r].wheelbase_m, lead = rc[r].wheel_radius_m / 2.0;
    ASSERT_GT(t.travel_m, wb + 2.0 * lead) << "the drive must take the rear wheels over the front's rut";
    const double twice_x = t.rear_start_x_m + (wb + lead + t.travel_m) / 2.0;
    const double once_x = t.rear_start_x_m + t.travel_m + (lead + wb) / 2.0;
    for (double y : {t.left_y_m, t.right_y_m}) {
      const double once = -dut->terrain_height(once_x, y);
      const double twice = -dut->terrain_height(twice_x, y);
      EXPECT_NEAR(once, kFirstM, 0.1 * kFirstM) << "rover " << r << " track y " << y;
      EXPECT_NEAR(twice, kFirstM * (1.0 + q), 0.1 * kFirstM) << "rover " << r << " track y " << y;
      EXPECT_GT(twice, once + 0.5 * kFirstM * q);
      EXPECT_EQ(dut->terrain_height(twice_x, y + (y > t.centre_y_m ? 0.12 : -0.12)), 0.0) << "outside";
    }
    EXPECT_EQ(dut->terrain_height(twice_x, t.centre_y_m), 0.0) << "between the tracks";
    EXPECT_EQ(dut->terrain_height(t.rear_start_x_m - 0.1, t.left_y_m), 0.0) << "behind the start";
  }
}

// The wheels stand in their ruts: after the drive each chassis stands lower than on the same sand
// without ruts by the mean of its wheels' ruts, z_1 under the front wheels and z_1·(1 + q) under
// the rear ones (the same loads on the same springs).
TEST_F(WorldTest, TheWheelsStandInTheirRuts) {
  WorldConfig flat = ideal_config();
  flat.srr.wheel_width_m = 0.09;
  flat.srr2k.wheel_width_m = 0.12;
  World plain(flat, kDt);
  make(rutted(flat));
  drive_team(plain);
  drive_team(*dut);
  const double q = 1.0 - kFirstM / kMaxM;
  for (RoverId r : {RoverId::kSrr, RoverId::kSrr2k}) {
    const double drop = plain.chassis_pose(r).position_m.z() - dut->chassis_pose(r).position_m.z();
    EXPECT_NEAR(drop, kFirstM * (2.0 + q) / 2.0, 0.15 * kFirstM) << "rover " << static_cast<int>(r);
  }
}

// Ruts off (depth 0, the default), a drive leaves the seeded pit as it was built, to the bit; on,
// the same drive lowers it under the wheels.
TEST_F(WorldTest, WithoutRutsTheSandAfterADriveIsThePitsOwn) {
  WorldConfig pit;  // the default, seeded pit
  World fresh(pit, kDt);
  make(pit);
  const std::array<Tracks, 2> tracks = drive_team(*dut);
  WorldConfig on = pit;
  on.ruts.depth_m = kFirstM;
  World rutted_pit(on, kDt);
  drive_team(rutted_pit);
  for (const Tracks& t : tracks) {
    for (double y : {t.left_y_m, t.centre_y_m, t.right_y_m}) {
      for (double x = t.rear_start_x_m; x < t.rear_start_x_m + t.travel_m; x += 0.05) {
        EXPECT_EQ(dut->terrain_height(x, y), fresh.terrain_height(x, y)) << x << ", " << y;
      }
    }
    const double x = t.rear_start_x_m + t.travel_m - 0.1;  // where both wheels of a side passed
    EXPECT_LT(rutted_pit.terrain_height(x, t.left_y_m), fresh.terrain_height(x, t.left_y_m) - 0.25 * kFirstM);
  }
}

// The same seed and drive make the same ruts, to the bit; a world built again from the same
// config (what a reset does) is a fresh pit.
TEST_F(WorldTest, RutsAreSeededLikeTheRestAndAResetIsAFreshPit) {
  const WorldConfig c = rutted(WorldConfig{});
  World a(c, kDt), b(c, kDt);
  const std::array<Tracks, 2> tracks = drive_team(a);
  drive_team(b);
  EXPECT_EQ(hash_truth(a.truth()), hash_truth(b.truth()));
  World again(c, kDt);
  WorldConfig off = c;
  off.ruts.depth_m = 0.0;
  World pit(off, kDt);
  for (const Tracks& t : tracks) {
    for (double x = t.rear_start_x_m; x < t.rear_start_x_m + t.travel_m; x += 0.05) {
      EXPECT_EQ(a.terrain_height(x, t.left_y_m), b.terrain_height(x, t.left_y_m));
      EXPECT_EQ(again.terrain_height(x, t.left_y_m), pit.terrain_height(x, t.left_y_m));
    }
  }
}

// A beam dropped on the sand lies on it and leaves it as it was: only wheels compact.
TEST_F(WorldTest, ABeamOnTheSandLeavesNoRut) {
  make(rutted());
  dut->drop_beam(2.0, 2.0, 0.1, 0.3);
  run(3.0);
  for (double dx = -1.0; dx <= 1.0; dx += 0.05) EXPECT_EQ(dut->terrain_height(2.0 + dx, 2.0), 0.0);
}

}  // namespace
}  // namespace rcc::sim
