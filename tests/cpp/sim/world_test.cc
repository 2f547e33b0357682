// Physical checks of the ODE world (cpp/sim): each test states the physics it expects.
#include <cmath>

#include <gtest/gtest.h>

#include "rcc/sim/world.h"

namespace rcc::sim {
namespace {

using core::RoverId;

constexpr double kDt = 0.0025;

class WorldTest : public ::testing::Test {
 protected:
  void SetUp() override { dut = std::make_unique<World>(config, kDt); }
  void run(double seconds) {
    const int n = static_cast<int>(std::lround(seconds / kDt));
    for (int i = 0; i < n; ++i) dut->step(kDt);
  }
  WorldConfig config;
  std::unique_ptr<World> dut;
};

// At rest after settling, both wrists carry the beam: the vertical forces on the grippers add up
// to the beam's weight (the beam pulls the grippers down: F_z < 0 in the sensor frame).
TEST_F(WorldTest, WristsCarryTheBeamWeightAtRest) {
  run(1.0);
  const double fz = dut->true_wrench(RoverId::kSrr).force_n.z() +
                    dut->true_wrench(RoverId::kSrr2k).force_n.z();
  EXPECT_NEAR(fz, -config.beam.mass_kg * config.solver.gravity_mps2, 2.0);
}

TEST_F(WorldTest, RejectsAStepOtherThanTheBuiltOne) {
  EXPECT_THROW(dut->step(0.005), std::invalid_argument);
}

}  // namespace
}  // namespace rcc::sim
