// Repeatability and stability: the same seed gives bit-identical truth whatever else steps,
// and a long drive on the seeded terrain stays bounded.
#include <cstdint>

#include <gtest/gtest.h>

#include "world_test_support.h"

namespace rcc::sim {
namespace {

using namespace world_testing;

// Same seed and config: bit-identical truth over a 60 s drive (the default direct step, one
// thread, ODE's random generator seeded per world and saved/restored around each step), even
// with another world stepping in between.
TEST_F(WorldTest, SameSeedGivesBitIdenticalTruth) {
  auto run_hash = [](World& w, World* other) {
    w.command_body_velocity(RoverId::kSrr, {kSpeed, 0.0, 0.0});
    w.command_body_velocity(RoverId::kSrr2k, {kSpeed, 0.0, 0.0});
    std::uint64_t h = 14695981039346656037ull;
    for (int i = 0; i < static_cast<int>(60.0 / kDt); ++i) {
      w.step(kDt);
      if (other) other->step(kDt);
      if (i % 40 == 0) h = hash_truth(w.truth(), h);
    }
    return h;
  };
  WorldConfig c;
  World a(c, kDt);
  World b(c, kDt);
  WorldConfig other_config;
  other_config.seed = 99;
  World other(other_config, kDt);
  const std::uint64_t ha = run_hash(a, nullptr);
  const std::uint64_t hb = run_hash(b, &other);
  EXPECT_EQ(ha, hb);
  WorldConfig d = c;
  d.seed = c.seed + 1;
  World e(d, kDt);
  EXPECT_NE(run_hash(e, nullptr), ha) << "a different seed gives a different world";
}

// Ten minutes of driving on the seeded terrain, 300 cm forward and back twice (formation
// open loop): no NaN, kinetic energy of a slow team (well under 1 J), joint forces bounded (no
// solver blow-up), wrist readings within a fraction of the sensor range.
TEST_F(WorldTest, NothingExplodesOverATenMinuteDrive) {
  make(WorldConfig{});
  double max_energy = 0.0, max_force = 0.0;
  for (int s = 0; s < 600; ++s) {
    const double v = (s / 150) % 2 == 0 ? kSpeed : -kSpeed;
    drive(RoverId::kSrr, v);
    drive(RoverId::kSrr2k, v);
    run(1.0);
    const core::PlantTruth t = dut->truth();
    max_energy = std::max(max_energy, t.kinetic_energy_j);
    max_force = std::max(max_force, t.max_joint_force_n);
    for (const core::RoverTruth& r : t.rovers) {
      ASSERT_TRUE(r.chassis.position_m.allFinite());
      ASSERT_TRUE(r.wrist_wrench.all_finite());
      ASSERT_LT(r.wrist_wrench.force_n.norm(), 150.0) << "at " << t.time_s << " s";
    }
  }
  EXPECT_LT(max_energy, 1.0);
  EXPECT_LT(max_force, 300.0);
}

}  // namespace
}  // namespace rcc::sim
