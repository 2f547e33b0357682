// What the camera can see: beams (each with the three fiducial discs per end of its
// core::BeamGeometry) and clutter (bright spots that are not fiducials). Poses come from the
// world's truth (core::PlantTruth: beam frame to world, chassis to world); the renderer applies
// the camera mount.
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Geometry>

#include "rcc/core/beam_geometry.h"
#include "rcc/core/plant.h"

namespace rcc::vision {

struct BeamInstance {
  Eigen::Isometry3d world_from_beam = Eigen::Isometry3d::Identity();
  core::BeamGeometry geometry;
  /// Bit 3*e + i hides fiducial i (0..2, by inset) of end e (0 = left, +y; 1 = right): a disc
  /// that has fallen off or is covered (tests).
  std::uint32_t hidden_fiducials = 0;
};

/// A bright round spot (a glint on a rock, a reflective fastener): drawn as a disc of this radius
/// facing the camera, brightness falling with distance like the fiducials'.
struct ClutterSpot {
  Eigen::Vector3d world_position_m = Eigen::Vector3d::Zero();
  double radius_m = 0.01;
  double relative_level = 1.0;  // brightness relative to a fiducial disc at the same distance
};

struct Scene {
  std::vector<BeamInstance> beams;
  std::vector<ClutterSpot> clutter;
};

/// Fiducial (end, i) centre and outward normal of a beam, in the world frame.
inline Eigen::Vector3d fiducial_world(const BeamInstance& beam, bool left_end, int i) {
  return beam.world_from_beam * beam.geometry.fiducial_position(left_end, i);
}
inline Eigen::Vector3d face_normal_world(const BeamInstance& beam) {
  return beam.world_from_beam.linear() * Eigen::Vector3d(-1.0, 0.0, 0.0);
}

/// A plant pose (body to world) as an isometry.
inline Eigen::Isometry3d to_isometry(const core::Pose3& pose) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = pose.orientation.normalized().toRotationMatrix();
  t.translation() = pose.position_m;
  return t;
}

/// The scene of the world's beams (core::Plant::beams(): structure, storage and carried beams —
/// the carried ones are seen too, and the model fit ignores them by height).
inline Scene scene_from_beams(const std::vector<core::BeamState>& beams,
                              const core::BeamGeometry& geometry) {
  Scene scene;
  for (const core::BeamState& b : beams) {
    BeamInstance instance;
    instance.world_from_beam = to_isometry(b.pose);
    instance.geometry = geometry;
    scene.beams.push_back(instance);
  }
  return scene;
}

}  // namespace rcc::vision
