// RCC's configuration: what the software reads (the executive, the supervisor), built from TOML
// and validated once at start-up. A simulated run adds the world it runs in ([world]) in a layer
// above (rcc/apps/sim_run_config.h); this struct knows nothing of it.
//
// Layering: defaults are the member defaults of the plain structs (the paper's values; the files
// in config/ restate them, with units and reasons, and a test keeps the two equal); each
// --config FILE overrides the keys it names; each --set key=value overrides one key
// (rcc/config/toml_document.h). Unknown keys, wrong types and out-of-range or non-finite values
// throw core::ConfigError naming the key, the value and the accepted range, and nothing is
// applied.
//
// Listing order (to_toml, --print-config, --print-schema; the supervisor hashes the listing):
// control, safety, timing, formation, executive, link, motion, [a document's sections after
// motion: a simulated run's world], cameras, vision, alignment, mission, faults.
#pragma once

#include "rcc/core/control_config.h"
#include "rcc/core/fault_schedule.h"
#include "rcc/core/stereo_camera.h"
#include "rcc/core/supervisor_config.h"
#include "rcc/core/team_config.h"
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
  core::CamerasConfig cameras;      // [cameras.srr], [cameras.srr2k]
  core::VisionConfig vision;        // [vision]
  core::AlignmentConfig alignment;  // [alignment] (the supervisor's; the executive ignores it)
  core::MissionConfig mission;      // [mission] (the supervisor's)
  core::FaultsConfig faults;        // [faults.<name>] (simulation only; config/faults.toml)

  template <class V>
  void visit(V& v) {
    visit(v, [](V&) {});
  }

  /// Every section in the listing's order; `after_motion(v)` visits the sections a document
  /// built on this one adds after [motion] (a simulated run's [world]).
  template <class V, class AfterMotion>
  void visit(V& v, AfterMotion&& after_motion) {
    v.section("control", control);
    v.section("safety", safety);
    v.section("timing", timing);
    v.section("formation", formation);
    v.section("executive", executive);
    v.section("link", link);
    v.section("motion", motion);
    after_motion(v);
    v.section("cameras", cameras);
    v.section("vision", vision);
    v.section("alignment", alignment);
    v.section("mission", mission);
    v.section("faults", faults);
  }

  /// Ranges of every field, then validate_rules().
  void validate() const;

  /// The cross-field rules: the physics step divides the F/T period, the lockstep lead stays
  /// within the watchdog, the link's silence timeout leaves room for a tick, its latency and the
  /// rovers' clock offset.
  void validate_rules() const;
};

}  // namespace rcc::config
