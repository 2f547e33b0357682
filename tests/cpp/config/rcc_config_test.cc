// The TOML loader: defaults, then files, then --set overrides, validated once. Every bad value
// (unknown key, wrong type, NaN/inf, out of range, physics step not dividing the F/T period)
// stops loading with a message naming the key, the value and the accepted range, and a failed
// update leaves the configuration as it was.
#include "document_under_test.h"

#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "field_collector.h"
#include "regex_expect.h"


namespace rcc::config {
namespace {

using core::ConfigError;

class RccConfigTest : public ::testing::Test {
 protected:
  void SetUp() override { before = to_toml(dut); }
  std::string write_file(const std::string& name, const std::string& text) {
    const std::string path = ::testing::TempDir() + "/rcc_config_test_" + name;
    std::ofstream(path) << text;
    return path;
  }
  SimRunConfig dut;
  std::string before;
};

TEST_F(RccConfigTest, DefaultsAreValid) {
  EXPECT_NO_THROW(dut.validate());
  EXPECT_EQ(dut.timing.physics_steps_per_ft_sample(), 1);  // 5 ms: one step per 5 ms F/T period
}

TEST_F(RccConfigTest, NoFilesNoOverridesGivesTheDefaults) {
  EXPECT_EQ(to_toml(load_config({})), before);
}

TEST_F(RccConfigTest, UnknownKeyIsRejectedWithItsDottedName) {
  RCC_EXPECT_THROW_MATCHING(apply_toml(dut, "[control.drive]\nkp = 0.4\n", "test.toml"), ConfigError,
                            R"(unknown key control\.drive\.kp; known keys here: .*kp_cmps_per_lbfin)");
  // A gain in the N·m reading's key (before the gains were read in lbf·in) is not taken silently
  // in the new unit: the key is unknown and the message lists the unit-named ones.
  RCC_EXPECT_THROW_MATCHING(load_config({}, {"control.drive.kp_cmps_per_nm=0.4"}), ConfigError,
                            R"(unknown key control\.drive\.kp_cmps_per_nm; known keys here: .*kp_cmps_per_lbfin)");
  RCC_EXPECT_THROW_MATCHING(apply_toml(dut, "[bogus]\nx = 1\n", "test.toml"), ConfigError,
                            R"(unknown key bogus)");
  RCC_EXPECT_THROW_MATCHING(load_config({}, {"safety.max_torque=5"}), ConfigError,
                            R"(unknown key safety\.max_torque\b)");
  EXPECT_EQ(to_toml(dut), before);
}

TEST_F(RccConfigTest, WrongTypeIsRejected) {
  RCC_EXPECT_THROW_MATCHING(apply_toml(dut, "[safety]\nsustain_samples = 10.5\n", "t.toml"),
                            ConfigError,
                            R"(safety\.sustain_samples = 10\.5 has the wrong type: expected an integer, got a float)");
  RCC_EXPECT_THROW_MATCHING(apply_toml(dut, "[safety]\nmax_torque_z_nm = \"4\"\n", "t.toml"),
                            ConfigError,
                            R"(safety\.max_torque_z_nm = .*4.* has the wrong type: expected a number in N·m, got a string)");
  RCC_EXPECT_THROW_MATCHING(apply_toml(dut, "[formation]\nleader = 1\n", "t.toml"), ConfigError,
                            R"(formation\.leader = 1 has the wrong type: expected a string)");
  RCC_EXPECT_THROW_MATCHING(apply_toml(dut, "control = 3\n", "t.toml"), ConfigError,
                            R"(control must be a table)");
  EXPECT_EQ(to_toml(dut), before);
}

TEST_F(RccConfigTest, NonFiniteValuesAreRejected) {
  for (const std::string value : {"nan", "inf", "-inf", "+inf"}) {
    const std::string shown = value == "+inf" ? "inf" : value;
    RCC_EXPECT_THROW_MATCHING(
        load_config({}, {"safety.max_torque_z_nm=" + value}), ConfigError,
        R"(safety\.max_torque_z_nm = )" + shown + R"( is not a finite number; accepted: \[0\.01, 100\] N·m)");
  }
  const std::string path = write_file("nan.toml", "[control.crab]\nkp_cmps_per_lbf = nan\n");
  RCC_EXPECT_THROW_MATCHING(load_config({path}), ConfigError,
                            R"(control\.crab\.kp_cmps_per_lbf = nan is not a finite number)");
}

TEST_F(RccConfigTest, OutOfRangeNamesKeyValueAndRange) {
  struct Case {
    std::string assignment;
    std::string pattern;
  };
  const Case cases[] = {
      {"control.drive.kp_cmps_per_lbfin=-0.4",
       R"(control\.drive\.kp_cmps_per_lbfin = -0\.4 is out of range; accepted: \[0, 100\] \(cm/s\)/\(lbf·in\))"},
      {"control.crab.integral_max_lbf=1e5",
       R"(control\.crab\.integral_max_lbf = 100000 is out of range; accepted: \[0, 10000\] lbf)"},
      {"safety.max_force_y_n=0",
       R"(safety\.max_force_y_n = 0 is out of range; accepted: \[0\.01, 1000\] N)"},
      {"safety.sustain_samples=0",
       R"(safety\.sustain_samples = 0 is out of range; accepted: \[1, 10000\])"},
      {"timing.action_rate_hz=1000",
       R"(timing\.action_rate_hz = 1000 is out of range; accepted: \[0\.5, 100\] Hz)"},
      {"formation.leader=bob",
       R"(formation\.leader = "bob" is not accepted; accepted: srr, srr2k)"},
      {"executive.watchdog_timeout_s=-1",
       R"(executive\.watchdog_timeout_s = -1 is out of range; accepted: \[0\.05, 60\] s)"},
  };
  for (const Case& c : cases) {
    RCC_EXPECT_THROW_MATCHING(load_config({}, {c.assignment}), ConfigError, c.pattern);
  }
}

TEST_F(RccConfigTest, OverridesApplyInOrderOnTopOfFiles) {
  const std::string path = write_file("crab.toml", "[control.crab]\nkp_cmps_per_lbf = 0.7\n");
  const SimRunConfig config = load_config(
      {path}, {"control.crab.kp_cmps_per_lbf=0.8", "formation.leader=srr2k",
               "timing.ft_samples_per_action=10", "safety.sustain_samples=5",
               "safety.sustain_samples=6", "control.lateral_force_lever_arm_m=0.12",
               "world.wrist.sensor_to_grasp_m=0.12"});
  EXPECT_EQ(config.control.crab.kp_cmps_per_unit, 0.8);
  EXPECT_EQ(config.formation.leader, "srr2k");
  EXPECT_EQ(config.timing.ft_samples_per_action, 10);
  EXPECT_EQ(config.safety.sustain_samples, 6);  // the last one wins
  EXPECT_EQ(config.control.lateral_force_lever_arm_m, 0.12);
  EXPECT_EQ(config.control.drive.kp_cmps_per_unit, 0.4);  // untouched keys keep their defaults
}

// The controller's lever arm is a belief, the wrist's a fact of the world: a build whose wrist
// differs from the controller's figure is a world to run in, not a configuration error.
TEST_F(RccConfigTest, TheControllersLeverArmMayDifferFromTheWorldsWrist) {
  const SimRunConfig config = load_config({}, {"control.lateral_force_lever_arm_m=0.05"});
  EXPECT_EQ(config.control.lateral_force_lever_arm_m, 0.05);
  EXPECT_EQ(config.world.wrist.sensor_to_grasp_m, 0.04);
}

TEST_F(RccConfigTest, LockstepLeadMayNotExceedTheWatchdog) {
  RCC_EXPECT_THROW_MATCHING(load_config({}, {"executive.lockstep_lead_s=0.4"}), ConfigError,
                            R"(executive\.lockstep_lead_s = 0\.4 exceeds executive\.watchdog_timeout_s = 0\.3)");
  EXPECT_EQ(load_config({}, {"executive.lockstep_lead_s=0.3"}).executive.lockstep_lead_s, 0.3);
}

TEST_F(RccConfigTest, AClockOffsetMustLeaveTheSilenceTimeoutRoomEitherWay) {
  // Defaults: latency 0.02 s, one tick 0.1 s, silence timeout 1.0 s: |offset| < 0.88 s.
  for (const char* offset : {"link.clock_offset_s=0.9", "link.clock_offset_s=-0.9"}) {
    RCC_EXPECT_THROW_MATCHING(load_config({}, {offset}), ConfigError,
                              R"(link\.clock_offset_s = -?0\.9 s: .* reaches link\.silence_timeout_s = 1 s)");
  }
  EXPECT_EQ(load_config({}, {"link.clock_offset_s=-0.5"}).link.clock_offset_s, -0.5);
}

TEST_F(RccConfigTest, LaterFilesOverrideEarlierOnes) {
  const std::string first = write_file("a.toml", "[safety]\nmax_torque_z_nm = 3.0\nmax_force_y_n = 40.0\n");
  const std::string second = write_file("b.toml", "[safety]\nmax_torque_z_nm = 5.0\n");
  const SimRunConfig config = load_config({first, second});
  EXPECT_EQ(config.safety.max_torque_z_nm, 5.0);
  EXPECT_EQ(config.safety.max_force_y_n, 40.0);
}

TEST_F(RccConfigTest, FailedOverrideLeavesTheConfigUnchanged) {
  apply_override(dut, "control.drive.kp_cmps_per_lbfin=0.5");
  before = to_toml(dut);
  EXPECT_THROW(apply_override(dut, "control.drive.kp_cmps_per_lbfin=\"fast\""), ConfigError);
  EXPECT_THROW(apply_override(dut, "control.drive.kp_cmps_per_lbfin=[1, 2]"), ConfigError);
  EXPECT_THROW(apply_override(dut, "control.drive.no_such_key=1"), ConfigError);
  EXPECT_THROW(apply_override(dut, "control.drive.kp_cmps_per_lbfin"), ConfigError);
  EXPECT_THROW(apply_override(dut, "=1"), ConfigError);
  EXPECT_EQ(to_toml(dut), before);
  EXPECT_EQ(dut.control.drive.kp_cmps_per_unit, 0.5);
}

TEST_F(RccConfigTest, FailedDocumentAppliesNoneOfItsKeys) {
  // The good key before the bad one must not stick.
  EXPECT_THROW(apply_toml(dut, "[safety]\nmax_torque_z_nm = 3.0\nsustain_samples = \"ten\"\n", "t.toml"),
               ConfigError);
  EXPECT_EQ(to_toml(dut), before);
}

TEST_F(RccConfigTest, FailedLoadReportsTheFirstBadOverride) {
  RCC_EXPECT_THROW_MATCHING(
      load_config({}, {"safety.max_torque_z_nm=3.0", "safety.max_force_y_n=-1"}), ConfigError,
      R"(safety\.max_force_y_n = -1 is out of range)");
}

TEST_F(RccConfigTest, PhysicsStepMustDivideTheFtPeriod) {
  RCC_EXPECT_THROW_MATCHING(
      load_config({}, {"timing.physics_dt_s=0.003"}), ConfigError,
      R"(timing\.physics_dt_s = 0\.003 does not divide the F/T period .* = 0\.005 s)");
  // 5 ms F/T period (10 Hz × 20): 1 ms divides it (5 steps), so does 5 ms (1 step).
  EXPECT_EQ(load_config({}, {"timing.physics_dt_s=0.001"}).timing.physics_steps_per_ft_sample(), 5);
  EXPECT_EQ(load_config({}, {"timing.physics_dt_s=0.005"}).timing.physics_steps_per_ft_sample(), 1);
  // Longer than the F/T period: no whole number of steps.
  EXPECT_THROW(load_config({}, {"timing.physics_dt_s=0.01"}), ConfigError);
  // Changing the F/T rate instead: 40 samples per tick at 10 Hz is a 2.5 ms period, one 2.5 ms
  // step; the default 5 ms step is longer than that period.
  EXPECT_EQ(load_config({}, {"timing.ft_samples_per_action=40", "timing.physics_dt_s=0.0025"})
                .timing.physics_steps_per_ft_sample(), 1);
  EXPECT_THROW(load_config({}, {"timing.ft_samples_per_action=40"}), ConfigError);
  EXPECT_THROW(load_config({}, {"timing.ft_samples_per_action=30", "timing.physics_dt_s=0.0025"}), ConfigError);
}

TEST_F(RccConfigTest, SyntaxErrorNamesTheSource) {
  RCC_EXPECT_THROW_MATCHING(apply_toml(dut, "[safety\n", "broken.toml"), ConfigError,
                            R"(broken\.toml: not valid TOML: .*\(line 1)");
  EXPECT_EQ(to_toml(dut), before);
}

TEST_F(RccConfigTest, MissingFileIsNamed) {
  RCC_EXPECT_THROW_MATCHING(load_config({"/nonexistent/rcc.toml"}), ConfigError,
                            R"(cannot read config file /nonexistent/rcc\.toml)");
}

TEST_F(RccConfigTest, PrintedConfigReadsBackToTheSameValues) {
  apply_override(dut, "control.crab.ki_cmps_per_lbf=0.07");
  apply_override(dut, "formation.leader=srr2k");
  SimRunConfig copy;
  apply_toml(copy, to_toml(dut), "printed");
  EXPECT_EQ(rcc::testing::collect_fields(copy), rcc::testing::collect_fields(dut));
}

}  // namespace
}  // namespace rcc::config

namespace rcc::config {
namespace {

TEST(RccConfigToTomlTest, StringsWithQuotesAndBackslashesReadBackAsThemselves) {
  SimRunConfig config;
  config.executive.key_file = "/tmp/a \"quoted\" dir\\rcc.key\t";
  const std::string text = to_toml(config);
  EXPECT_NE(text.find(R"(executive.key_file = "/tmp/a \"quoted\" dir\\rcc.key\u0009")"), std::string::npos);
  SimRunConfig back;
  apply_toml(back, text, "to_toml");
  EXPECT_EQ(back.executive.key_file, config.executive.key_file);
}

}  // namespace
}  // namespace rcc::config

namespace rcc::config {
namespace {

TEST(RccConfigLinkTest, SilenceTimeoutMustExceedLatencyPlusATick) {
  EXPECT_NO_THROW(load_config({}, {"link.silence_timeout_s=0.2"}));
  try {
    load_config({}, {"link.latency_s=0.5", "link.silence_timeout_s=0.5"});
    FAIL() << "accepted a silence timeout below the latency";
  } catch (const core::ConfigError& error) {
    EXPECT_NE(std::string(error.what()).find("link.silence_timeout_s = 0.5 s is not above"), std::string::npos)
        << error.what();
  }
}

}  // namespace
}  // namespace rcc::config
