// Fiducial candidates in each image and their left-right matches (the vision.detect keys: docs/config.md).
//
// Per image (measured against SimpleBlobDetector in SIM_NOTES: threshold + findContours +
// moments is ~3x faster and as exact):
//   1. background b = median and noise sigma = 1.4826 · MAD of a 1-in-16 pixel sample; the image
//      is bad if nearly black (median < min_background_level), washed out (median >
//      max_background_level) or saturated (more than max_saturated_fraction of the sample
//      >= saturation_level);
//   2. binary threshold at b + max(min_contrast_levels, threshold_sigmas · sigma), external
//      contours;
//   3. per contour: local background = median of the ring just outside its box; centroid from
//      intensity-weighted moments with w = max(I - b_local - weight_floor_sigmas · sigma, 0) over
//      the contour dilated by a halo (the blurred rim below the threshold), second moments for the
//      axes; blobs touching the border margin are kept but flagged (their centroid is cut);
//      a blob whose plateau (pixels above half its peak) is unevenly bright — p95 - p25 beyond
//      max_plateau_spread · p95 and plateau_spread_sigmas · sigma — is not a clean disc (a glint
//      overlaps it) and is not matched.
// Matching (the pair is parallel by construction, so rectification = undistortion):
//   centroids are undistorted with OpenCV (cv::undistortPoints, iterated to 1e-12); a left and a
//   right candidate match if their normalised rows agree within epipolar_tolerance_px / fy, the
//   disparity puts the point between min_range_m and max_range_m and their areas agree within
//   max_area_ratio. Every such pair is kept: the three discs of one end sit on one epipolar line,
//   so the choice between them is left to the model fit (model_fit.h).
// Triangulation: Z = B / (x_l - x_r), X = x_l Z, Y = (y_l + y_r) / 2 · Z in the left camera,
// then to the rover frame through the mount and the camera-to-arm correction.
//
// Not RT safe (allocates); runs on the observation path.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "rcc/core/stereo_camera.h"
#include "rcc/vision/observation.h"
#include "rcc/core/vision_config.h"

namespace rcc::vision {

struct ImageStats {
  double background = 0.0;   // median grey level
  double noise_sigma = 0.0;  // robust, grey levels
  double saturated_fraction = 0.0;
  double max_level = 0.0;
  double threshold = 0.0;    // the binary threshold used
};

struct Candidate {
  double u_px = 0.0;  // intensity-weighted centroid, distorted image
  double v_px = 0.0;
  double x_n = 0.0;   // undistorted normalised image coordinates
  double y_n = 0.0;
  double area_px = 0.0;      // pixels above the threshold
  double major_px = 0.0;     // semi-axes of the moment ellipse (2 sqrt(eigenvalue))
  double minor_px = 0.0;
  double peak = 0.0;         // brightest pixel above local background
  double background = 0.0;   // local background
  bool touches_border = false;
  double plateau_spread = 0.0;  // p95 - p25 of the interior (2 px in from the outline)
  bool saturated = false;       // its brightest pixel reaches saturation_level
  bool shape_ok = true;      // axis ratio, fill and an even plateau plausible for a disc
};

struct StereoMatch {
  int left = -1;   // index into Detection::left
  int right = -1;  // index into Detection::right
  double depth_m = 0.0;         // Z in the left camera
  Eigen::Vector3d point_m;      // rover (arm-corrected) frame
};

struct Detection {
  std::vector<Candidate> left;
  std::vector<Candidate> right;
  ImageStats left_stats;
  ImageStats right_stats;
  std::vector<StereoMatch> matches;
  ReasonCode problem = ReasonCode::kNone;  // kBadImage when an image is unusable
  std::string problem_text;
};

/// Statistics and candidates of one image (CV_8UC1). Sets stats->... and returns the candidates;
/// `bad` (if not empty on return) says why the image is unusable.
std::vector<Candidate> find_candidates(const cv::Mat& image, const core::DetectConfig& config,
                                       ImageStats* stats, std::string* bad);

class StereoDetector {
 public:
  /// Throws core::ConfigError for an invalid camera or detection config.
  StereoDetector(core::StereoCameraConfig camera, core::DetectConfig config);

  /// Candidates in both images, undistorted, matched and triangulated. Throws
  /// std::invalid_argument if an image is not CV_8UC1 of the camera's size.
  Detection detect(const cv::Mat& left, const cv::Mat& right) const;

  const core::StereoCameraConfig& camera() const { return camera_; }

 private:
  void undistort(std::vector<Candidate>* candidates) const;

  core::StereoCameraConfig camera_;
  core::DetectConfig config_;
  cv::Mat camera_matrix_;
  cv::Mat distortion_;
  Eigen::Isometry3d rover_from_left_;  // calibration · chassis_from_camera(left)
};

}  // namespace rcc::vision
