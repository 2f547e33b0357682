// Stereo observation on request (§3.1, §3.2.1): the executive's side of the vision.
//
// For one rover: build the scene from the plant's beams (structure, storage and the carried one,
// which the model fit tells apart by height) with the believed beam model (believed_geometry.h:
// the plant reports the beams' poses, not their shape), render the rover's stereo pair from its
// true chassis pose through its camera as the plant builds it (PlantSetup::make_renderer; on a
// real rover, grab it), detect and fit the
// three-fiducial model of the rover's own end of the structure beam (SRR the left, SRR2K the
// right), and repeat up to `attempts` times until an observation is valid (vision.max_attempts
// when the command says 0). Invalid means "not visible", with its reason — never a wrong pose.
// Optionally the annotated images of the last attempt, PNG-encoded. The fit reads the images
// through the configured (believed) camera and its calib_* only: the renderer's camera is the
// plant's, never seen here.
//
// Not RT safe (renders, allocates): runs on the control thread between motions, with the world
// frozen. Deterministic: the renderers' noise comes from the world's seed.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include "rcc/config/rcc_config.h"
#include "rcc/core/beam_geometry.h"
#include "rcc/core/fault_schedule.h"
#include "rcc/core/plant.h"
#include "rcc/executive/plant_factory.h"
#include "rcc/vision/observation.h"

namespace rcc::vision {
class StereoRenderer;
class StereoObserver;
}  // namespace rcc::vision

namespace rcc::executive {

struct EncodedImage {
  int width = 0;
  int height = 0;
  int downscale = 1;
  std::vector<unsigned char> png;
};

struct RoverObservation {
  core::RoverId rover = core::RoverId::kSrr;
  vision::ObserveTarget target = vision::ObserveTarget::kStructure;
  double time_s = 0.0;
  vision::Observation observation;
  bool has_images = false;
  EncodedImage left;
  EncodedImage right;
};

class ObservationService {
 public:
  /// `beam`: the beam model the scene is built from and the fit looks for (the believed
  /// geometry's); the renderers' noise starts from `world_seed` (reseed). Throws
  /// core::ConfigError for an invalid camera or vision configuration.
  /// `make_renderer`: the plant's images (plant_factory.h); empty: the configured cameras render.
  ObservationService(const config::RccConfig& config, const core::BeamGeometry& beam,
                     std::uint64_t world_seed, RendererFactory make_renderer = {});
  ~ObservationService();

  /// Restarts both renderers' noise streams from `world_seed` (a rebuilt world): the images after
  /// a reset depend on its seed alone, never on how many were rendered before.
  void reseed(std::uint64_t world_seed);

  /// `image_downscale`: 0 = no images, else the integer downscale factor of the annotated pair.
  /// `target`: the structure's top course, or the nearest stored beam. `faults`: injected vision
  /// faults at the world's time (fault_schedule.h): vision_glare draws a saturated disc over both
  /// images; camera_yaw / camera_baseline render through a camera mounted off its calibration
  /// (the observer keeps the calibrated model), a renderer of its own seeded from the world's.
  RoverObservation observe(core::Plant& plant, core::RoverId rover, int attempts,
                           int image_downscale,
                           vision::ObserveTarget target = vision::ObserveTarget::kStructure,
                           const core::FaultSchedule* faults = nullptr);

 private:
  std::unique_ptr<vision::StereoRenderer> renderer(core::RoverId rover,
                                                   const core::StereoCameraConfig& believed,
                                                   std::uint64_t noise_seed) const;

  config::RccConfig config_;
  core::BeamGeometry beam_;
  std::uint64_t world_seed_ = 0;
  RendererFactory make_renderer_;
  std::array<std::unique_ptr<vision::StereoRenderer>, core::kRoverCount> renderers_;
  std::array<std::unique_ptr<vision::StereoObserver>, core::kRoverCount> observers_;
};

}  // namespace rcc::executive
