// One rover's observation of the structure: what the alignment needs (Eq. 1-3) and nothing it
// must not trust. Mirrors lcm_types/fiducial_observation_t.lcm (the executive fills utime, rover,
// session_id and seq, and copies the rest field for field).
//
// Frame: the rover frame (chassis: x forward, y left, z up), after the camera-to-arm correction.
// The observed beam's fiducial line is  p(s) = origin + s · direction,  s the beam-frame y of a
// point on the front face's mid-height line (s > 0 toward the beam's left end), direction the
// beam's +y axis in the rover frame (unit).
//   grasp point   G = p(±(L/2 - grasp_inset)) on the front face, for the selected end
//   range_x_m     X = G.x (Eq. 1: D_x = X - X_D)
//   lateral_y_m   Y = G.y (Eq. 1: D_y = Y - M_Y)
//   range_left_m  x of the left fiducial group, range_right_m of the right one, on the fitted line
//   delta_x_t_m   ΔX_T = range_left - range_right
//   delta_y_t_m   ΔY_T: the model's distance between the two groups along the beam. With both
//                 ends in view the groups are the two ends (mean of their three discs); with one
//                 end they are that end's outer and inner disc (0.10 m for the default model).
//   heading_rad   atan2(direction.x, direction.y): the structure's yaw relative to the rover's
//                 y axis, + when the left group is farther (ΔX_T > 0). Exact, where the paper's
//                 Eq. 2 argument atan2(ΔX_T, ΔY_T) = atan(sin(heading)) is first-order (18.9° at
//                 20°); -heading is the turn that squares the rover up.
//   residual_m    RMS distance of the measured points to the fitted model line
// valid == false means "not visible": the pose fields are NaN and reason says why.
#pragma once

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "rcc/core/beam_geometry.h"

namespace rcc::vision {

/// Same values as fiducial_observation_t.REASON_*.
enum class ReasonCode : std::int16_t {
  kNone = 0,
  kNoCandidates = 1,
  kModelMismatch = 2,
  kResidualTooLarge = 3,
  kOutOfView = 4,
  kBadImage = 5,
  kNotAvailable = 6,
};

/// Which end of the structure beam the alignment is about (the rover's own side of the team), or
/// the one whose grasp point is laterally nearest the rover.
enum class EndSelection { kNearest, kLeft, kRight };

/// Which beam an observation is about. Same values as command_t.TARGET_*.
///   kStructure: the top course of the structure (groups above vision.model.ignore_above_z_m are
///               the carried beam and ignored; a course hidden above the fit means "not visible").
///   kStorage:   the nearest stored beam (the range of its grasp point is smallest); used while no
///               beam is carried, so no height band applies and there is no course above to hide.
enum class ObserveTarget : std::int8_t { kStructure = 0, kStorage = 1 };

struct Observation {
  bool valid = false;
  ReasonCode reason_code = ReasonCode::kNotAvailable;
  std::string reason;
  int attempts = 1;
  double range_x_m = kNaN;
  double lateral_y_m = kNaN;
  double range_left_m = kNaN;
  double range_right_m = kNaN;
  double delta_x_t_m = kNaN;
  double delta_y_t_m = kNaN;
  double heading_rad = kNaN;
  double residual_m = kNaN;
  std::vector<Eigen::Vector3d> points_m;  // triangulated fiducial centres, rover frame
  // Beyond the LCM message (for the executive's logs, the annotated images and tests):
  bool left_end = false;     // the selected end is the beam's left (+y) end
  bool both_ends = false;    // both ends of the beam were fitted together
  Eigen::Vector3d grasp_point_m = Eigen::Vector3d::Constant(kNaN);
  Eigen::Vector3d line_origin_m = Eigen::Vector3d::Constant(kNaN);
  Eigen::Vector3d line_direction = Eigen::Vector3d::Constant(kNaN);
  std::vector<int> match_indices;  // into Detection::matches, in the order of points_m
  int n_left_candidates = 0;
  int n_right_candidates = 0;
  int n_matches = 0;
  int n_groups = 0;  // fiducial groups that fit the model (all beams)
  double consistency = kNaN;  // look-alike score of the selected group (model_fit.h)

  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

  /// A "not visible" observation.
  static Observation invalid(ReasonCode code, std::string why);
};

/// Fills the pose fields from a fitted fiducial line (see the header comment). `left_end` is
/// the selected end; `both_ends` chooses the ΔY_T convention.
void fill_from_line(const core::BeamGeometry& geometry, const Eigen::Vector3d& origin,
                    const Eigen::Vector3d& direction, bool left_end, bool both_ends,
                    Observation* observation);

/// The observation a perfect sensor would make of `world_from_beam`'s `left_end` end from a
/// rover at `world_from_chassis` (single-end ΔY_T convention). For scoring and SIM_TRUTH only.
Observation truth_observation(const Eigen::Isometry3d& world_from_chassis,
                              const Eigen::Isometry3d& world_from_beam,
                              const core::BeamGeometry& geometry, bool left_end);

}  // namespace rcc::vision
