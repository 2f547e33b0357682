// A rover's forward-facing stereo pair (§3.1): intrinsics, radial distortion, baseline, where the
// rig sits on the chassis, and the camera-to-arm calibration offsets (§3.2.1: "the vision is
// calibrated relative to the arm to offset any kinematic errors in the arm control").
//
// Pure data plus the frame algebra (Eigen only; no OpenCV here, docs/design.md §2).
//
// Frames
//   chassis  the rover frame of the plant (rcc/core/plant.h): origin at the chassis centre,
//            x forward, y left, z up.
//   rig      origin midway between the two optical centres, x along the optical axes, y left,
//            z up. chassis_from_rig = Trans(mount_x, mount_y, mount_z) · Rz(yaw) · Ry(pitch) ·
//            Rx(roll); pitch_rad > 0 tilts the cameras down (a right-handed turn about +y takes
//            +x toward -z).
//   camera   OpenCV optical frame of one camera: z along the optical axis, x right, y down.
//            The left camera sits at rig y = +baseline/2, the right one at -baseline/2; the two
//            optical axes are parallel (a rectified pair by construction).
//   pixel    (u, v), origin at the centre of the top-left pixel, u right, v down:
//            x_d = x (1 + k1 r^2 + k2 r^4), r^2 = x^2 + y^2 for normalised x = X/Z, y = Y/Z;
//            u = fx x_d + cx, v = fy y_d + cy (OpenCV's model with k3 = p1 = p2 = 0).
//
// Calibration offsets: the estimator reports points as  p_arm = C · chassis_from_camera · p_cam,
// where C = Trans(calib_x, calib_y, calib_z) · Rz(calib_yaw) · Ry(calib_pitch) · Rx(calib_roll) is
// the correction `rcc calibrate` estimates from views of a beam end held in the arm
// (rcc_supervisor/calibration/camera_arm.py).
// The renderer (the simulated "as built" camera) ignores C: it renders from the mount alone.
#pragma once

#include <algorithm>
#include <cmath>
#include <string>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "rcc/core/params.h"

namespace rcc::core {

enum class StereoSide : int { kLeft = 0, kRight = 1 };

struct StereoCameraConfig {
  int width_px = 1024;
  int height_px = 768;
  int bit_depth = 8;  // grey levels 0..255
  double fx_px = 760.0;  // 68° horizontal, 54° vertical field of view at 1024×768
  double fy_px = 760.0;
  double cx_px = 511.5;
  double cy_px = 383.5;
  double k1 = -0.06;  // radial distortion (barrel), OpenCV convention
  double k2 = 0.01;
  double baseline_m = 0.20;
  // Rig pose in the chassis frame.
  double mount_x_m = 0.15;
  double mount_y_m = 0.0;
  double mount_z_m = 0.45;
  double mount_roll_rad = 0.0;
  double mount_pitch_rad = 0.5760;  // 33° down: sees a beam on the ground from 0.5 m to beyond 3 m
  double mount_yaw_rad = 0.0;
  // Camera-to-arm calibration offsets (identity by default).
  double calib_x_m = 0.0;
  double calib_y_m = 0.0;
  double calib_z_m = 0.0;
  double calib_roll_rad = 0.0;
  double calib_pitch_rad = 0.0;
  double calib_yaw_rad = 0.0;

  template <class V>
  void visit(V& v) {
    v.integer("width_px", width_px, {16, 8192});
    v.integer("height_px", height_px, {16, 8192});
    v.integer("bit_depth", bit_depth, {8, 8});
    v.real("fx_px", fx_px, {10.0, 1.0e5}, "px");
    v.real("fy_px", fy_px, {10.0, 1.0e5}, "px");
    v.real("cx_px", cx_px, {0.0, 8192.0}, "px");
    v.real("cy_px", cy_px, {0.0, 8192.0}, "px");
    v.real("k1", k1, {-1.0, 1.0});
    v.real("k2", k2, {-1.0, 1.0});
    v.real("baseline_m", baseline_m, {0.01, 2.0}, "m");
    v.real("mount_x_m", mount_x_m, {-3.0, 3.0}, "m");
    v.real("mount_y_m", mount_y_m, {-3.0, 3.0}, "m");
    v.real("mount_z_m", mount_z_m, {-3.0, 3.0}, "m");
    v.real("mount_roll_rad", mount_roll_rad, {-3.2, 3.2}, "rad");
    v.real("mount_pitch_rad", mount_pitch_rad, {-1.5, 1.5}, "rad");
    v.real("mount_yaw_rad", mount_yaw_rad, {-3.2, 3.2}, "rad");
    v.real("calib_x_m", calib_x_m, {-0.5, 0.5}, "m");
    v.real("calib_y_m", calib_y_m, {-0.5, 0.5}, "m");
    v.real("calib_z_m", calib_z_m, {-0.5, 0.5}, "m");
    v.real("calib_roll_rad", calib_roll_rad, {-0.5, 0.5}, "rad");
    v.real("calib_pitch_rad", calib_pitch_rad, {-0.5, 0.5}, "rad");
    v.real("calib_yaw_rad", calib_yaw_rad, {-0.5, 0.5}, "rad");
  }

  /// Field ranges (as every config), then: principal point inside the image, and the distortion
  /// monotonic over the image (r^2 (1 + k1 r^2 + k2 r^4) increasing out to the corners), without
  /// which a pixel would have two rays. Throws ConfigError naming the key.
  void validate(const std::string& prefix = "cameras") const {
    validate_fields(*this, prefix);
    if (cx_px > width_px - 1 || cy_px > height_px - 1) {
      throw ConfigError(prefix + ".cx_px/cy_px = (" + format_value(cx_px) + ", " +
                        format_value(cy_px) + ") lies outside the " + std::to_string(width_px) +
                        "x" + std::to_string(height_px) + " image");
    }
    const double xc = std::max(cx_px, width_px - 1 - cx_px) / fx_px;
    const double yc = std::max(cy_px, height_px - 1 - cy_px) / fy_px;
    const double r2_max = 1.2 * (xc * xc + yc * yc);
    // d/dr [r (1 + k1 r^2 + k2 r^4)] = 1 + 3 k1 r^2 + 5 k2 r^4 must stay positive.
    for (int i = 0; i <= 100; ++i) {
      const double r2 = r2_max * i / 100.0;
      if (1.0 + 3.0 * k1 * r2 + 5.0 * k2 * r2 * r2 <= 0.05) {
        throw ConfigError(prefix + ".k1/k2 = (" + format_value(k1) + ", " + format_value(k2) +
                          "): distortion folds over inside the image (not monotonic)");
      }
    }
  }

  /// Rig pose in the chassis frame.
  Eigen::Isometry3d chassis_from_rig() const {
    Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
    t.translate(Eigen::Vector3d(mount_x_m, mount_y_m, mount_z_m));
    t.rotate(Eigen::AngleAxisd(mount_yaw_rad, Eigen::Vector3d::UnitZ()) *
             Eigen::AngleAxisd(mount_pitch_rad, Eigen::Vector3d::UnitY()) *
             Eigen::AngleAxisd(mount_roll_rad, Eigen::Vector3d::UnitX()));
    return t;
  }

  /// One camera's optical frame in the rig frame.
  Eigen::Isometry3d rig_from_camera(StereoSide side) const {
    Eigen::Matrix3d r;  // columns: camera x (right), y (down), z (forward) in rig axes
    r << 0, 0, 1,
        -1, 0, 0,
        0, -1, 0;
    Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
    t.linear() = r;
    t.translation() = Eigen::Vector3d(0.0, side == StereoSide::kLeft ? baseline_m / 2.0
                                                                     : -baseline_m / 2.0, 0.0);
    return t;
  }

  Eigen::Isometry3d chassis_from_camera(StereoSide side) const {
    return chassis_from_rig() * rig_from_camera(side);
  }

  /// The camera-to-arm correction C (see the header comment).
  Eigen::Isometry3d calibration() const {
    Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
    t.translate(Eigen::Vector3d(calib_x_m, calib_y_m, calib_z_m));
    t.rotate(Eigen::AngleAxisd(calib_yaw_rad, Eigen::Vector3d::UnitZ()) *
             Eigen::AngleAxisd(calib_pitch_rad, Eigen::Vector3d::UnitY()) *
             Eigen::AngleAxisd(calib_roll_rad, Eigen::Vector3d::UnitX()));
    return t;
  }
};

/// SRR: the smaller rover; the rig on a mast 0.45 m above the chassis centre, 0.15 m ahead.
inline StereoCameraConfig srr_camera_defaults() { return StereoCameraConfig{}; }

/// SRR2K: the larger rover; same camera model, rig 5 cm farther forward on its longer chassis
/// (with 35° of tilt or 25 cm forward it loses the beam at 0.5 m or at 3 m: rcc bench vision).
inline StereoCameraConfig srr2k_camera_defaults() {
  StereoCameraConfig c;
  c.mount_x_m = 0.20;
  return c;
}

/// [cameras.srr], [cameras.srr2k]
struct CamerasConfig {
  StereoCameraConfig srr = srr_camera_defaults();
  StereoCameraConfig srr2k = srr2k_camera_defaults();

  template <class V>
  void visit(V& v) {
    v.section("srr", srr);
    v.section("srr2k", srr2k);
  }

  const StereoCameraConfig& of(const std::string& rover) const {
    if (rover == "srr") return srr;
    if (rover == "srr2k") return srr2k;
    throw ConfigError("cameras: unknown rover \"" + rover + "\" (expected srr or srr2k)");
  }
};

}  // namespace rcc::core
