// The observation pipeline the executive calls on an observe command (one renderer and one
// observer per rover, built once at start-up; the renderer's seed from the run's seed):
//
//   StereoRenderer renderer(config.cameras.of("srr"), config.vision.render, seed);
//   StereoObserver observer(config.cameras.of("srr"), config.vision, beam_geometry);
//   const Scene scene = scene_from_beams(plant.beams(), beam_geometry);
//   StereoImages pair = renderer.render(to_isometry(plant.chassis_pose(rover)), scene);
//   Observation o = observer.observe(pair.left, pair.right, EndSelection::kLeft);  // own side
//   // o -> fiducial_observation_t field for field (utime, rover, session_id, seq: the executive's)
//
// or, with the configured repeats (§3.2.1 "repeating observations as necessary"):
//
//   Observation o = observe_repeated(observer, [&] { return render_now(); }, EndSelection::kLeft,
//                                    config.vision.max_attempts);
//
// Not RT safe (allocates); a few milliseconds per pair (bench: rcc bench vision).
#pragma once

#include <functional>

#include <opencv2/core.hpp>

#include "rcc/core/beam_geometry.h"
#include "rcc/core/stereo_camera.h"
#include "rcc/vision/detector.h"
#include "rcc/vision/model_fit.h"
#include "rcc/vision/observation.h"
#include "rcc/vision/renderer.h"
#include "rcc/core/vision_config.h"

namespace rcc::vision {

class StereoObserver {
 public:
  /// Throws core::ConfigError for an invalid camera, vision config or beam model.
  StereoObserver(core::StereoCameraConfig camera, core::VisionConfig config,
                 core::BeamGeometry geometry = {});

  Detection detect(const cv::Mat& left, const cv::Mat& right) const {
    return detector_.detect(left, right);
  }
  Observation estimate(const Detection& detection, EndSelection end = EndSelection::kNearest,
                       ObserveTarget target = ObserveTarget::kStructure) const;
  Observation observe(const cv::Mat& left, const cv::Mat& right,
                      EndSelection end = EndSelection::kNearest,
                      ObserveTarget target = ObserveTarget::kStructure) const {
    return estimate(detect(left, right), end, target);
  }

  const core::StereoCameraConfig& camera() const { return detector_.camera(); }
  const core::VisionConfig& config() const { return config_; }

 private:
  core::VisionConfig config_;
  StereoDetector detector_;
  ModelFitter fitter_;
};

/// Captures and observes until an observation is valid or max_attempts pairs were tried; the
/// result's `attempts` counts them. capture() may throw; the exception propagates.
Observation observe_repeated(const StereoObserver& observer,
                             const std::function<StereoImages()>& capture, EndSelection end,
                             int max_attempts, ObserveTarget target = ObserveTarget::kStructure);

}  // namespace rcc::vision
