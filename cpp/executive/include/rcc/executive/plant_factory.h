// How the executive gets its plant: it is handed a factory (rcc-executive builds the simulated
// world with it, rcc/apps/simulated_plant.h; a real team would open its rover drivers) and asks
// it for a plant at start and at every world reset (KIND_RESET_WORLD), with the world's seed and,
// when the reset names one, the team's start pose. With it come the few facts of the world the
// executive's own streams need: the seed of the world it starts in (the inter-rover link's loss
// draws, the fault schedule's and the renderers' noise derive from it) and whether both
// grippers hold a beam at start (what it believes its grippers hold until it grips or releases).
// And where its images come from: a renderer per rover (a simulated run renders through each
// rover's cameras as built, which the executive is never told; a real team would grab frames).
//
// Not RT safe: building a plant takes a moment (the control thread does it between jobs).
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>

#include "rcc/core/plant.h"
#include "rcc/core/stereo_camera.h"
#include "rcc/core/vision_config.h"
#include "rcc/executive/believed_geometry.h"

namespace rcc::vision {
class StereoRenderer;
}  // namespace rcc::vision

namespace rcc::executive {

/// Where a rebuilt world places the team: the beam centre (grasp midpoint) and heading, and
/// whether both grippers hold the beam.
struct TeamStart {
  double x_m = 0.0;
  double y_m = 0.0;
  double yaw_rad = 0.0;
  bool grasped = false;
};

/// What the executive asks of a new plant.
struct PlantRequest {
  int64_t seed = 0;                // the world's seed (command_t.world_seed at a reset)
  std::optional<TeamStart> start;  // none: the configured start
};

/// Builds a plant; throws (core::ConfigError, std::exception) when it cannot.
using PlantFactory = std::function<std::unique_ptr<core::Plant>(const PlantRequest&)>;

/// The stereo images of one rover: a renderer of `believed` (the configured camera, with any
/// injected camera fault) as the plant's camera really is, its noise from `noise_seed`. Empty: the
/// believed camera itself renders (an exact world).
using RendererFactory = std::function<std::unique_ptr<vision::StereoRenderer>(
    core::RoverId rover, const core::StereoCameraConfig& believed, const core::RenderConfig& render,
    std::uint64_t noise_seed)>;

/// Everything the executive is told about its plant besides its own configuration.
struct PlantSetup {
  BelievedGeometry geometry;
  uint64_t world_seed = 0;     // of the world it starts in
  bool start_grasped = false;  // both grippers hold a beam in the world it starts in
  PlantFactory make_plant;
  RendererFactory make_renderer;  // empty: render through the believed cameras
};

}  // namespace rcc::executive
