// The world refuses what it cannot build: a step other than its own, and invalid or
// unsampleable configurations, naming the key.
#include <cmath>
#include <string>
#include <utility>

#include <gtest/gtest.h>

#include "world_test_support.h"

namespace rcc::sim {
namespace {

using namespace world_testing;

// Each config is refused by World's constructor with a ConfigError naming its key.
template <std::size_t N>
void expect_each_refused_naming(const std::pair<WorldConfig, std::string> (&cases)[N]) {
  for (const auto& [config, key] : cases) {
    try {
      World w(config, kDt);
      ADD_FAILURE() << "accepted a value that should name " << key;
    } catch (const core::ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
    }
  }
}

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
  expect_each_refused_naming(cases);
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
  expect_each_refused_naming(cases);
}

// A rut cannot be negative or not a number, nor a pass sink past the ruts' saturation; each
// refusal names its key.
TEST_F(WorldTest, RejectsANegativeOrNanRutDepthAndAFirstPassPastTheSaturationNamingTheKey) {
  WorldConfig negative = ideal_config();
  negative.ruts.depth_m = -0.001;
  WorldConfig nan_depth = ideal_config();
  nan_depth.ruts.depth_m = std::nan("");
  WorldConfig nan_max = ideal_config();
  nan_max.ruts.max_depth_m = std::nan("");
  WorldConfig zero_max = ideal_config();
  zero_max.ruts.max_depth_m = 0.0;
  WorldConfig past = ideal_config();
  past.ruts.depth_m = 0.02;
  past.ruts.max_depth_m = 0.01;
  const std::pair<WorldConfig, std::string> cases[] = {{negative, "world.ruts.depth_m"},
                                                       {nan_depth, "world.ruts.depth_m"},
                                                       {nan_max, "world.ruts.max_depth_m"},
                                                       {zero_max, "world.ruts.max_depth_m"},
                                                       {past, "world.ruts.depth_m"}};
  expect_each_refused_naming(cases);
}

}  // namespace
}  // namespace rcc::sim
