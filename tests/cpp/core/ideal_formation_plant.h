// An ideal planar formation for the steering tests: two rovers that move exactly as commanded
// (no slip unless a test adds one), each holding one end of a rigid beam through a compliant
// wrist — a lateral spring k_y (N/m) between the gripper and the beam's grasp point, and a yaw
// spring k_ψ (N·m/rad) between the chassis' heading and the beam's. The beam sits in quasi-static
// equilibrium: its centre at the grippers' midpoint, its yaw where the springs' torques balance.
//
// Frames as in core/correction_sign.h: world x, y, yaw counter-clockwise; each rover's frame
// x forward, y left. The wrench is the one the beam exerts on a gripper, in that rover's frame;
// T_Z includes the lateral force's torque about the sensor, l·F_Y (formation_error.h).
#pragma once

#include <cmath>

#include "rcc/core/plant.h"
#include "rcc/core/wrench.h"

namespace rcc::core::testing {

struct PlanarPose {
  double x_m = 0.0, y_m = 0.0, yaw_rad = 0.0;
};

class IdealFormationPlant {
 public:
  static constexpr double kLateralStiffnessNPerM = 2350.0;  // world.wrist.lateral_stiffness_n_per_m
  static constexpr double kYawStiffnessNmPerRad = 120.0;    // world.wrist.yaw_stiffness_nm_per_rad
  static constexpr double kLeverArmM = 0.04;                // control.lateral_force_lever_arm_m
  static constexpr double kHalfSpacingM = 1.0;              // grasp points ±1 m from the beam's centre
  static constexpr double kReachM = 0.5;                    // gripper ahead of the chassis centre

  /// The leader at +y (left) of the follower when `follower_right`, else at −y; both heading +x.
  explicit IdealFormationPlant(bool follower_right) : follower_right_(follower_right) {
    const double leader_y = follower_right ? kHalfSpacingM : -kHalfSpacingM;
    leader_ = {-kReachM, leader_y, 0.0};
    follower_ = {-kReachM, -leader_y, 0.0};
  }

  PlanarPose& leader() { return leader_; }
  PlanarPose& follower() { return follower_; }

  /// Moves both rovers by their body velocities for dt_s (exact integration of a constant
  /// body twist is not needed at these rates: 10 sub-steps).
  void advance(const BodyVelocityCommand& leader, const BodyVelocityCommand& follower, double dt_s) {
    for (int i = 0; i < 10; ++i) {
      move(leader_, leader, dt_s / 10.0);
      move(follower_, follower, dt_s / 10.0);
    }
  }

  Wrench leader_wrench() const { return wrench(leader_, true); }
  Wrench follower_wrench() const { return wrench(follower_, false); }

  /// The grippers' distance minus its nominal 2·kHalfSpacingM (m): > 0 stretched.
  double spacing_error_m() const {
    const auto [lx, ly] = gripper(leader_);
    const auto [fx, fy] = gripper(follower_);
    return std::hypot(lx - fx, ly - fy) - 2.0 * kHalfSpacingM;
  }
  double heading_difference_rad() const { return std::remainder(follower_.yaw_rad - leader_.yaw_rad, 2 * M_PI); }

 private:
  static void move(PlanarPose& p, const BodyVelocityCommand& v, double dt) {
    const double c = std::cos(p.yaw_rad), s = std::sin(p.yaw_rad);
    p.x_m += (c * v.vx_mps - s * v.vy_mps) * dt;
    p.y_m += (s * v.vx_mps + c * v.vy_mps) * dt;
    p.yaw_rad += v.yaw_rate_radps * dt;
  }

  struct Point {
    double x, y;
  };
  static Point gripper(const PlanarPose& p) {
    return {p.x_m + kReachM * std::cos(p.yaw_rad), p.y_m + kReachM * std::sin(p.yaw_rad)};
  }

  /// The beam's yaw: the balance of the lateral springs (which turn the beam toward the
  /// grippers' line) and the two yaw springs (toward the chassis' headings), by Newton's method.
  double beam_yaw() const {
    const Point l = gripper(leader_), f = gripper(follower_);
    // The leader's end is at +u (u = (0, h) rotated by the beam's yaw, toward the leader).
    const double sign = follower_right_ ? 1.0 : -1.0;
    const double dx = sign * (l.x - f.x) / 2.0, dy = sign * (l.y - f.y) / 2.0;
    const double k = kLateralStiffnessNPerM, kp = kYawStiffnessNmPerRad, h = kHalfSpacingM;
    double theta = 0.5 * (leader_.yaw_rad + follower_.yaw_rad);
    for (int i = 0; i < 30; ++i) {
      // u(θ) = h·(−sin θ, cos θ); energy k·|u − d|² + ½k_ψ Σ(θ − ψ_i)².
      const double g = 2.0 * k * h * (dx * std::cos(theta) + dy * std::sin(theta)) +
                       kp * (2.0 * theta - leader_.yaw_rad - follower_.yaw_rad);
      const double gg = 2.0 * k * h * (-dx * std::sin(theta) + dy * std::cos(theta)) + 2.0 * kp;
      theta -= g / gg;
    }
    return theta;
  }

  Wrench wrench(const PlanarPose& p, bool is_leader) const {
    const Point l = gripper(leader_), f = gripper(follower_);
    const double theta = beam_yaw();
    const double cx = (l.x + f.x) / 2.0, cy = (l.y + f.y) / 2.0;
    const double toward_leader = follower_right_ ? 1.0 : -1.0;
    const double end = is_leader ? toward_leader : -toward_leader;  // this end at ±u
    const double bx = cx - end * kHalfSpacingM * std::sin(theta);
    const double by = cy + end * kHalfSpacingM * std::cos(theta);
    const Point g = is_leader ? l : f;
    const double fx_w = kLateralStiffnessNPerM * (bx - g.x), fy_w = kLateralStiffnessNPerM * (by - g.y);
    const double c = std::cos(p.yaw_rad), s = std::sin(p.yaw_rad);
    Wrench w;
    w.force_n = {c * fx_w + s * fy_w, -s * fx_w + c * fy_w, -50.0};
    const double twist = kYawStiffnessNmPerRad * std::remainder(theta - p.yaw_rad, 2 * M_PI);
    w.torque_nm = {0.0, 0.0, twist + kLeverArmM * w.force_n.y()};
    return w;
  }

  bool follower_right_;
  PlanarPose leader_;
  PlanarPose follower_;
};

}  // namespace rcc::core::testing
