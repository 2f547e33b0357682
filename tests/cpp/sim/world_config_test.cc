// The world refuses what it cannot build: a step other than its own, and invalid or
// unsampleable configurations, naming the key.
#include <string>
#include <utility>

#include <gtest/gtest.h>

#include "world_test_support.h"

namespace rcc::sim {
namespace {

using namespace world_testing;

TEST_F(WorldTest, RejectsAStepOtherThanTheBuiltOne) {
  EXPECT_THROW(dut->step(0.5 * kDt), std::invalid_argument);
}

TEST_F(WorldTest, RejectsAnInvalidConfigNamingTheKey) {
  WorldConfig bad = ideal_config();
  bad.wrist.yaw_stiffness_nm_per_rad = -1.0;
  try {
    World w(bad, kDt);
    FAIL() << "expected ConfigError";
  } catch (const core::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("world.wrist.yaw_stiffness_nm_per_rad"), std::string::npos)
        << e.what();
  }
}

TEST_F(WorldTest, RejectsARoughnessBandBelowTheSamplingLimitNamingTheKey) {
  WorldConfig c;
  c.terrain.resolution_m = 0.05;
  c.terrain.shortest_wavelength_m = 0.06;
  try {
    World w(c, kDt);
    FAIL() << "accepted a band below 2 samples per wavelength";
  } catch (const core::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("world.terrain.shortest_wavelength_m"), std::string::npos) << e.what();
  }
}

TEST_F(WorldTest, RejectsFurrowsBelowTheSamplingLimitOrWithAnInvertedBandNamingTheKey) {
  WorldConfig below;
  below.furrows.shortest_wavelength_m = 0.04;  // < 2 × the 0.025 m resolution
  WorldConfig inverted;
  inverted.furrows.longest_wavelength_m = 0.1;  // < the 0.2 m shortest
  const std::pair<WorldConfig, std::string> cases[] = {
      {below, "world.furrows.shortest_wavelength_m"}, {inverted, "world.furrows.longest_wavelength_m"}};
  for (const auto& [config, key] : cases) {
    try {
      World w(config, kDt);
      ADD_FAILURE() << "accepted a furrow band that should name " << key;
    } catch (const core::ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
    }
  }
}

// A tyre's width and the furrows' heading spread cannot be negative, nor the width wider than
// half a metre; each refusal names its key.
TEST_F(WorldTest, RejectsANegativeOrOversizedTyreWidthAndANegativeHeadingSpreadNamingTheKey) {
  WorldConfig negative_width = ideal_config();
  negative_width.srr.wheel_width_m = -0.01;
  WorldConfig wide = ideal_config();
  wide.srr2k.wheel_width_m = 0.6;
  WorldConfig spread = ideal_config();
  spread.furrows.heading_sigma_rad = -0.1;
  const std::pair<WorldConfig, std::string> cases[] = {{negative_width, "world.srr.wheel_width_m"},
                                                       {wide, "world.srr2k.wheel_width_m"},
                                                       {spread, "world.furrows.heading_sigma_rad"}};
  for (const auto& [config, key] : cases) {
    try {
      World w(config, kDt);
      ADD_FAILURE() << "accepted a value that should name " << key;
    } catch (const core::ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace rcc::sim
