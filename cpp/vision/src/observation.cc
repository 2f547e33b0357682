// Observation fields from a fitted line (see observation.h).
#include "rcc/vision/observation.h"

#include <cmath>

namespace rcc::vision {

Observation Observation::invalid(ReasonCode code, std::string why) {
  Observation o;
  o.valid = false;
  o.reason_code = code;
  o.reason = std::move(why);
  return o;
}

void fill_from_line(const core::BeamGeometry& geometry, const Eigen::Vector3d& origin,
                    const Eigen::Vector3d& direction, bool left_end, bool both_ends,
                    Observation* o) {
  const double half = geometry.length_m / 2.0;
  const double sign = left_end ? 1.0 : -1.0;
  const Eigen::Vector3d grasp = origin + sign * (half - geometry.grasp_inset_m) * direction;
  double s_left = 0.0;
  double s_right = 0.0;
  if (both_ends) {
    double mean_inset = 0.0;
    for (double inset : geometry.fiducial_inset_m) mean_inset += inset / 3.0;
    s_left = half - mean_inset;
    s_right = -s_left;
  } else {
    double lo = geometry.fiducial_inset_m[0];
    double hi = lo;
    for (double inset : geometry.fiducial_inset_m) {
      lo = std::min(lo, inset);
      hi = std::max(hi, inset);
    }
    // Left end: the outer disc (smallest inset) is the leftmost; right end mirrored.
    s_left = left_end ? half - lo : -(half - hi);
    s_right = left_end ? half - hi : -(half - lo);
  }
  o->grasp_point_m = grasp;
  o->line_origin_m = origin;
  o->line_direction = direction;
  o->left_end = left_end;
  o->both_ends = both_ends;
  o->range_x_m = grasp.x();
  o->lateral_y_m = grasp.y();
  o->range_left_m = (origin + s_left * direction).x();
  o->range_right_m = (origin + s_right * direction).x();
  o->delta_x_t_m = o->range_left_m - o->range_right_m;
  o->delta_y_t_m = s_left - s_right;
  o->heading_rad = std::atan2(direction.x(), direction.y());
}

Observation truth_observation(const Eigen::Isometry3d& world_from_chassis,
                              const Eigen::Isometry3d& world_from_beam,
                              const core::BeamGeometry& geometry, bool left_end) {
  const Eigen::Isometry3d chassis_from_beam = world_from_chassis.inverse() * world_from_beam;
  Observation o;
  o.valid = true;
  o.reason_code = ReasonCode::kNone;
  o.reason = "truth";
  o.residual_m = 0.0;
  const Eigen::Vector3d origin = chassis_from_beam * Eigen::Vector3d(-geometry.width_m / 2.0, 0, 0);
  const Eigen::Vector3d direction = chassis_from_beam.linear() * Eigen::Vector3d::UnitY();
  fill_from_line(geometry, origin, direction, left_end, false, &o);
  for (int i = 0; i < 3; ++i) o.points_m.push_back(chassis_from_beam * geometry.fiducial_position(left_end, i));
  return o;
}

}  // namespace rcc::vision
