// Projection and distortion (see camera_model.h).
#include "rcc/vision/camera_model.h"

#include <cmath>

namespace rcc::vision {

Eigen::Vector2d distort(const core::StereoCameraConfig& camera, const Eigen::Vector2d& xy) {
  const double r2 = xy.squaredNorm();
  return xy * (1.0 + camera.k1 * r2 + camera.k2 * r2 * r2);
}

Eigen::Vector2d undistort(const core::StereoCameraConfig& camera, const Eigen::Vector2d& xy_d) {
  const double rd = xy_d.norm();
  if (rd < 1.0e-15) return xy_d;
  // Solve r (1 + k1 r^2 + k2 r^4) = rd for r; monotonic over the image (StereoCameraConfig::validate).
  double r = rd;
  for (int i = 0; i < 8; ++i) {
    const double r2 = r * r;
    const double f = r * (1.0 + camera.k1 * r2 + camera.k2 * r2 * r2) - rd;
    const double df = 1.0 + 3.0 * camera.k1 * r2 + 5.0 * camera.k2 * r2 * r2;
    const double step = f / df;
    r -= step;
    if (std::abs(step) < 1.0e-15) break;
  }
  return xy_d * (r / rd);
}

bool project(const core::StereoCameraConfig& camera, const Eigen::Vector3d& point_cam,
             Eigen::Vector2d* uv, double near_m) {
  if (!(point_cam.z() > near_m)) return false;
  const Eigen::Vector2d xd = distort(camera, point_cam.head<2>() / point_cam.z());
  *uv = Eigen::Vector2d(camera.fx_px * xd.x() + camera.cx_px, camera.fy_px * xd.y() + camera.cy_px);
  return true;
}

Eigen::Vector2d pixel_to_normalised(const core::StereoCameraConfig& camera,
                                    const Eigen::Vector2d& uv) {
  const Eigen::Vector2d xd((uv.x() - camera.cx_px) / camera.fx_px,
                           (uv.y() - camera.cy_px) / camera.fy_px);
  return undistort(camera, xd);
}

}  // namespace rcc::vision
