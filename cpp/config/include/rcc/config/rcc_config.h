// The one configuration object of RCC, built from TOML and validated once at start-up.
//
// Layering: defaults are the member defaults of the plain structs (the paper's values; the files
// in config/ restate them, with units and reasons, and a test keeps the two equal); each
// --config FILE overrides the keys it names; each --set key=value overrides one key. Unknown keys, wrong types and out-of-range or
// non-finite values throw core::ConfigError naming the key, the value and the accepted range,
// and nothing is applied.
#pragma once

#include <string>
#include <vector>

#include "rcc/core/control_config.h"
#include "rcc/core/fault_schedule.h"
#include "rcc/core/stereo_camera.h"
#include "rcc/core/supervisor_config.h"
#include "rcc/core/team_config.h"
#include "rcc/sim/world_config.h"
#include "rcc/core/vision_config.h"

namespace rcc::config {

struct RccConfig {
  core::ControlConfig control;      // [control]
  core::SafetyConfig safety;        // [safety]
  core::TimingConfig timing;        // [timing]
  core::FormationConfig formation;  // [formation]
  core::ExecutiveConfig executive;  // [executive]
  core::LinkConfig link;            // [link]
  core::MotionConfig motion;        // [motion]
  sim::WorldConfig world;           // [world]
  core::CamerasConfig cameras;      // [cameras.srr], [cameras.srr2k]
  core::VisionConfig vision;        // [vision]
  core::AlignmentConfig alignment;  // [alignment] (the supervisor's; the executive ignores it)
  core::MissionConfig mission;      // [mission] (the supervisor's)
  core::FaultsConfig faults;        // [faults.<name>] (simulation only; config/faults.toml)

  template <class V>
  void visit(V& v) {
    v.section("control", control);
    v.section("safety", safety);
    v.section("timing", timing);
    v.section("formation", formation);
    v.section("executive", executive);
    v.section("link", link);
    v.section("motion", motion);
    v.section("world", world);
    v.section("cameras", cameras);
    v.section("vision", vision);
    v.section("alignment", alignment);
    v.section("mission", mission);
    v.section("faults", faults);
  }

  /// Ranges of every field, then the cross-field rules (physics step divides the F/T period).
  void validate() const;
};

/// Applies the TOML document `toml_text` (from `source`, used in messages) on top of `config`.
/// Throws core::ConfigError; `config` is unchanged on error.
void apply_toml(RccConfig& config, const std::string& toml_text, const std::string& source);

/// Applies one "dotted.key=value" override (value in TOML syntax: 0.5, true, "srr").
void apply_override(RccConfig& config, const std::string& assignment);

/// Defaults, then each TOML file in `paths` in order (config/ holds one file per concern:
/// rcc.toml, team.toml, world.toml, vision.toml, supervisor.toml), then the overrides; validated once at the end.
RccConfig load_config(const std::vector<std::string>& paths,
                      const std::vector<std::string>& overrides = {});

/// Every field as "dotted.key = value" lines, in declaration order (for --print-config and tests).
std::string to_toml(const RccConfig& config);

}  // namespace rcc::config
