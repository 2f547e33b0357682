// config/rcc.toml restates the defaults of the structs it covers ([control], [safety], [timing],
// [formation], [executive]): loading it yields exactly the member defaults, field by field
// through visit(), and it names every declared key of those sections and nothing else. And all
// of config/*.toml loaded together change no default. So the files and the structs cannot
// diverge silently.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <toml++/toml.h>

#include "field_collector.h"
#include "document_under_test.h"


namespace rcc::config {
namespace {

using rcc::testing::FieldMap;

/// The sections rcc.toml restates, with their defaults.
FieldMap rcc_toml_fields(const SimRunConfig& config) {
  FieldMap out;
  SimRunConfig copy = config;
  rcc::testing::FieldCollector control(out, "control");
  copy.control.visit(control);
  rcc::testing::FieldCollector safety(out, "safety");
  copy.safety.visit(safety);
  rcc::testing::FieldCollector timing(out, "timing");
  copy.timing.visit(timing);
  rcc::testing::FieldCollector formation(out, "formation");
  copy.formation.visit(formation);
  rcc::testing::FieldCollector executive(out, "executive");
  copy.executive.visit(executive);
  return out;
}

void expect_same_fields(const FieldMap& loaded, const FieldMap& defaults, const std::string& what) {
  ASSERT_EQ(loaded.size(), defaults.size());
  for (const auto& [key, value] : defaults) {
    ASSERT_EQ(loaded.count(key), 1u) << key;
    EXPECT_EQ(loaded.at(key), value) << what << " gives " << key << " = "
                                     << rcc::testing::to_string(loaded.at(key))
                                     << ", the struct default is " << rcc::testing::to_string(value);
  }
}

class DefaultConfigFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir = std::string(RCC_SOURCE_DIR) + "/config";
    path = dir + "/rcc.toml";
    dut = load_config({path});
  }
  std::string dir;
  std::string path;
  SimRunConfig dut;
};

TEST_F(DefaultConfigFileTest, LoadsToExactlyTheStructDefaults) {
  expect_same_fields(rcc_toml_fields(dut), rcc_toml_fields(SimRunConfig{}), path);
  // And it leaves every other section at its defaults too.
  expect_same_fields(rcc::testing::collect_fields(dut), rcc::testing::collect_fields(SimRunConfig{}), path);
}

TEST_F(DefaultConfigFileTest, NamesEveryKeyOfItsSectionsAndNoOtherSection) {
  const toml::table table = toml::parse_file(path);
  for (const auto& [key, value] : rcc_toml_fields(SimRunConfig{})) {
    EXPECT_TRUE(static_cast<bool>(table.at_path(key))) << path << " does not restate " << key;
  }
  const std::vector<std::string> sections = {"control", "safety", "timing", "formation", "executive"};
  for (const auto& [key, node] : table) {
    EXPECT_NE(std::find(sections.begin(), sections.end(), std::string(key.str())), sections.end())
        << path << " has section [" << key.str() << "], which belongs in its own file";
  }
}

TEST_F(DefaultConfigFileTest, AllConfigFilesTogetherChangeNoDefault) {
  std::vector<std::string> files;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (entry.path().extension() == ".toml") files.push_back(entry.path().string());
  }
  std::sort(files.begin(), files.end());
  ASSERT_FALSE(files.empty());
  expect_same_fields(rcc::testing::collect_fields(load_config(files)),
                     rcc::testing::collect_fields(SimRunConfig{}), "config/*.toml");
}

TEST_F(DefaultConfigFileTest, SupervisorFileRestatesAlignmentAndMissionAndNothingElse) {
  const std::string supervisor = dir + "/supervisor.toml";
  const SimRunConfig loaded = load_config({supervisor});
  FieldMap expected, got;
  SimRunConfig defaults;
  SimRunConfig copy = loaded;
  rcc::testing::FieldCollector alignment(expected, "alignment");
  defaults.alignment.visit(alignment);
  rcc::testing::FieldCollector mission(expected, "mission");
  defaults.mission.visit(mission);
  rcc::testing::FieldCollector got_alignment(got, "alignment");
  copy.alignment.visit(got_alignment);
  rcc::testing::FieldCollector got_mission(got, "mission");
  copy.mission.visit(got_mission);
  expect_same_fields(got, expected, supervisor);
  const toml::table table = toml::parse_file(supervisor);
  for (const auto& [key, value] : expected) {
    EXPECT_TRUE(static_cast<bool>(table.at_path(key))) << supervisor << " does not restate " << key;
  }
  for (const auto& [key, node] : table) {
    EXPECT_TRUE(key.str() == "alignment" || key.str() == "mission")
        << supervisor << " has section [" << key.str() << "], which belongs in its own file";
  }
}

TEST_F(DefaultConfigFileTest, SupervisorFileHoldsThePapersAlignmentNumbers) {
  const SimRunConfig loaded = load_config({dir + "/supervisor.toml"});
  EXPECT_EQ(loaded.alignment.tolerance_m, 0.01);             // §3.2.1: within 1 cm
  EXPECT_EQ(loaded.alignment.search_step_m, 0.05);           // §3.2.1: 5 cm increments
  EXPECT_NEAR(loaded.alignment.min_turn_rad, M_PI / 180.0, 1e-15);  // §3.2.1: one degree
}

TEST_F(DefaultConfigFileTest, HoldsThePapersNumbers) {
  EXPECT_EQ(dut.control.drive.kp_cmps_per_unit, 0.4);
  EXPECT_EQ(dut.control.drive.ki_cmps_per_unit, 0.0);
  EXPECT_EQ(dut.control.drive.integral_max, 0.0);
  EXPECT_EQ(dut.control.crab.kp_cmps_per_unit, 0.6);
  EXPECT_EQ(dut.control.crab.ki_cmps_per_unit, 0.05);
  EXPECT_EQ(dut.control.crab.integral_max, 6.0);
  EXPECT_EQ(dut.safety.max_torque_z_nm, 4.0);
  EXPECT_EQ(dut.safety.max_force_y_n, 44.6);
  EXPECT_EQ(dut.timing.ft_samples_per_action, 20);
  EXPECT_EQ(dut.formation.leader_delay_s, 2.0);
}

}  // namespace
}  // namespace rcc::config
