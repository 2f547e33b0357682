// Geometry of one beam: the single model shared by the simulated world (bodies, grasp joints,
// cones) and the vision (fiducial model to render and to fit).
//
// Beam frame: origin at the beam's centre, y along the beam (toward its "left" end, +y), x
// normal to the faces (the fiducial face is the one at x = -width/2), z up. The rovers carry a beam side by side, so the beam's y axis is the rovers' lateral axis.
//
// Fiducials: three discs on each end, on the front face (x = -width/2, facing -x, toward the
// rovers when the beam sits in the structure), collinear along the beam at unequal spacings so
// that the model is not symmetric and a mismatched or missing disc is detectable. Positions are
// given for the left end as distances inward from the end; the right end mirrors them.
#pragma once

#include <array>

#include <Eigen/Core>

#include "rcc/core/params.h"

namespace rcc::core {

struct BeamGeometry {
  double length_m = 2.0;
  double width_m = 0.06;    // along the beam frame's x
  double height_m = 0.06;   // along z
  double mass_kg = 5.0;
  /// Grasp points (the hole the gripper's lower finger passes through) at this distance in from
  /// each end; Delta Y_G of Eq. 3 = length_m - 2 * grasp_inset_m.
  double grasp_inset_m = 0.15;
  /// Fiducial disc centres, distances in from the end, on the front face's mid-height line.
  std::array<double, 3> fiducial_inset_m = {0.03, 0.07, 0.13};
  double fiducial_radius_m = 0.012;
  /// Interlocking cones under each end (and matching holes on top), at this inset from the end.
  double cone_inset_m = 0.30;
  double cone_height_m = 0.02;
  double cone_radius_m = 0.015;
  /// Capture tolerance: a cone seats in its hole when misaligned by less than this (m).
  double capture_tolerance_m = 0.01;

  double grasp_spacing_m() const { return length_m - 2.0 * grasp_inset_m; }

  /// Centre of fiducial i (0..2) of the left (+y, left=true) or right end, in the beam frame.
  Eigen::Vector3d fiducial_position(bool left, int i) const {
    const double y = length_m / 2.0 - fiducial_inset_m[static_cast<std::size_t>(i)];
    return {-width_m / 2.0, left ? y : -y, 0.0};
  }

  template <class V>
  void visit(V& v) {
    v.real("length_m", length_m, {0.5, 10.0}, "m");
    v.real("width_m", width_m, {0.01, 0.5}, "m");
    v.real("height_m", height_m, {0.01, 0.5}, "m");
    v.real("mass_kg", mass_kg, {0.1, 100.0}, "kg");
    v.real("grasp_inset_m", grasp_inset_m, {0.0, 2.0}, "m");
    v.real("fiducial_inset_0_m", fiducial_inset_m[0], {0.0, 1.0}, "m");
    v.real("fiducial_inset_1_m", fiducial_inset_m[1], {0.0, 1.0}, "m");
    v.real("fiducial_inset_2_m", fiducial_inset_m[2], {0.0, 1.0}, "m");
    v.real("fiducial_radius_m", fiducial_radius_m, {0.001, 0.1}, "m");
    v.real("cone_inset_m", cone_inset_m, {0.0, 2.0}, "m");
    v.real("cone_height_m", cone_height_m, {0.001, 0.2}, "m");
    v.real("cone_radius_m", cone_radius_m, {0.001, 0.2}, "m");
    v.real("capture_tolerance_m", capture_tolerance_m, {0.0, 0.1}, "m");
  }
};

}  // namespace rcc::core
