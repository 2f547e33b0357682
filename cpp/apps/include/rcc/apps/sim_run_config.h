// The whole TOML document of a simulated run: RCC's configuration (config::RccConfig, what the
// software reads) and the simulated world it runs in ([world], sim::WorldConfig), read, validated
// and listed as one. rcc-executive loads it (--config, --set, --print-config, --print-schema) and
// hands the executive the software's part and the world's plant (simulated_plant.h); the Python
// module binds it as RccConfig (rcc_supervisor._core.load_config).
//
// Listing order: RccConfig's, with [world] after [motion] (control, safety, timing, formation,
// executive, link, motion, world, cameras, vision, alignment, mission, faults); the supervisor
// hashes the listing.
//
// Validation: the ranges of every field, then the cross-field rules in this order: the physics
// step divides the F/T period; RccConfig::validate_rules(). Nothing compares the software's
// belief with the world: control.lateral_force_lever_arm_m (Eq. 5's lever arm as the controller
// believes it) and world.wrist.sensor_to_grasp_m (the wrist as designed, before the build's
// drawn error, [world.errors]) are two statements of one length and may differ.
#pragma once

#include <string>
#include <vector>

#include "rcc/config/rcc_config.h"
#include "rcc/sim/world_config.h"

namespace rcc::apps {

struct SimRunConfig : config::RccConfig {
  sim::WorldConfig world;  // [world]

  template <class V>
  void visit(V& v) {
    config::RccConfig::visit(v, [this](V& after_motion) { after_motion.section("world", world); });
  }

  /// Throws core::ConfigError naming the first field or rule that fails (see above).
  void validate() const;
};

/// rcc/config/toml_document.h for this document.
void apply_toml(SimRunConfig& document, const std::string& toml_text, const std::string& source);
void apply_override(SimRunConfig& document, const std::string& assignment);
SimRunConfig load_config(const std::vector<std::string>& paths,
                         const std::vector<std::string>& overrides = {});
std::string to_toml(const SimRunConfig& document);

/// The document's JSON Schema (rcc/config/schema.h), as `rcc-executive --print-schema` prints it.
std::string json_schema();

}  // namespace rcc::apps
