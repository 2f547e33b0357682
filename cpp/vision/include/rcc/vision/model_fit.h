// The model of three fiducials per beam end, and the decision "valid pose or not visible"
// (§3.2.1: "Vision errors are minimized by validating observations against the model of
// fiducials on the beam").
//
// Model (core::BeamGeometry): on the front face's mid-height line, discs at beam-frame
// s = ±(L/2 - inset_i), i = 0..2, with unequal gaps g01 = inset_1 - inset_0, g12 = inset_2 -
// inset_1, so the outer disc and hence the end (left: outer disc at larger rover y) are known
// from the gaps alone.
//
// Search: every triple (a, b, c) of stereo matches using three different left and three different
// right candidates with |P_c - P_a| ≈ g01 + g12, |P_b - P_a| ≈ g01, |P_c - P_b| ≈ g12 (within
// gap_tolerance_m · k(Z)). Fit: least squares  P_i ≈ origin + s_i · u_raw;  scale = |u_raw|,
// direction = u_raw / scale, residual = RMS distance to the line. Accepted if
//   |scale - 1| <= scale_tolerance · k(Z)      (a wrong baseline or focal length shows here)
//   residual <= residual_max_m · k(Z)
//   |direction.z| <= sin(max_tilt_rad)          (the structure's beams are level)
//   disc radius from blob size within radius_tolerance of the model (clutter of another size),
//   and the three radii within size_consistency of each other (a disc merged with a glint),
//   and no disc's plateau much less even than its neighbours' (plateau_consistency)
// with k(Z) = clamp((Z / 1 m)^2, 1, max_tolerance_scale). Two accepted groups that share a
// candidate are the same group if their grasp points agree within ambiguity_m (the better fit
// is kept), otherwise both are dropped as ambiguous. A left and a right end of one beam that fit
// one line together are joined (heading from the 1.8 m span instead of 0.1 m).
// Selection (ObserveTarget::kStructure): groups above ignore_above_z_m are not the structure (the
// carried beam); of the rest, the top course (highest z, within half a beam height); of its ends,
// the requested one. (ObserveTarget::kStorage: of every group of the requested end, the one
// nearest in range; the hidden-top check below does not apply.)
// Hidden top: if a blob that belongs to no fitted group lies in the left image where the
// fiducials of a course one beam height above the selected one would be (±0.2 m along the beam),
// the top of the structure may be hidden (a glint in front of it): "not visible" rather than
// a pose of the course below.
#pragma once

#include <array>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "rcc/core/beam_geometry.h"
#include "rcc/core/stereo_camera.h"
#include "rcc/vision/detector.h"
#include "rcc/vision/observation.h"
#include "rcc/core/vision_config.h"

namespace rcc::vision {

struct GroupFit {
  bool left_end = false;
  std::array<int, 3> matches{};  // indices into Detection::matches, by inset (outer first)
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();     // line point at s = 0 (beam centre)
  Eigen::Vector3d direction = Eigen::Vector3d::UnitY(); // beam +y, unit
  double residual_m = 0.0;
  double scale = 1.0;
  double depth_m = 0.0;
  double consistency = 0.0;  // sum of the look-alike scores (size, plateau, area)
  Eigen::Vector3d grasp_point_m = Eigen::Vector3d::Zero();
  int partner = -1;  // index of the other end's group of the same beam, if joined
};

class ModelFitter {
 public:
  /// Throws core::ConfigError for an invalid model config or a symmetric fiducial layout.
  ModelFitter(core::BeamGeometry geometry, core::ModelConfig config, core::StereoCameraConfig camera);

  /// Every accepted group (after the ambiguity rule). On none, *why and *code say why.
  std::vector<GroupFit> fit_groups(const Detection& detection, std::string* why,
                                   ReasonCode* code) const;

  /// The observation of the selected end (see the header comment), or "not visible".
  Observation estimate(const Detection& detection, EndSelection end,
                       ObserveTarget target = ObserveTarget::kStructure) const;

  const core::BeamGeometry& geometry() const { return geometry_; }

 private:
  double tolerance_scale(double depth_m) const;

  core::BeamGeometry geometry_;
  core::ModelConfig config_;
  core::StereoCameraConfig camera_;
  std::array<int, 3> order_{};  // fiducial indices sorted by inset
  std::array<double, 3> inset_{};  // sorted insets
};

}  // namespace rcc::vision
