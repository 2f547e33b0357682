// Synthetic stereo pair of the fiducials (the vision.render keys: docs/config.md).
//
// For each camera of the rig at world_from_chassis · chassis_from_camera(side):
//   - the front faces of the beams (diffuse, face_level above background), far to near;
//   - each fiducial disc that is in front of the camera, within max_range_m, facing the camera
//     within max_obliqueness_rad, inside the field of view and not occluded by a beam: its exact
//     shape (the disc's outline traced through the pinhole + radial distortion, so an ellipse
//     under obliquity), anti-aliased by supersampling the pixels on its edge, with brightness
//     disc_level_at_1m · (1 m / d)^falloff_exponent · cos(obliqueness);
//   - clutter: the scene's spots, clutter_world_spots random 3-D spots (both cameras) and
//     clutter_image_spots random spots per image (one camera only);
//   - Gaussian blur of blur_sigma_px on the discs and spots, then sensor noise
//     n ~ N(0, noise_sigma^2 + shot_noise_gain · signal), quantised to 8 bits with saturation.
// Noise comes from noise_frames unit-Gaussian frames (drawn once per process from a fixed seed,
// shared read-only) read at a seeded random frame and offset per image (SIM_NOTES: fresh noise
// per image costs ~12 ms, this ~1 ms).
//
// Deterministic: the n-th render() of a renderer built with a given seed gives the same images.
// Not RT safe (allocates); used on the observation path, on request.
#pragma once

#include <cstdint>
#include <random>
#include <vector>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "rcc/core/stereo_camera.h"
#include "rcc/vision/scene.h"
#include "rcc/core/vision_config.h"

namespace rcc::vision {

struct StereoImages {
  cv::Mat left;   // CV_8UC1, height_px x width_px
  cv::Mat right;
};

/// What the fiducials look like: the discs of the model, or (benchmark reference) ArUco markers
/// of side aruco_side_m centred on the disc positions, in a white quiet zone.
enum class FiducialStyle { kDiscs, kAruco };

class StereoRenderer {
 public:
  /// Throws core::ConfigError for an invalid camera or render config.
  StereoRenderer(core::StereoCameraConfig camera, core::RenderConfig config, std::uint64_t seed);

  StereoImages render(const Eigen::Isometry3d& world_from_chassis, const Scene& scene);

  /// The same scene with ArUco (DICT_4X4_50) markers in place of the discs; marker id
  /// = 6 · beam index + 3 · end + i (mod 50).
  StereoImages render_aruco(const Eigen::Isometry3d& world_from_chassis, const Scene& scene,
                            double aruco_side_m = 0.03);

  const core::StereoCameraConfig& camera() const { return camera_; }
  const core::RenderConfig& config() const { return config_; }
  std::uint64_t frames_rendered() const { return frame_; }

 private:
  StereoImages render_pair(const Eigen::Isometry3d& world_from_chassis, const Scene& scene,
                           FiducialStyle style, double aruco_side_m);

  core::StereoCameraConfig camera_;
  core::RenderConfig config_;
  std::uint64_t seed_;
  std::uint64_t frame_ = 0;
  std::vector<cv::Mat> noise_;  // CV_32F, (height + 2 pad) x (width + 2 pad), shared, read-only
  std::vector<cv::Mat> aruco_bits_;  // 8x8 cells (marker + 1-cell white quiet zone), 0/1
  cv::Mat undistort_lut_;  // CV_64FC2: pixel centre -> normalised ideal coordinates (exact)
};

}  // namespace rcc::vision
