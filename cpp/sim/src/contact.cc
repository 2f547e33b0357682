// Room: the contact rules.
//
// Wheel–sand (computed from the height map, not ODE's heightfield collider, which let a sphere
// fall through at some cell edges): one contact per wheel below its centre. A rigid wheel bridges
// bumps shorter than its contact: the ground it stands on is the envelope
//   max over s ∈ [−r/2, r/2] of h(c + s·d) + √(r² − s²) − r   (d the rolling direction),
// a tyre of width w also at ±w/2 across the axle (wheel_envelope.h); its normal the height
// map's slope over the contact (±r/2). The contact is soft (a physical spring k·soil.stiffness
// and damper, erp/cfm as in ode_util.h: sinkage), Coulomb friction (Approx1), force-dependent
// slip along and across the rolling direction (FDir1 = the axle;
// slip = slip_per_traction · soil.slip · |v| / N, so the slip *ratio* is set by traction), and
// the drive is the contact's surface velocity along the rolling direction (dContactMotion2 = the
// wheel's ground speed, rover.cc), capped by friction and by the drive torque
// (mu2 = min(mu, torque limit / (r·N))). Rolling resistance: C_rr · soil.rolling_resistance · N
// against the rolling velocity at each wheel. soil.* are the soil factors where the wheel stands
// (terrain.h).
//
// Ruts (ruts.h): after each step every loaded wheel compacts the sand ahead of its centre by how
// far it rolled; the envelope and the slope above read the sand with its ruts (World::Impl::sand).
//
// Beam–anything (boxes and cones against terrain, supports, other beams): ODE's colliders, soft
// contact k = 2e5 N/m, c = 2e3 N·s/m, mu = 0.6. A cone's contact with a structure beam is dropped
// when the cone is within the capture tolerance of a hole (it drops in); else it rests on top.
// Wheels and chassis meet the walls and the rack in collision.cc.
#include <algorithm>
#include <cmath>

#include "wheel_envelope.h"
#include "world_impl.h"

namespace rcc::sim {

using detail::GeomKind;
using detail::rotation_of;
using detail::to_eigen;
using Eigen::Vector3d;

void World::Impl::near_callback(void* data, dGeomID a, dGeomID b) {
  static_cast<Impl*>(data)->collide(a, b);
}

bool World::Impl::cone_in_hole(dGeomID cone, const Beam& lower) const {
  core::Pose3 p;
  std::array<double, 2> holes{};
  int course = -1;
  if (!holes_of(lower, p, holes, course)) return false;
  const Vector3d c = to_eigen(dGeomGetPosition(cone));
  for (double hy : holes) {
    const Vector3d hole = p.position_m + p.orientation * Vector3d(0.0, hy, 0.0);
    if (std::hypot(c.x() - hole.x(), c.y() - hole.y()) < cfg.beam.capture_tolerance_m) return true;
  }
  return false;
}

void World::Impl::collide(dGeomID a, dGeomID b) {
  dBodyID ba = dGeomGetBody(a);
  dBodyID bb = dGeomGetBody(b);
  if (ba == bb) return;
  const bool a_active = ba != nullptr && dBodyIsEnabled(ba);
  const bool b_active = bb != nullptr && dBodyIsEnabled(bb);
  if (!a_active && !b_active) return;
  auto* ia = static_cast<GeomInfo*>(dGeomGetData(a));
  auto* ib = static_cast<GeomInfo*>(dGeomGetData(b));
  if (ia == nullptr || ib == nullptr) return;
  if (ia->kind == GeomKind::kWheel || ib->kind == GeomKind::kWheel) return;  // see wheel_contacts
  if (ia->kind == GeomKind::kBeamCone && ib->kind == GeomKind::kBeamBox &&
      cone_in_hole(a, *beams[static_cast<std::size_t>(ib->beam)])) return;
  if (ib->kind == GeomKind::kBeamCone && ia->kind == GeomKind::kBeamBox &&
      cone_in_hole(b, *beams[static_cast<std::size_t>(ia->beam)])) return;
  dContactGeom geoms[detail::kMaxBeamContacts];
  const int n = dCollide(a, b, detail::kMaxBeamContacts, geoms, sizeof(dContactGeom));
  for (int i = 0; i < n; ++i) {
    dJointID j = beam_contact_joint(geoms[i], ba, bb);
    // The log (collision.cc): a carried beam against a wall or the rack.
    if (is_carried(*ia) && is_wall_or_rack(*ib)) log_contact(j, *ia, *ib, geoms[i]);
    if (is_carried(*ib) && is_wall_or_rack(*ia)) log_contact(j, *ib, *ia, geoms[i]);
  }
}

namespace {

/// A wheel's centre (world) and its rolling direction, horizontal and of unit length.
struct WheelFrame {
  Vector3d centre;
  Vector3d rolling;
};

WheelFrame wheel_frame(const detail::Wheel& wh, dBodyID chassis) {
  const Eigen::Matrix3d R = rotation_of(chassis);
  const Vector3d c = to_eigen(dBodyGetPosition(chassis)) + R * Vector3d(wh.x_m, wh.y_m, wh.z_m);
  Vector3d d = R * Vector3d(std::cos(wh.steer_rad), std::sin(wh.steer_rad), 0.0);
  d.z() = 0.0;
  d = d.norm() > 1e-9 ? d.normalized() : Vector3d::UnitX();
  return {c, d};
}

}  // namespace

int World::Impl::terrain_contact(const Wheel& wh, const Rover& rv, dContactGeom* out) const {
  const auto [c, d] = wheel_frame(wh, rv.chassis);
  const double r = wh.radius_m;
  // The envelope of the rigid wheel (and its tyre's width) over the bumps under it, ruts included.
  const double ground_z = detail::wheel_ground_z([this](double x, double y) { return sand(x, y); },
                                                 c.x(), c.y(), d.x(), d.y(), r, rv.cfg.wheel_width_m);
  const double e = 0.5 * r;
  const double hx = (sand(c.x() + e, c.y()) - sand(c.x() - e, c.y())) / (2 * e);
  const double hy = (sand(c.x(), c.y() + e) - sand(c.x(), c.y() - e)) / (2 * e);
  const Vector3d n = Vector3d(-hx, -hy, 1.0).normalized();
  const double clearance = (c.z() - ground_z) * n.z();
  const double depth = r - clearance;
  if (depth <= 0.0) return 0;
  const Vector3d p = c - n * (r - 0.5 * depth);
  *out = dContactGeom{};
  for (int k = 0; k < 3; ++k) {
    out->pos[k] = p[k];
    out->normal[k] = n[k];  // points from the ground into the wheel (body1)
  }
  out->depth = depth;
  out->g1 = wh.geom;
  out->g2 = terrain;
  return 1;
}

void World::Impl::wheel_contacts(int rover, int wheel) {
  Rover& rv = rovers[static_cast<std::size_t>(rover)];
  Wheel& wh = rv.wheels[static_cast<std::size_t>(wheel)];
  dContactGeom geoms[detail::kMaxWheelContacts];
  const int n = terrain_contact(wh, rv, geoms);
  wh.loaded = n > 0;
  if (n == 0) return;
  const Eigen::Matrix3d R = rotation_of(rv.chassis);
  const Vector3d roll_dir = R * Vector3d(std::cos(wh.steer_rad), std::sin(wh.steer_rad), 0.0);
  const Vector3d axle = R * Vector3d(-std::sin(wh.steer_rad), std::cos(wh.steer_rad), 0.0);
  const double theta = wh.spin_angle_rad;
  const double ripple = 1.0 + wh.ripple_a1 * std::sin(theta + wh.ripple_phi1) +
                        wh.ripple_a2 * std::sin(cfg.wheel_drive.gear_mesh_per_rev * theta + wh.ripple_phi2);
  const double surface_speed = wh.spin_radps * wh.radius_m * ripple;  // actual radius: the error
  const TerrainConfig& t = cfg.terrain;
  const detail::SoilFactors soil_here = soil->at(geoms[0].pos[0], geoms[0].pos[1]);
  const detail::Softness contact =
      detail::soft(t.contact_stiffness_n_per_m * soil_here.stiffness, t.contact_damping_ns_per_m, dt);
  // ODE slip is a velocity per unit force; the n contacts of a wheel act in parallel.
  // The slip is taken at no less than rest_slip_speed_mps (0 with QuickStep; world_impl.h).
  const double per_n = std::max(std::abs(surface_speed), rest_slip_speed_mps) / wh.static_load_n * n;
  const double traction_mu =
      std::min(t.friction_mu, rv.cfg.wheel_torque_limit_nm / (wh.radius_m * wh.static_load_n));
  // Injected slip burst (fault injection, World::set_traction_scale): friction scaled down.
  const double slip = time >= rv.traction_from_s && time < rv.traction_until_s ? rv.traction_scale : 1.0;
  for (int i = 0; i < n; ++i) {
    dContact c{};
    c.geom = geoms[i];
    const Vector3d normal = to_eigen(c.geom.normal);
    Vector3d f1 = axle - axle.dot(normal) * normal;
    if (f1.norm() < 1e-6) f1 = normal.unitOrthogonal();
    f1.normalize();
    const Vector3d f2 = normal.cross(f1);  // ODE's second friction direction
    c.surface.mode = dContactApprox1 | dContactSoftERP | dContactSoftCFM | dContactFDir1 |
                     dContactMu2 | dContactSlip1 | dContactSlip2 | dContactMotion2;
    c.surface.mu = t.friction_mu * slip;   // along the axle (sideways)
    c.surface.mu2 = traction_mu * slip;    // along the rolling direction: drive torque limit
    c.surface.soft_erp = contact.erp;
    c.surface.soft_cfm = contact.cfm * n;
    c.surface.slip1 = t.lateral_slip_per_traction * soil_here.slip * per_n;
    c.surface.slip2 = t.slip_per_traction * soil_here.slip * per_n;
    // surface velocity of the wheel (body1) relative to the sand along f2 (checked by the
    // tests: a forward command drives forward at the commanded speed less slip)
    c.surface.motion2 = surface_speed * f2.dot(roll_dir);
    c.fdir1[0] = f1.x();
    c.fdir1[1] = f1.y();
    c.fdir1[2] = f1.z();
    dJointID j = dJointCreateContact(world, contacts, &c);
    dJointAttach(j, rv.chassis, nullptr);
  }
}

void World::Impl::compact_ruts() {
  for (Rover& rv : rovers) {
    for (Wheel& wh : rv.wheels) {
      const auto [c, d] = wheel_frame(wh, rv.chassis);
      if (wh.loaded && wh.rut_known) {
        detail::WheelRoll roll;
        roll.x_m = c.x();
        roll.y_m = c.y();
        roll.dx = d.x();
        roll.dy = d.y();
        roll.travel_m = (c.x() - wh.rut_x_m) * d.x() + (c.y() - wh.rut_y_m) * d.y();
        roll.radius_m = wh.radius_m;
        roll.width_m = rv.cfg.wheel_width_m;
        roll.sinkage_factor = 1.0 / soil->at(c.x(), c.y()).stiffness;
        ruts->compact(roll);
      }
      wh.rut_x_m = c.x();
      wh.rut_y_m = c.y();
      wh.rut_known = true;
    }
  }
}

void World::Impl::rolling_resistance(Rover& rv) {
  const Eigen::Matrix3d R = rotation_of(rv.chassis);
  for (Wheel& wh : rv.wheels) {
    const Vector3d d = R * Vector3d(std::cos(wh.steer_rad), std::sin(wh.steer_rad), 0.0);
    const Vector3d p = to_eigen(dBodyGetPosition(rv.chassis)) + R * Vector3d(wh.x_m, wh.y_m, wh.z_m - wh.radius_m);
    dVector3 v;
    dBodyGetPointVel(rv.chassis, p.x(), p.y(), p.z(), v);
    const double roll = to_eigen(v).dot(d);
    const double c_rr = cfg.terrain.rolling_resistance * soil->at(p.x(), p.y()).rolling_resistance;
    const Vector3d f = -c_rr * wh.static_load_n * std::tanh(roll / 1e-3) * d;
    dBodyAddForceAtPos(rv.chassis, f.x(), f.y(), f.z(), p.x(), p.y(), p.z());
  }
}

dJointID World::Impl::beam_contact_joint(const dContactGeom& where, dBodyID a, dBodyID b) {
  dContact c{};
  c.geom = where;
  c.surface.mode = dContactApprox1 | dContactSoftERP | dContactSoftCFM;
  c.surface.mu = 0.6;
  c.surface.soft_erp = beam_contact.erp;
  c.surface.soft_cfm = beam_contact.cfm;
  dJointID j = dJointCreateContact(world, contacts, &c);
  dJointAttach(j, a, b);
  return j;
}

}  // namespace rcc::sim
