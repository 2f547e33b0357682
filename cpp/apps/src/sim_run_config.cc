// The TOML document of a simulated run (see sim_run_config.h).
#include "rcc/apps/sim_run_config.h"

#include "rcc/config/schema.h"
#include "rcc/config/toml_document.h"

namespace rcc::apps {

void SimRunConfig::validate() const {
  core::validate_fields(*this, "");
  timing.physics_steps_per_ft_sample();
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
