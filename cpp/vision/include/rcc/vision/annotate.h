// Inspection helpers for `rcc observe --png DIR` and the executive's optional image log, plus the
// stock-pipeline reference of the benchmark (OpenCV's ArUco detector).
//
// annotate(): colour copies of the pair with every candidate (yellow circle; red if cut by the
// border or badly shaped), every stereo match (green: the left and right blob joined by their
// index), the fitted model (magenta crosses: the model's discs and grasp point reprojected from
// the fitted line) and the verdict as text.
#pragma once

#include <opencv2/core.hpp>

#include "rcc/core/beam_geometry.h"
#include "rcc/core/stereo_camera.h"
#include "rcc/vision/detector.h"
#include "rcc/vision/observation.h"

namespace rcc::vision {

struct AnnotatedPair {
  cv::Mat left;   // CV_8UC3
  cv::Mat right;
};

AnnotatedPair annotate(const cv::Mat& left, const cv::Mat& right, const Detection& detection,
                       const Observation& observation, const core::StereoCameraConfig& camera,
                       const core::BeamGeometry& geometry);

/// Area-averaged downscale by an integer factor (>= 1) for logging.
cv::Mat downscale(const cv::Mat& image, int factor);

/// Markers found by cv::aruco::detectMarkers (DICT_4X4_50, default parameters) in one image.
int aruco_detect(const cv::Mat& image);

}  // namespace rcc::vision
