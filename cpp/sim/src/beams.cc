// Room: the beams, the structure and the storage.
//
// A beam is a box with two cones under it (each a square pad of the cone's diameter, the
// footprint of a flat-topped frustum: a beam resting on its cone tips sits still instead of
// rolling off a 6 cm top). Structure beams are static geoms in four walls around the structure's
// centre, course k offset along its wall by lateral_offset_m on odd courses; each has two holes
// on top for the next course's cones (ids in build order: course 0's walls 0..3 first). Storage:
// beams lying across two supports (the rack turned by world.storage.yaw_rad about its centre),
// disabled (at rest) until a gripper or a contact wakes them. Seating: a free beam is seated when it rests on
// a structure beam or on a seated free beam (gap under 4 mm) with both cones within the capture
// tolerance of its holes; a seated free beam has the next course's holes (the interlock). A free
// beam that stays still comes to rest (world.solver.rest_*): ODE skips it until something moving
// touches it, so a structure of placed beams costs the solver nothing while the team is away.
#include <algorithm>
#include <cmath>

#include "world_impl.h"

namespace rcc::sim {

using detail::GeomKind;
using Eigen::Vector3d;

World::Impl::Beam& World::Impl::add_beam(const core::Pose3& pose, bool dynamic, const std::string& where) {
  auto beam = std::make_unique<Beam>();
  Beam& b = *beam;
  b.id = static_cast<int>(beams.size());
  b.where = where;
  const core::BeamGeometry& g = cfg.beam;
  const Eigen::Matrix3d rot = pose.orientation.toRotationMatrix();
  dSpaceID space = dynamic ? dynamic_space : static_space;
  b.box = dCreateBox(space, g.width_m, g.length_m, g.height_m);
  b.infos[0] = {GeomKind::kBeamBox, -1, -1, b.id};
  dGeomSetData(b.box, &b.infos[0]);
  if (dynamic) {
    b.body = detail::make_box_body(world, pose.position_m, rot, g.mass_kg, {g.width_m, g.length_m, g.height_m});
    dGeomSetBody(b.box, b.body);
    let_rest(b, true);  // free until a gripper takes it (attach)
    const double yc = g.length_m / 2.0 - g.cone_inset_m;
    for (std::size_t k = 0; k < 2; ++k) {
      b.cones[k] = dCreateBox(space, 2.0 * g.cone_radius_m, 2.0 * g.cone_radius_m, g.cone_height_m);
      dGeomSetBody(b.cones[k], b.body);
      dGeomSetOffsetPosition(b.cones[k], 0.0, k == 0 ? yc : -yc, -g.height_m / 2.0 - g.cone_height_m / 2.0);
      b.infos[1 + k] = {GeomKind::kBeamCone, -1, static_cast<int>(k), b.id};
      dGeomSetData(b.cones[k], &b.infos[1 + k]);
    }
  } else {
    const Vector3d& p = pose.position_m;
    dGeomSetPosition(b.box, p.x(), p.y(), p.z());
    dMatrix3 r = {rot(0, 0), rot(0, 1), rot(0, 2), 0, rot(1, 0), rot(1, 1), rot(1, 2), 0,
                  rot(2, 0), rot(2, 1), rot(2, 2), 0};
    dGeomSetRotation(b.box, r);
    b.static_pose = pose;
  }
  beams.push_back(std::move(beam));
  return b;
}

double World::Impl::course_offset(int course) const {
  return (course % 2 == 1) ? cfg.structure.lateral_offset_m : 0.0;
}

core::Pose3 World::Impl::wall_pose(int wall, int course) const {
  const StructureConfig& s = cfg.structure;
  const Eigen::Matrix3d R = detail::yaw_matrix(s.yaw_rad + wall * M_PI / 2.0);
  const Vector3d c(s.x_m, s.y_m, 0.0);
  core::Pose3 p;
  const Vector3d local(-s.side_m / 2.0, course_offset(course), 0.0);
  p.position_m = c + R * local;
  p.position_m.z() = structure_base_z() + cfg.beam.height_m * (course + 0.5);
  p.orientation = Eigen::Quaterniond(R);
  return p;
}

void World::Impl::build_structure() {
  const core::BeamGeometry& g = cfg.beam;
  const double yc = g.length_m / 2.0 - g.cone_inset_m;
  for (int course = 0; course < cfg.structure.courses_built; ++course) {
    for (int wall = 0; wall < 4; ++wall) {
      // All walls share course heights; the corners stay open (side_m > beam length).
      Beam& b = add_beam(wall_pose(wall, course), false, "structure");
      b.course = course;
      b.wall = wall;
      b.has_holes = true;
      const double shift = course_offset(course + 1) - course_offset(course);
      b.hole_y = {yc + shift, -yc + shift};
    }
  }
}

void World::Impl::build_storage() {
  const StorageConfig& s = cfg.storage;
  const core::BeamGeometry& g = cfg.beam;
  const double base = ground(s.x_m, s.y_m);
  const double span = static_cast<double>(std::max(s.count, 1)) * s.spacing_m;
  const Eigen::Matrix3d R = detail::yaw_matrix(s.yaw_rad);
  // A point given in the rack's frame (x along the supports, y along the stored beams), in the world.
  auto on_rack = [&](double lx, double ly, double z) {
    return Vector3d(s.x_m + R(0, 0) * lx + R(0, 1) * ly, s.y_m + R(1, 0) * lx + R(1, 1) * ly, z);
  };
  const dMatrix3 rot = {R(0, 0), R(0, 1), R(0, 2), 0, R(1, 0), R(1, 1), R(1, 2), 0,
                        R(2, 0), R(2, 1), R(2, 2), 0};
  for (int k = 0; k < 2; ++k) {
    const double ly = (k == 0 ? 1.0 : -1.0) * (g.length_m / 2.0 - g.cone_inset_m - s.support_gap_m);
    const Vector3d c = on_rack(0.0, ly, base + s.support_height_m / 2.0);
    dGeomID box = dCreateBox(static_space, span + 0.1, 0.1, s.support_height_m);
    dGeomSetPosition(box, c.x(), c.y(), c.z());
    dGeomSetRotation(box, rot);
    dGeomSetData(box, &support_infos[static_cast<std::size_t>(k)]);
    supports.push_back(box);
  }
  for (int i = 0; i < s.count; ++i) {
    core::Pose3 p;
    p.position_m = on_rack((i - (s.count - 1) / 2.0) * s.spacing_m, 0.0,
                           base + s.support_height_m + g.height_m / 2.0 + 0.0005);
    p.orientation = Eigen::Quaterniond(R);
    Beam& b = add_beam(p, true, "storage");
    dBodyDisable(b.body);  // rests until a gripper or a contact wakes it
  }
}

void World::Impl::let_rest(const Beam& b, bool free) const {
  const SolverConfig& s = cfg.solver;
  const bool rests = free && s.rest_steps > 0;
  dBodySetAutoDisableFlag(b.body, rests ? 1 : 0);
  if (!rests) return;
  dBodySetAutoDisableLinearThreshold(b.body, s.rest_speed_mps);
  dBodySetAutoDisableAngularThreshold(b.body, s.rest_rate_radps);
  dBodySetAutoDisableSteps(b.body, s.rest_steps);
  dBodySetAutoDisableTime(b.body, 0.0);
  dBodySetAutoDisableAverageSamplesCount(b.body, 1);
}

void World::Impl::build_carried_beam() {
  const Vector3d p_left = grasp_point(rovers[0]);
  const Vector3d p_right = grasp_point(rovers[1]);
  Vector3d y = (p_left - p_right).normalized();
  Vector3d x = team_rotation() * Vector3d::UnitX();
  x = (x - x.dot(y) * y).normalized();
  Eigen::Matrix3d rot;
  rot.col(0) = x;
  rot.col(1) = y;
  rot.col(2) = x.cross(y);
  core::Pose3 pose;
  pose.position_m = 0.5 * (p_left + p_right);
  pose.orientation = Eigen::Quaterniond(rot);
  Beam& b = add_beam(pose, true, "carried");
  for (int r = 0; r < core::kRoverCount; ++r) attach(r, b.id);
}

bool World::Impl::holes_of(const Beam& lower, core::Pose3& pose, std::array<double, 2>& hole_y, int& course) const {
  if (lower.has_holes) {
    pose = lower.static_pose;
    hole_y = lower.hole_y;
    course = lower.course;
    return true;
  }
  if (lower.where != "free") return false;
  // A free beam seated on the structure carries the next course's holes (the interlock).
  const core::BeamState s = beam_state(lower);
  if (!s.seated) return false;
  const double yc = cfg.beam.length_m / 2.0 - cfg.beam.cone_inset_m;
  const double shift = course_offset(s.course + 1) - course_offset(s.course);
  pose = s.pose;
  hole_y = {yc + shift, -yc + shift};
  course = s.course;
  return true;
}

core::BeamState World::Impl::beam_state(const Beam& b) const {
  core::BeamState s;
  s.id = b.id;
  s.where = b.where;
  s.course = b.course;
  s.pose = b.body ? detail::pose_of(b.body) : b.static_pose;
  s.at_rest = b.body != nullptr && !dBodyIsEnabled(b.body);
  if (b.where == "structure") {
    s.seated = true;
  } else if (b.where == "free") {
    const core::BeamGeometry& g = cfg.beam;
    const double yc = g.length_m / 2.0 - g.cone_inset_m;
    for (const auto& lower : beams) {
      if (lower.get() == &b || (!lower->has_holes && lower->where != "free")) continue;
      const core::Pose3 lower_now = lower->body ? detail::pose_of(lower->body) : lower->static_pose;
      const double gap = (s.pose.position_m.z() - g.height_m / 2.0) - (lower_now.position_m.z() + g.height_m / 2.0);
      if (std::abs(gap) > 0.004) continue;
      core::Pose3 lp;
      std::array<double, 2> holes{};
      int lower_course = -1;
      if (!holes_of(*lower, lp, holes, lower_course)) continue;
      bool all = true;
      for (double cy : {yc, -yc}) {
        const Vector3d cone = s.pose.position_m + s.pose.orientation * Vector3d(0, cy, 0);
        bool found = false;
        for (double hy : holes) {
          const Vector3d hole = lp.position_m + lp.orientation * Vector3d(0, hy, 0);
          found = found || std::hypot(cone.x() - hole.x(), cone.y() - hole.y()) < g.capture_tolerance_m;
        }
        all = all && found;
      }
      if (all) {
        s.seated = true;
        s.course = lower_course + 1;
      }
    }
  }
  return s;
}

}  // namespace rcc::sim
