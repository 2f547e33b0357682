// Scenes for the vision tests: a stack of structure beams and a rover placed in front of it so
// that the top beam's chosen end's grasp point is at a given range/lateral/heading.
#pragma once

#include <cmath>
#include <regex>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "rcc/vision/observation.h"
#include "rcc/vision/scene.h"

namespace rcc::vision::testing {

inline ::testing::AssertionResult ContainsRegex(const std::string& text, const std::string& pattern) {
  if (std::regex_search(text, std::regex(pattern))) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "\"" << text << "\" does not match /" << pattern << "/";
}

inline constexpr double kChassisHeightM = 0.125;  // chassis centre above the ground (SRR)

/// `courses` beams stacked on the ground along world y, fronts toward -x, alternate courses
/// offset by 8 cm; the top course first.
inline std::vector<BeamInstance> structure(int courses, const core::BeamGeometry& g = {}) {
  std::vector<BeamInstance> beams;
  for (int k = courses - 1; k >= 0; --k) {
    BeamInstance b;
    b.geometry = g;
    b.world_from_beam = Eigen::Isometry3d::Identity();
    b.world_from_beam.translation() = Eigen::Vector3d(0.0, k % 2 == 1 ? 0.08 : 0.0, g.height_m * (k + 0.5));
    beams.push_back(b);
  }
  return beams;
}

/// world_from_chassis with the top beam's end grasp point at (range, lateral) in the rover frame
/// and the beam's heading atan2(u_x, u_y) = heading_rad there (level chassis).
inline Eigen::Isometry3d place_rover(const BeamInstance& top, double range_m, double lateral_m,
                                     double heading_rad, bool left_end = true) {
  const core::BeamGeometry& g = top.geometry;
  const double sign = left_end ? 1.0 : -1.0;
  const Eigen::Vector3d grasp =
      top.world_from_beam * Eigen::Vector3d(-g.width_m / 2.0, sign * (g.length_m / 2.0 - g.grasp_inset_m), 0.0);
  const Eigen::Vector3d y_axis = top.world_from_beam.linear() * Eigen::Vector3d::UnitY();
  const double beam_yaw = std::atan2(y_axis.y(), y_axis.x()) - M_PI / 2.0;
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = Eigen::AngleAxisd(beam_yaw + heading_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  t.translation() = grasp - t.linear() * Eigen::Vector3d(range_m, lateral_m, grasp.z() - kChassisHeightM);
  return t;
}

}  // namespace rcc::vision::testing
