// Carrying, grasping and placing beams: the wrists carry the beam's weight, grip and release
// at the storage, and a placed beam seats only within the capture tolerance.

#include <gtest/gtest.h>

#include "world_test_support.h"

namespace rcc::sim {
namespace {

using namespace world_testing;

// At rest after settling, both wrists carry the beam: the vertical forces on the grippers add up
// to the beam's weight (the beam pulls the grippers down: F_z < 0 in the sensor frame).
TEST_F(WorldTest, WristsCarryTheBeamWeightAtRest) {
  const double fz = averaged(RoverId::kSrr, 0.5).force_n.z() + averaged(RoverId::kSrr2k, 0.5).force_n.z();
  EXPECT_NEAR(fz, -config.beam.mass_kg * config.solver.gravity_mps2, 2.0);
}

// Storage: the team stands with its grippers above a stored beam's grasp points. Lowering the
// arms brings them within reach, grip attaches the beam and lifting carries it off the supports,
// the grippers holding its weight (F_z sums to −m·g); release lets it drop back onto the
// supports and the wrists read nothing.
TEST_F(WorldTest, GraspAndRelease) {
  WorldConfig c = ideal_config();
  c.start_grasped = false;
  c.start_x_m = c.storage.x_m + 0.5 * c.storage.spacing_m;  // the second of two stored beams
  c.start_y_m = c.storage.y_m;
  make(c);
  int id = -1;
  double stored_z = 0.0;
  for (const core::BeamState& b : dut->beams()) {
    if (b.where == "storage" && std::abs(b.pose.position_m.x() - c.start_x_m) < 0.01) {
      id = b.id;
      stored_z = b.pose.position_m.z();
    }
  }
  ASSERT_GE(id, 0);
  EXPECT_FALSE(dut->grip(RoverId::kSrr)) << "nothing within reach at carry height";
  for (RoverId r : {RoverId::kSrr, RoverId::kSrr2k}) {
    const double down = stored_z - dut->truth().rovers[static_cast<int>(r)].gripper.position_m.z();
    dut->command_arm(r, {down, 0.0});
  }
  run(4.0);
  ASSERT_TRUE(dut->grip(RoverId::kSrr));
  ASSERT_TRUE(dut->grip(RoverId::kSrr2k));
  for (RoverId r : {RoverId::kSrr, RoverId::kSrr2k}) dut->command_arm(r, {0.0, 0.0});
  run(4.0);
  const core::BeamState lifted = dut->beams()[static_cast<std::size_t>(id)];
  EXPECT_EQ(lifted.where, "carried");
  EXPECT_GT(lifted.pose.position_m.z(), stored_z + 0.05);
  const double fz = averaged(RoverId::kSrr, 0.5).force_n.z() + averaged(RoverId::kSrr2k, 0.5).force_n.z();
  EXPECT_NEAR(fz, -c.beam.mass_kg * c.solver.gravity_mps2, 3.0);

  dut->release(RoverId::kSrr);
  dut->release(RoverId::kSrr2k);
  run(2.0);
  const core::BeamState dropped = dut->beams()[static_cast<std::size_t>(id)];
  EXPECT_EQ(dropped.where, "free");
  EXPECT_NEAR(dropped.pose.position_m.z(), stored_z, 0.005) << "back on the supports";
  EXPECT_DOUBLE_EQ(dut->true_wrench(RoverId::kSrr).force_n.norm(), 0.0);
  EXPECT_FALSE(dut->truth().rovers[1].gripping);
}

// Within the capture tolerance (1 cm) the cones drop into the holes of the course below and the
// beam rests flush on it: seated, one course up.
TEST_F(WorldTest, PlacedBeamSeatsWhenAlignedWithinTolerance) {
  const core::BeamState b = place_beam(0.004);
  EXPECT_TRUE(b.seated);
  EXPECT_EQ(b.course, config.structure.courses_built);
  EXPECT_NEAR(b.pose.position_m.z(), dut->structure_slot_pose(config.structure.courses_built).position_m.z(), 0.003);
}

// 3 cm off, the cones land on the top face of the beam below: the beam rests on its cone tips,
// a cone height too high, and is not seated.
TEST_F(WorldTest, PlacedBeamDoesNotSeatWhen3cmOff) {
  const core::BeamState b = place_beam(0.03);
  EXPECT_FALSE(b.seated);
  EXPECT_NEAR(b.pose.position_m.z() - dut->structure_slot_pose(config.structure.courses_built).position_m.z(),
              config.beam.cone_height_m, 0.006);
}

}  // namespace
}  // namespace rcc::sim
