// Room: the rovers — chassis, wheels, steering, drive trains and odometry.
//
// Chassis: one box body that carries the wheels' masses. Wheels have no bodies: each is a
// contact on the chassis (contact.cc) whose drive is the contact's surface velocity, so QuickStep
// stays well conditioned (light wheels on hinge2 joints made the chassis and arm jitter by cm).
// Steering: a position servo per wheel (gain, rate limit) toward the commanded angle plus the
// wheel's steering error; the wheels wait for their steering (within 3°) before they roll, as
// the rovers' motion layer does. Drive: the wheel spins at the commanded rate (the speed servo
// holds it on average); the ground speed is spin × actual radius × (1 + ripple), the ripple once
// per revolution and at the gear mesh (WheelDriveConfig), unseen by the encoder.
// Kinematic errors (per run, from the seed): a radius error and a steering offset per rover,
// and on top a radius error and a steering offset (toe) per wheel.
// Odometry: the encoders (spin, steering as commanded) with the nominal radius; least squares
// for the chassis velocity, integrated.
#include <algorithm>
#include <cmath>

#include "world_impl.h"

namespace rcc::sim {

using detail::rotation_of;
using detail::to_eigen;
using detail::wrap_angle;
using Eigen::Vector3d;

void World::Impl::build_rovers(std::uint64_t kinematic_seed, std::uint64_t ripple_seed) {
  detail::Gaussian kin(kinematic_seed);
  detail::Gaussian ripple(ripple_seed);
  const KinematicErrorConfig& ke = cfg.kinematic_error;
  const WheelDriveConfig& drive = cfg.wheel_drive;
  const double G = cfg.beam.grasp_spacing_m();
  const Eigen::Matrix3d R = team_rotation();
  const Vector3d centre(cfg.start_x_m, cfg.start_y_m, 0.0);
  for (int r = 0; r < core::kRoverCount; ++r) {
    Rover& rv = rovers[static_cast<std::size_t>(r)];
    rv.cfg = r == 0 ? cfg.srr : cfg.srr2k;
    const RoverConfig& c = rv.cfg;
    rv.radius_error = c.wheel_radius_bias + ke.wheel_radius_sigma * kin.normal();
    rv.steer_offset_rad = ke.steering_offset_sigma_rad * kin.normal();

    // Grasp point (world, xy) and the chassis centre behind it.
    const Vector3d grasp_xy = centre + R * Vector3d(0.0, r == 0 ? G / 2.0 : -G / 2.0, 0.0);
    const Vector3d chassis_xy = grasp_xy + R * Vector3d(-c.arm_reach_m, -c.gripper_offset_y_m, 0.0);
    const double mean_radius = c.wheel_radius_m * (1.0 + rv.radius_error);
    double ground_sum = 0.0;
    const double wx[4] = {c.wheelbase_m / 2, c.wheelbase_m / 2, -c.wheelbase_m / 2, -c.wheelbase_m / 2};
    const double wy[4] = {c.track_m / 2, -c.track_m / 2, c.track_m / 2, -c.track_m / 2};
    for (int i = 0; i < 4; ++i) {
      const Vector3d p = chassis_xy + R * Vector3d(wx[i], wy[i], 0.0);
      ground_sum += ground(p.x(), p.y());
    }
    const double ground_z = ground_sum / 4.0;
    const double axle_z = ground_z + mean_radius + 0.005;
    const Vector3d chassis_p(chassis_xy.x(), chassis_xy.y(), axle_z + c.chassis_above_axle_m);
    // The chassis carries the wheel masses (the wheels have no bodies of their own).
    rv.chassis = detail::make_box_body(world, chassis_p, R, c.chassis_mass_kg + 4.0 * c.wheel_mass_kg,
                                       {c.chassis_length_m, c.chassis_width_m, c.chassis_height_m});
    const double total_mass = c.chassis_mass_kg + 4 * c.wheel_mass_kg + c.arm_mass_kg + detail::kWristMassKg;
    for (int i = 0; i < 4; ++i) {
      Wheel& wh = rv.wheels[static_cast<std::size_t>(i)];
      wh.x_m = wx[i];
      wh.y_m = wy[i];
      wh.z_m = -c.chassis_above_axle_m;
      wh.radius_m = c.wheel_radius_m * (1.0 + rv.radius_error + ke.wheel_radius_per_wheel_sigma * kin.normal());
      wh.steer_offset_rad = rv.steer_offset_rad + ke.steering_offset_per_wheel_sigma_rad * kin.normal();
      wh.static_load_n = (total_mass + 0.5 * cfg.beam.mass_kg) * cfg.solver.gravity_mps2 / 4.0;
      wh.geom = dCreateSphere(nullptr, wh.radius_m);  // in no space: wheel_contacts()
      dGeomSetBody(wh.geom, rv.chassis);
      dGeomSetOffsetPosition(wh.geom, wh.x_m, wh.y_m, wh.z_m);
      wh.info = {detail::GeomKind::kWheel, r, i, -1};
      dGeomSetData(wh.geom, &wh.info);
      wh.steer_rad = wh.steer_target_rad + wh.steer_offset_rad;
      wh.ripple_a1 = drive.ripple_once_per_rev * (0.5 + ripple.uniform());
      wh.ripple_phi1 = 2.0 * M_PI * ripple.uniform();
      wh.ripple_a2 = drive.ripple_gear_mesh * (0.5 + ripple.uniform());
      wh.ripple_phi2 = 2.0 * M_PI * ripple.uniform();
    }
    const Vector3d grasp_p(grasp_xy.x(), grasp_xy.y(), ground_z + 0.005 + c.carry_height_m);
    rv.sensor_to_grasp_m = cfg.wrist.sensor_to_grasp_m + errors.rovers[static_cast<std::size_t>(r)].lever_arm_m;
    build_arm(r, grasp_p);
  }
}

void World::Impl::set_wheels(int r, const core::WheelCommand& cmd) {
  Rover& rv = rovers[static_cast<std::size_t>(r)];
  for (std::size_t i = 0; i < 4; ++i) {
    rv.wheels[i].steer_target_rad = cmd.steer_rad[i];
    rv.wheels[i].speed_target_radps = cmd.speed_radps[i];
  }
}

void World::Impl::set_body_velocity(int r, const core::BodyVelocityCommand& v) {
  Rover& rv = rovers[static_cast<std::size_t>(r)];
  core::WheelCommand cmd;
  for (std::size_t i = 0; i < 4; ++i) {
    const Wheel& wh = rv.wheels[i];
    const double vx = v.vx_mps - v.yaw_rate_radps * wh.y_m;
    const double vy = v.vy_mps + v.yaw_rate_radps * wh.x_m;
    double speed = std::hypot(vx, vy);
    double steer = wh.steer_target_rad;
    if (speed > 1e-7) {
      // of the two steer angles that give this velocity (the other one rolls backward), take
      // the one nearer the current target: a crab left after a crab right reverses the wheels
      // instead of turning them through 180°
      steer = std::atan2(vy, vx);
      const double flipped = wrap_angle(steer + M_PI);
      if (std::abs(wrap_angle(flipped - wh.steer_target_rad)) <
          std::abs(wrap_angle(steer - wh.steer_target_rad)) - 1e-9) {
        steer = flipped;
        speed = -speed;
      }
    } else {
      speed = 0.0;
    }
    cmd.steer_rad[i] = steer;
    cmd.speed_radps[i] = speed / rv.cfg.wheel_radius_m;
  }
  set_wheels(r, cmd);
}

void World::Impl::apply_wheels(Rover& rv) {
  const RoverConfig& c = rv.cfg;
  bool steering_settled = true;
  for (Wheel& wh : rv.wheels) {
    const double target = wh.steer_target_rad + wh.steer_offset_rad;
    const double error = wrap_angle(target - wh.steer_rad);
    if (std::abs(error) > detail::kSteerSettleRad) steering_settled = false;
    const double rate = std::clamp(c.steer_gain_per_s * error, -c.steer_rate_limit_radps,
                                   c.steer_rate_limit_radps);
    wh.steer_rad = wrap_angle(wh.steer_rad + rate * dt);
  }
  // Wheels wait for the steering before they roll (as the rovers' motion layer does).
  for (Wheel& wh : rv.wheels) wh.spin_radps = steering_settled ? wh.speed_target_radps : 0.0;
}

void World::Impl::update_odometry() {
  for (Rover& rv : rovers) {
    double sx = 0, sy = 0, sw = 0, sr2 = 0;
    for (std::size_t i = 0; i < 4; ++i) {
      Wheel& wh = rv.wheels[i];
      wh.spin_angle_rad += wh.spin_radps * dt;
      const double steer = wh.steer_rad - wh.steer_offset_rad;  // the encoder's (commanded) frame
      const double v = wh.spin_radps * rv.cfg.wheel_radius_m;
      const double vx = v * std::cos(steer), vy = v * std::sin(steer);
      sx += vx;
      sy += vy;
      sw += -wh.y_m * vx + wh.x_m * vy;
      sr2 += wh.x_m * wh.x_m + wh.y_m * wh.y_m;
      rv.odom.wheel_angle_rad[i] = wh.spin_angle_rad;
      rv.odom.steer_rad[i] = steer;
    }
    const double vx = sx / 4.0, vy = sy / 4.0, w = sw / sr2;
    const double c = std::cos(rv.odom.yaw_rad), s = std::sin(rv.odom.yaw_rad);
    rv.odom.x_m += (c * vx - s * vy) * dt;
    rv.odom.y_m += (s * vx + c * vy) * dt;
    rv.odom.yaw_rad = wrap_angle(rv.odom.yaw_rad + w * dt);
    rv.odom.distance_m += std::hypot(vx, vy) * dt;
    // The gyro: the chassis' rate about world up (an attitude-compensated heading rate), its bias
    // and an angle random walk of arw · √dt per step.
    const double rate_radps = dBodyGetAngularVel(rv.chassis)[2] + rv.gyro_bias_radps;
    rv.odom.gyro_yaw_rad += rate_radps * dt +
                            cfg.gyro.angle_random_walk_rad_per_rts * std::sqrt(dt) * rv.gyro_noise->normal();
    rv.odom.arm_position_m = {rv.lift_sign * dJointGetSliderPosition(rv.lift_joint),
                              rv.extend_sign * dJointGetPRPosition(rv.extend_yaw)};
  }
}

void World::Impl::reset_odometry(int r) {
  Rover& rv = rovers[static_cast<std::size_t>(r)];
  rv.odom.x_m = rv.odom.y_m = rv.odom.yaw_rad = rv.odom.distance_m = rv.odom.gyro_yaw_rad = 0.0;
}

}  // namespace rcc::sim
