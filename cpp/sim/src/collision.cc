// Room: the robots' bodies against the walls and the rack, and the contact log.
//
// Each rover has collision geoms in their own space (robot_space): per wheel a cylinder of the
// wheel's radius and kWheelWidthM about its axle (turned with the steering), the chassis box, the
// arm link (the bar behind the wrist, ending at the wrist's back face) and the wrist's F/T cell
// 1 cm above the gripped beam (the jaws that straddle the beam are not modelled). They are collided
// with the walls (structure beams, and free beams, placed or dropped) and the rack (the storage
// supports) only: never with the sand (contact.cc's wheel contacts), the stored beams (a grip
// takes them) or the carried beam. The pass runs after every other contact of the step, so a
// world without such contacts steps exactly as before. With world.robots_collide the contacts
// are solid (beam contact k = 2e5 N/m, c = 2e3 N·s/m, mu = 0.6); without, logged only.
//
// The log (World::contacts): every episode of a robot part or a carried beam (gripped by a
// rover) touching a wall or the rack, the same pair on consecutive steps; its peak force is the
// largest sum over the pair's contact points of |f| on one step, from ODE's joint feedback
// (0 for contacts that are logged only).
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "world_impl.h"

namespace rcc::sim {

using detail::GeomKind;
using detail::RobotPart;
using Eigen::Vector3d;

namespace {
constexpr double kWheelWidthM = 0.06;  // ours: the rovers' tyres (not in the paper)
constexpr double kCellGapM = 0.01;     // ours: the F/T cell's clearance above the gripped beam
constexpr const char* kPartNames[] = {"chassis", "arm", "wrist"};
}  // namespace

void World::Impl::build_robot_geoms(int r) {
  Rover& rv = rovers[static_cast<std::size_t>(r)];
  const RoverConfig& c = rv.cfg;
  for (std::size_t i = 0; i < rv.wheels.size(); ++i) {
    Wheel& wh = rv.wheels[i];
    wh.solid = dCreateCylinder(robot_space, wh.radius_m, kWheelWidthM);
    dGeomSetBody(wh.solid, rv.chassis);
    dGeomSetOffsetPosition(wh.solid, wh.x_m, wh.y_m, wh.z_m);
    wh.solid_info = {GeomKind::kWheel, r, static_cast<int>(i), -1};
    dGeomSetData(wh.solid, &wh.solid_info);
  }
  auto part = [&](RobotPart which, dBodyID body, const Vector3d& size, const Vector3d& offset) {
    dGeomID g = dCreateBox(robot_space, size.x(), size.y(), size.z());
    dGeomSetBody(g, body);
    dGeomSetOffsetPosition(g, offset.x(), offset.y(), offset.z());
    const int k = static_cast<int>(which);
    rv.part_infos[static_cast<std::size_t>(k)] = {GeomKind::kRobotPart, r, k, -1};
    dGeomSetData(g, &rv.part_infos[static_cast<std::size_t>(k)]);
  };
  part(RobotPart::kChassis, rv.chassis, {c.chassis_length_m, c.chassis_width_m, c.chassis_height_m},
       Vector3d::Zero());
  // The link body spans [sensor − L, sensor] along x; its geom ends at the wrist's back face.
  const double half_wrist = detail::kWristSizeM / 2.0;
  const double link_len = detail::kArmLinkLengthM - half_wrist;
  part(RobotPart::kArm, rv.extension, {link_len, 0.08, 0.08},
       {0.5 * detail::kArmLinkLengthM - half_wrist - 0.5 * link_len, 0.0, 0.0});
  // The F/T cell: the wrist cube's part from kCellGapM above the gripped beam's top face (a
  // gripper opening releases the beam without touching it).
  const double cell_bottom = cfg.beam.height_m / 2.0 + kCellGapM;
  const double cell_h = half_wrist - cell_bottom;
  part(RobotPart::kWrist, rv.wrist, {detail::kWristSizeM, detail::kWristSizeM, cell_h},
       {0.0, 0.0, cell_bottom + cell_h / 2.0});
}

void World::Impl::steer_wheel_geoms() {
  for (Rover& rv : rovers) {
    for (Wheel& wh : rv.wheels) {
      // The cylinder's axis (its local z) along the axle: rotate z onto the wheel's lateral axis.
      dMatrix3 rot;
      const double s = wh.steer_rad;
      dRFromZAxis(rot, -std::sin(s), std::cos(s), 0.0);
      dGeomSetOffsetRotation(wh.solid, rot);
    }
  }
}

void World::Impl::collide_robots() {
  steer_wheel_geoms();
  dSpaceCollide2(reinterpret_cast<dGeomID>(robot_space), reinterpret_cast<dGeomID>(static_space), this,
                 &robot_near_callback);
  dSpaceCollide2(reinterpret_cast<dGeomID>(robot_space), reinterpret_cast<dGeomID>(dynamic_space), this,
                 &robot_near_callback);
}

void World::Impl::robot_near_callback(void* data, dGeomID a, dGeomID b) {
  static_cast<Impl*>(data)->robot_collide(a, b);
}

bool World::Impl::is_wall_or_rack(const GeomInfo& info) const {
  if (info.kind == GeomKind::kSupport) return true;
  if (info.kind != GeomKind::kBeamBox && info.kind != GeomKind::kBeamCone) return false;
  const std::string& where = beams[static_cast<std::size_t>(info.beam)]->where;
  return where == "structure" || where == "free";
}

bool World::Impl::is_carried(const GeomInfo& info) const {
  if (info.kind != GeomKind::kBeamBox && info.kind != GeomKind::kBeamCone) return false;
  return std::any_of(rovers.begin(), rovers.end(), [&](const Rover& rv) { return rv.grasped_beam == info.beam; });
}

std::string World::Impl::geom_name(const GeomInfo& info) const {
  char name[48];
  const char* rover = info.rover == 0 ? "srr" : "srr2k";
  switch (info.kind) {
    case GeomKind::kWheel:
      std::snprintf(name, sizeof name, "%s/wheel%d", rover, info.wheel);
      break;
    case GeomKind::kRobotPart:
      std::snprintf(name, sizeof name, "%s/%s", rover, kPartNames[info.wheel]);
      break;
    case GeomKind::kSupport:
      std::snprintf(name, sizeof name, "rack/support%d", info.wheel);
      break;
    case GeomKind::kBeamBox:
    case GeomKind::kBeamCone: {
      const Beam& b = *beams[static_cast<std::size_t>(info.beam)];
      if (b.where == "structure") {
        std::snprintf(name, sizeof name, "wall%d/course%d", b.wall, b.course);
      } else if (b.where == "free") {
        std::snprintf(name, sizeof name, "beam%d/placed", b.id);
      } else if (info.kind == GeomKind::kBeamCone) {
        std::snprintf(name, sizeof name, "beam%d/cone%d", b.id, info.wheel);
      } else {
        std::snprintf(name, sizeof name, "beam%d/box", b.id);
      }
      break;
    }
    default:
      std::snprintf(name, sizeof name, "terrain");
  }
  return name;
}

void World::Impl::robot_collide(dGeomID a, dGeomID b) {
  auto* ia = static_cast<GeomInfo*>(dGeomGetData(a));
  auto* ib = static_cast<GeomInfo*>(dGeomGetData(b));
  if (ia == nullptr || ib == nullptr) return;
  const auto robot = [](const GeomInfo* i) { return i->kind == GeomKind::kWheel || i->kind == GeomKind::kRobotPart; };
  if (!robot(ia)) {  // ODE may hand the pair either way round
    std::swap(a, b);
    std::swap(ia, ib);
  }
  if (!robot(ia) || !is_wall_or_rack(*ib)) return;
  dContactGeom geoms[detail::kMaxBeamContacts];
  const int n = dCollide(a, b, detail::kMaxBeamContacts, geoms, sizeof(dContactGeom));
  for (int i = 0; i < n; ++i) {
    if (!cfg.robots_collide) {
      log_contact(nullptr, *ia, *ib, geoms[i]);
      continue;
    }
    dJointID j = beam_contact_joint(geoms[i], dGeomGetBody(a), dGeomGetBody(b));
    log_contact(j, *ia, *ib, geoms[i]);
  }
}

void World::Impl::log_contact(dJointID j, const GeomInfo& a, const GeomInfo& b, const dContactGeom&) {
  const std::string body = geom_name(a), other = geom_name(b);
  const std::string key = body + "|" + other;
  auto open = std::find_if(open_episodes.begin(), open_episodes.end(),
                           [&](const OpenEpisode& e) { return e.key == key; });
  if (open == open_episodes.end()) {
    open_episodes.push_back({key, 0, -2});
    open = open_episodes.end() - 1;
  }
  if (open->last_step < steps - 1) {  // a new episode
    ContactEpisode e;
    e.body = body;
    e.other = other;
    e.start_s = time;
    contact_log.push_back(e);
    open->index = contact_log.size() - 1;
  }
  ContactEpisode& e = contact_log[open->index];
  if (open->last_step != steps) ++e.steps;
  open->last_step = steps;
  e.end_s = time;
  if (j != nullptr) {
    dJointSetFeedback(j, &step_feedback.emplace_back());
    step_feedback_episode.push_back(open->index);
  }
}

void World::Impl::close_contact_step() {
  // Called after the step, before the contact joints are emptied: sum each episode's points.
  std::vector<std::pair<std::size_t, double>> sums;
  for (std::size_t k = 0; k < step_feedback.size(); ++k) {
    const double f = detail::to_eigen(step_feedback[k].f1).norm();
    auto it = std::find_if(sums.begin(), sums.end(), [&](const auto& s) { return s.first == step_feedback_episode[k]; });
    if (it == sums.end()) {
      sums.emplace_back(step_feedback_episode[k], f);
    } else {
      it->second += f;
    }
  }
  for (const auto& [index, f] : sums) contact_log[index].peak_force_n = std::max(contact_log[index].peak_force_n, f);
  step_feedback.clear();
  step_feedback_episode.clear();
}

}  // namespace rcc::sim
