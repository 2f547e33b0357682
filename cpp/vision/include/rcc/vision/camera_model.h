// Pinhole projection with radial distortion for one camera of a core::StereoCameraConfig
// (the model is written in rcc/core/stereo_camera.h):
//   x_d = x (1 + k1 r^2 + k2 r^4),  u = fx x_d + cx,  v = fy y_d + cy,  (x, y) = (X/Z, Y/Z).
// Eigen only. The renderer uses these functions; the detector uses OpenCV's own undistortion, so
// that the two are checked against each other (camera_model_test.cc) rather than sharing a bug.
#pragma once

#include <Eigen/Core>

#include "rcc/core/stereo_camera.h"

namespace rcc::vision {

/// Normalised ideal (x, y) -> normalised distorted.
Eigen::Vector2d distort(const core::StereoCameraConfig& camera, const Eigen::Vector2d& xy);

/// Normalised distorted -> normalised ideal (Newton on the radial polynomial; exact to ~1e-14).
Eigen::Vector2d undistort(const core::StereoCameraConfig& camera, const Eigen::Vector2d& xy_d);

/// Camera-frame point -> pixel (u, v). Returns false (and leaves uv alone) if the point is not
/// in front of the camera (Z <= near_m).
bool project(const core::StereoCameraConfig& camera, const Eigen::Vector3d& point_cam,
             Eigen::Vector2d* uv, double near_m = 1.0e-3);

/// Pixel (u, v) -> normalised ideal image coordinates (the ray is (x, y, 1) in the camera frame).
Eigen::Vector2d pixel_to_normalised(const core::StereoCameraConfig& camera,
                                    const Eigen::Vector2d& uv);

}  // namespace rcc::vision
