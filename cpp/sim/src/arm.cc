// Room: the arms and the compliant wrists — what the F/T sensor measures.
//
// Arm: a PR joint chassis–extension (prismatic along the rover's x = the extension servo;
// rotoide about the vertical through the F/T sensor origin = the wrist's twist spring, T_Z), and
// a slider extension–wrist along z (the lift servo). The servos hold a rate-limited setpoint
// with stiff joint stops (a velocity motor under QuickStep's unconverged solution let the arm
// sag). Grip: a PU joint wrist–beam at the grasp point, holding the relative pose it was made
// in: its prismatic axis (along the beam, the wrist's y) is the lateral spring (F_Y), its
// universal axes the soft roll/pitch springs. The beam's weight passes through the anchor.
//
// The wrench on the gripper (sensor frame, the wrench the beam exerts on the gripper; x forward,
// y left, z up; rcc/core/wrench.h) is read where a strain-gauge sensor reads it, from its
// compliant element's deflection (its strain):
//   T_Z = k_yaw·θ     θ: the twist about the vertical, + counter-clockwise from above
//   F_Y = k_lat·s     s: the beam's slide toward the gripper's +y
// the elastic part of the spring stops' force after ODE's implicit step (ode_util.h). The
// deflections are smooth; the solver's unconverged residual sits in the joint feedback and in the
// joint velocities (SRR2K's wrist rate carried ~0.3 N·m of white jitter × c_yaw), so neither is
// read. With world.wrist.reading_includes_damping the dampers' force c·θ̇ and c·ṡ is added, the
// rates from the deflection step to step (smooth as the deflection is); off, the elastomer's
// damping shapes the motion but is not part of the reading. The stiff axes (F_X, F_Z, T_X, T_Y) are held
// by rigid joint rows; they come from ODE's joint feedback (rcc uses them only for display).
#include <algorithm>
#include <cmath>
#include <cstring>

#include "world_impl.h"

namespace rcc::sim {

using detail::rotation_of;
using detail::set_spring_stop;
using detail::to_eigen;
using Eigen::Vector3d;

namespace {

/// Sign of ODE's PR angle when `body` turns counter-clockwise (seen from above) about `axis`.
double probe_yaw_sign(dBodyID body, dJointID pr, const Vector3d& axis) {
  const Eigen::Matrix3d r0 = rotation_of(body);
  const double before = dJointGetPRAngle(pr);
  detail::set_rotation(body, Eigen::AngleAxisd(1e-3, axis).toRotationMatrix() * r0);
  const double after = dJointGetPRAngle(pr);
  detail::set_rotation(body, r0);
  return after > before ? 1.0 : -1.0;
}

}  // namespace

void World::Impl::build_arm(int r, const Vector3d& grasp_p) {
  Rover& rv = rovers[static_cast<std::size_t>(r)];
  const RoverConfig& c = rv.cfg;
  const Eigen::Matrix3d R = team_rotation();
  // The wrist (gripper + sensor) has its centre at the sensor origin, sensor_to_grasp_m behind
  // the grasp point.
  const double l = rv.sensor_to_grasp_m;
  const Vector3d sensor_p = grasp_p + R * Vector3d(-l, 0, 0);
  rv.extension = detail::make_box_body(world, sensor_p + R * Vector3d(-0.5 * detail::kArmLinkLengthM, 0, 0), R,
                                       c.arm_mass_kg, Vector3d(detail::kArmLinkLengthM, 0.08, 0.08));
  rv.wrist = detail::make_box_body(world, sensor_p, R, detail::kWristMassKg, Vector3d::Constant(detail::kWristSizeM));

  const Vector3d ax = R * Vector3d::UnitX();
  const Vector3d az = R * Vector3d::UnitZ();
  // PR chassis–extension: prismatic x (extension servo), rotoide z through the sensor origin
  // (the T_Z spring). ODE's PR needs the two axes perpendicular.
  rv.extend_yaw = dJointCreatePR(world, nullptr);
  dJointAttach(rv.extend_yaw, rv.chassis, rv.extension);
  dJointSetPRAnchor(rv.extend_yaw, sensor_p.x(), sensor_p.y(), sensor_p.z());
  dJointSetPRAxis1(rv.extend_yaw, ax.x(), ax.y(), ax.z());
  dJointSetPRAxis2(rv.extend_yaw, az.x(), az.y(), az.z());
  set_spring_stop(rv.extend_yaw, dJointSetPRParam, 0, arm_servo);
  set_spring_stop(rv.extend_yaw, dJointSetPRParam, dParamGroup2, wrist_yaw);
  rv.extend_sign = detail::probe_sign(rv.extension, ax, [&] { return dJointGetPRPosition(rv.extend_yaw); });
  rv.yaw_sign = probe_yaw_sign(rv.extension, rv.extend_yaw, az);
  rv.yaw_rest_rad = dJointGetPRAngle(rv.extend_yaw);
  // Slider extension–wrist: vertical lift servo.
  rv.lift_joint = dJointCreateSlider(world, nullptr);
  dJointAttach(rv.lift_joint, rv.extension, rv.wrist);
  dJointSetSliderAxis(rv.lift_joint, az.x(), az.y(), az.z());
  set_spring_stop(rv.lift_joint, dJointSetSliderParam, 0, arm_servo);
  dJointSetFeedback(rv.lift_joint, &rv.lift_feedback);
  rv.lift_sign = detail::probe_sign(rv.wrist, az, [&] { return dJointGetSliderPosition(rv.lift_joint); });
  rv.arm_target = {};
  build_robot_geoms(r);
}

void World::Impl::apply_arm_servos(Rover& rv) {
  const RoverConfig& c = rv.cfg;
  // Each joint holds a setpoint with a stiff stop (lo = hi) that moves toward the target at most
  // arm_speed_mps (the rate limit).
  auto servo = [&](dJointID j, auto set_param, auto get_param, double& setpoint, double target,
                   double lo, double hi, double sign) {
    const double goal = std::clamp(target, lo, hi);
    const double max_step = c.arm_speed_mps * dt;
    setpoint += std::clamp(goal - setpoint, -max_step, max_step);
    const double raw = sign * setpoint;
    if (raw >= get_param(j, dParamHiStop)) {  // keep lo <= hi while moving both
      set_param(j, dParamHiStop, raw);
      set_param(j, dParamLoStop, raw);
    } else {
      set_param(j, dParamLoStop, raw);
      set_param(j, dParamHiStop, raw);
    }
  };
  servo(rv.lift_joint, dJointSetSliderParam, dJointGetSliderParam, rv.lift_setpoint,
        rv.arm_target.lift_m, c.lift_min_m, c.lift_max_m, rv.lift_sign);
  servo(rv.extend_yaw, dJointSetPRParam, dJointGetPRParam, rv.extend_setpoint,
        rv.arm_target.extend_m, c.extend_min_m, c.extend_max_m, rv.extend_sign);
}

Vector3d World::Impl::grasp_point(const Rover& rv) const {
  return to_eigen(dBodyGetPosition(rv.wrist)) +
         rotation_of(rv.wrist) * Vector3d(rv.sensor_to_grasp_m, 0.0, 0.0);
}

void World::Impl::attach(int r, int beam_id) {
  Rover& rv = rovers[static_cast<std::size_t>(r)];
  Beam& b = *beams[static_cast<std::size_t>(beam_id)];
  let_rest(b, false);
  dBodyEnable(b.body);
  const Eigen::Matrix3d R = rotation_of(rv.wrist);
  const Vector3d g = grasp_point(rv);
  const Vector3d ax = R.col(0), ay = R.col(1);
  rv.grasp = dJointCreatePU(world, nullptr);
  dJointAttach(rv.grasp, rv.wrist, b.body);
  dJointSetPUAnchor(rv.grasp, g.x(), g.y(), g.z());
  dJointSetPUAxis1(rv.grasp, ax.x(), ax.y(), ax.z());
  dJointSetPUAxis2(rv.grasp, ay.x(), ay.y(), ay.z());
  dJointSetPUAxisP(rv.grasp, ay.x(), ay.y(), ay.z());
  set_spring_stop(rv.grasp, dJointSetPUParam, 0, wrist_tilt);
  set_spring_stop(rv.grasp, dJointSetPUParam, dParamGroup2, wrist_tilt);
  set_spring_stop(rv.grasp, dJointSetPUParam, dParamGroup3, wrist_lateral);
  std::memset(&rv.grasp_feedback, 0, sizeof rv.grasp_feedback);
  dJointSetFeedback(rv.grasp, &rv.grasp_feedback);
  // + deflection = the beam slid toward the gripper's +y
  rv.grasp_slide_sign = detail::probe_sign(b.body, ay, [&] { return dJointGetPUPosition(rv.grasp); });
  rv.grasped_beam = beam_id;
  b.where = "carried";
}

void World::Impl::relax_wrists() {
  for (int r = 0; r < core::kRoverCount; ++r) {
    Rover& rv = rovers[static_cast<std::size_t>(r)];
    rv.yaw_rest_rad = dJointGetPRAngle(rv.extend_yaw);
    set_spring_stop(rv.extend_yaw, dJointSetPRParam, dParamGroup2, wrist_yaw, rv.yaw_rest_rad);
    if (rv.grasp != nullptr) {
      const int beam = rv.grasped_beam;
      dJointDestroy(rv.grasp);
      rv.grasp = nullptr;
      attach(r, beam);
    }
  }
}

bool World::Impl::grip(int r) {
  Rover& rv = rovers[static_cast<std::size_t>(r)];
  if (rv.grasp != nullptr) return true;
  const Vector3d g = grasp_point(rv);
  const double G = cfg.beam.grasp_spacing_m() / 2.0;
  double best = cfg.wrist.grasp_reach_m;
  int best_id = -1;
  for (const auto& b : beams) {
    if (b->body == nullptr) continue;
    const core::Pose3 p = detail::pose_of(b->body);
    for (double side : {G, -G}) {
      const double d = (p.position_m + p.orientation * Vector3d(0, side, 0) - g).norm();
      if (d < best) {
        best = d;
        best_id = b->id;
      }
    }
  }
  if (best_id < 0) return false;
  attach(r, best_id);
  return true;
}

void World::Impl::release(int r) {
  Rover& rv = rovers[static_cast<std::size_t>(r)];
  if (rv.grasp == nullptr) return;
  dJointDestroy(rv.grasp);
  rv.grasp = nullptr;
  const int id = rv.grasped_beam;
  rv.grasped_beam = -1;
  const bool still_held = std::any_of(rovers.begin(), rovers.end(),
                                      [&](const Rover& o) { return o.grasped_beam == id; });
  if (still_held) return;
  Beam& b = *beams[static_cast<std::size_t>(id)];
  b.where = "free";
  let_rest(b, true);
}

Eigen::Vector2d World::Impl::wrist_deflection(int r) const {
  const Rover& rv = rovers[static_cast<std::size_t>(r)];
  const double slide = rv.grasp ? rv.grasp_slide_sign * dJointGetPUPosition(rv.grasp) : 0.0;
  const double twist = rv.yaw_sign * (dJointGetPRAngle(rv.extend_yaw) - rv.yaw_rest_rad);
  return {slide, twist};
}

core::Wrench World::Impl::joint_wrench(int r) const {
  const Rover& rv = rovers[static_cast<std::size_t>(r)];
  core::Wrench w;
  if (rv.grasp == nullptr) return w;
  // Force and torque the grasp joint applies to the wrist (body1), about body1's centre (the
  // sensor origin), in the sensor (wrist) frame.
  const Eigen::Matrix3d R = rotation_of(rv.wrist);
  w.force_n = R.transpose() * to_eigen(rv.grasp_feedback.f1);
  w.torque_nm = R.transpose() * to_eigen(rv.grasp_feedback.t1);
  return w;
}

core::Wrench World::Impl::wrist_wrench(int r) const {
  const Rover& rv = rovers[static_cast<std::size_t>(r)];
  core::Wrench w = joint_wrench(r);
  if (rv.grasp == nullptr) return w;
  const WristConfig& c = cfg.wrist;
  const Eigen::Vector2d d = wrist_deflection(r);
  w.force_n.y() = c.lateral_stiffness_n_per_m * d[0];
  w.torque_nm.z() = c.yaw_stiffness_nm_per_rad * d[1];
  if (c.reading_includes_damping) {
    w.force_n.y() += c.lateral_damping_ns_per_m * rv.deflection_rate[0];
    w.torque_nm.z() += c.yaw_damping_nms_per_rad * rv.deflection_rate[1];
  }
  return w;
}

core::Wrench World::Impl::read_wrench(int r) {
  Rover& rv = rovers[static_cast<std::size_t>(r)];
  return rv.sensor->read(wrist_wrench(r), time);
}

}  // namespace rcc::sim
