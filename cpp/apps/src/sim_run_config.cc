// The TOML document of a simulated run (see sim_run_config.h).
#include "rcc/apps/sim_run_config.h"

#include <cmath>

#include "rcc/config/schema.h"
#include "rcc/config/toml_document.h"

namespace rcc::apps {

void SimRunConfig::validate() const {
  core::validate_fields(*this, "");
  timing.physics_steps_per_ft_sample();
  if (std::abs(control.lateral_force_lever_arm_m - world.wrist.sensor_to_grasp_m) > 1e-3) {
    throw core::ConfigError(
        "control.lateral_force_lever_arm_m = " + core::format_value(control.lateral_force_lever_arm_m) +
        " does not match world.wrist.sensor_to_grasp_m = " +
        core::format_value(world.wrist.sensor_to_grasp_m) +
        "; accepted: equal within 0.001 m (the lever arm of T_FY is the sensor-to-grasp distance)");
  }
  validate_rules();
}

void apply_toml(SimRunConfig& document, const std::string& toml_text, const std::string& source) {
  config::apply_toml(document, toml_text, source);
}

void apply_override(SimRunConfig& document, const std::string& assignment) {
  config::apply_override(document, assignment);
}

SimRunConfig load_config(const std::vector<std::string>& paths,
                         const std::vector<std::string>& overrides) {
  return config::load_config<SimRunConfig>(paths, overrides);
}

std::string to_toml(const SimRunConfig& document) { return config::to_toml(document); }

std::string json_schema() {
  return config::json_schema<SimRunConfig>("RCC configuration (rcc-executive --print-schema)");
}

}  // namespace rcc::apps
