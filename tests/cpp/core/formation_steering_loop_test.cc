// The steering law in the loop on an ideal formation (ideal_formation_plant.h): the paper's
// speed law alone leaves a heading error, a sideways slide or a turn's arc error to grow; with
// the steering each is held, for a follower on either side and both directions.
#include <algorithm>
#include <cmath>
#include <optional>

#include <gtest/gtest.h>

#include "ideal_formation_plant.h"
#include "rcc/core/follower_velocity.h"
#include "rcc/core/formation_error.h"
#include "rcc/core/formation_steering.h"

namespace rcc::core {
namespace {

using testing::IdealFormationPlant;

constexpr double kTickS = 0.1;
constexpr double kLever = IdealFormationPlant::kLeverArmM;

/// A disturbance of the follower's motion: its wheels' scale error and a sideways creep.
struct Disturbance {
  double speed_scale = 1.0;     // the follower moves this times its command
  double creep_y_mps = 0.0;     // plus this sideways (rover frame), while moving
};

struct LoopResult {
  double peak_spacing_error_n = 0.0;   // |F_Y − F_Y0| of the follower
  double peak_follower_twist_nm = 0.0; // |E_D,F|
  double peak_leader_twist_nm = 0.0;   // |E_D,L|
  double final_heading_rad = 0.0;
  double final_spacing_m = 0.0;
};

class SteeringLoop {
 public:
  SteeringLoop(bool follower_right, bool steering) : plant_(follower_right), steering_on_(steering),
        side_(follower_right ? FollowerSide::kRight : FollowerSide::kLeft) {
    ControlConfig control;
    control.lateral_force_lever_arm_m = kLever;
    follower_.emplace(control);
    law_.emplace(control.steering);
    leader_ref_ = reference_from(plant_.leader_wrench(), kLever);
    follower_->capture_reference(plant_.follower_wrench());
  }
  IdealFormationPlant& plant() { return plant_; }

  /// A team drive (axis x) or crab (axis y) of `distance_m` at V_B, the leader open loop, the
  /// follower on the paper's law (and the steering when on).
  LoopResult translate(MotionAxis axis, double distance_m, const Disturbance& d) {
    const double vb = axis == MotionAxis::kDrive ? 0.024 : 0.015;
    const double dir = distance_m >= 0.0 ? 1.0 : -1.0;
    follower_->begin_motion(axis, dir > 0 ? Direction::kPositive : Direction::kNegative, side_, vb, 0.0);
    law_->begin();
    LoopResult out;
    const int ticks = static_cast<int>(std::abs(distance_m) / vb / kTickS);
    for (int i = 0; i < ticks; ++i) {
      const Wrench wf = plant_.follower_wrench();
      const double v = follower_->step(wf).velocity_mps;
      BodyVelocityCommand lead, follow;
      (axis == MotionAxis::kDrive ? lead.vx_mps : lead.vy_mps) = dir * vb;
      (axis == MotionAxis::kDrive ? follow.vx_mps : follow.vy_mps) = dir * v;
      steer(axis == MotionAxis::kDrive ? SteeredMotion::kDrive : SteeredMotion::kCrab, wf, follow);
      disturb(follow, d);
      plant_.advance(lead, follow, kTickS);
      record(out);
    }
    finish(out);
    return out;
  }

  /// A team turn by `angle_rad` about the beam's midpoint at the outer rover's V_B, both rovers
  /// on the same yaw rate open loop (the paper), the follower steered when on.
  LoopResult turn(double angle_rad, const Disturbance& d) {
    const double r = std::hypot(IdealFormationPlant::kReachM, IdealFormationPlant::kHalfSpacingM);
    const double w = (angle_rad >= 0.0 ? 1.0 : -1.0) * 0.024 / r;
    law_->begin();
    LoopResult out;
    const int ticks = static_cast<int>(std::abs(angle_rad / w) / kTickS);
    const double y_l = side_ == FollowerSide::kRight ? IdealFormationPlant::kHalfSpacingM
                                                     : -IdealFormationPlant::kHalfSpacingM;
    for (int i = 0; i < ticks; ++i) {
      BodyVelocityCommand lead{-w * y_l, w * -IdealFormationPlant::kReachM, w};
      BodyVelocityCommand follow{w * y_l, w * -IdealFormationPlant::kReachM, w};
      steer(SteeredMotion::kTurn, plant_.follower_wrench(), follow);
      disturb(follow, d);
      plant_.advance(lead, follow, kTickS);
      record(out);
    }
    finish(out);
    return out;
  }

 private:
  void steer(SteeredMotion motion, const Wrench& wf, BodyVelocityCommand& follow) {
    if (!steering_on_) return;
    SteeringInput in;
    in.motion = motion;
    in.side = side_;
    in.speed_mps = std::hypot(follow.vx_mps, follow.vy_mps);
    in.spacing_error_n = crab_error_n(wf, follower_->reference());
    in.drive_error_nm = drive_error_nm(wf, follower_->reference(), kLever);
    in.leader_drive_error_nm = drive_error_nm(plant_.leader_wrench(), leader_ref_, kLever);
    const SteeringStep s = law_->step(in);
    follow.vx_mps += s.dvx_mps;
    follow.vy_mps += s.dvy_mps;
    follow.yaw_rate_radps += s.dyaw_radps;
  }
  static void disturb(BodyVelocityCommand& v, const Disturbance& d) {
    v.vx_mps *= d.speed_scale;
    v.vy_mps = v.vy_mps * d.speed_scale + d.creep_y_mps;
    v.yaw_rate_radps *= d.speed_scale;
  }
  void record(LoopResult& out) {
    const Wrench wf = plant_.follower_wrench(), wl = plant_.leader_wrench();
    out.peak_spacing_error_n = std::max(out.peak_spacing_error_n, std::abs(crab_error_n(wf, follower_->reference())));
    out.peak_follower_twist_nm =
        std::max(out.peak_follower_twist_nm, std::abs(drive_error_nm(wf, follower_->reference(), kLever)));
    out.peak_leader_twist_nm = std::max(out.peak_leader_twist_nm, std::abs(drive_error_nm(wl, leader_ref_, kLever)));
  }
  void finish(LoopResult& out) {
    out.final_heading_rad = plant_.heading_difference_rad();
    out.final_spacing_m = plant_.spacing_error_m();
  }

  IdealFormationPlant plant_;
  bool steering_on_;
  FollowerSide side_;
  std::optional<FollowerVelocityController> follower_;
  std::optional<FormationSteering> law_;
  FormationReference leader_ref_;
};

constexpr double kHalfDegree = 0.5 * M_PI / 180.0;

TEST(SteeringLoopTest, AHeadingErrorIsSteeredOutOfADriveOnEitherSideAndDirection) {
  for (bool right : {true, false}) {
    for (double distance : {3.0, -3.0}) {
      SteeringLoop paper(right, false), steered(right, true);
      paper.plant().follower().yaw_rad += kHalfDegree;  // after the references: an error
      steered.plant().follower().yaw_rad += kHalfDegree;
      const LoopResult p = paper.translate(MotionAxis::kDrive, distance, {});
      const LoopResult s = steered.translate(MotionAxis::kDrive, distance, {});
      SCOPED_TRACE(::testing::Message() << (right ? "right" : "left") << " follower, " << distance << " m");
      EXPECT_GT(p.peak_spacing_error_n, 10.0) << "the paper's law leaves the heading error to load the beam";
      EXPECT_LT(s.peak_spacing_error_n, 0.25 * p.peak_spacing_error_n)
          << "steered " << s.peak_spacing_error_n << " N, paper " << p.peak_spacing_error_n << " N";
      EXPECT_LT(std::abs(s.final_heading_rad), 0.1 * kHalfDegree);
      EXPECT_LT(std::abs(s.final_spacing_m), 0.5e-3);
    }
  }
}

TEST(SteeringLoopTest, ASidewaysCreepIsHeldInADrive) {
  for (bool right : {true, false}) {
    SteeringLoop paper(right, false), steered(right, true);
    const Disturbance creep{1.0, 0.0005};  // 0.5 mm/s sideways, 2 % of V_B
    const LoopResult p = paper.translate(MotionAxis::kDrive, 3.0, creep);
    const LoopResult s = steered.translate(MotionAxis::kDrive, 3.0, creep);
    EXPECT_GT(p.peak_spacing_error_n, 50.0);
    EXPECT_LT(s.peak_spacing_error_n, 3.0);
    EXPECT_LT(std::abs(s.final_spacing_m), 0.5e-3) << "the integral removes the steady slide";
  }
}

TEST(SteeringLoopTest, AnAlongTrackOffsetIsSteeredOutOfACrab) {
  for (bool right : {true, false}) {
    for (double distance : {0.8, -0.8}) {
      SteeringLoop paper(right, false), steered(right, true);
      paper.plant().follower().x_m += 0.01;  // 1 cm ahead after the references
      steered.plant().follower().x_m += 0.01;
      const LoopResult p = paper.translate(MotionAxis::kCrab, distance, {});
      const LoopResult s = steered.translate(MotionAxis::kCrab, distance, {});
      SCOPED_TRACE(::testing::Message() << (right ? "right" : "left") << " follower, " << distance << " m");
      // The paper's crab law never sees the offset: its twist stays.
      EXPECT_GT(std::abs(p.peak_follower_twist_nm), 0.2);
      EXPECT_LT(s.peak_leader_twist_nm, p.peak_leader_twist_nm);
      const double paper_end = std::abs(paper.plant().follower().x_m - paper.plant().leader().x_m);
      const double steered_end = std::abs(steered.plant().follower().x_m - steered.plant().leader().x_m);
      EXPECT_LT(steered_end, 0.2 * paper_end) << "steered " << steered_end << " m, paper " << paper_end << " m";
    }
  }
}

TEST(SteeringLoopTest, ATurnsArcErrorIsHeldOnEitherSideAndDirection) {
  for (bool right : {true, false}) {
    for (double angle : {M_PI / 2, -M_PI / 2, M_PI, -M_PI}) {
      SteeringLoop paper(right, false), steered(right, true);
      const Disturbance fast{1.03, 0.0};  // the follower's wheels 3 % large
      const LoopResult p = paper.turn(angle, fast);
      const LoopResult s = steered.turn(angle, fast);
      SCOPED_TRACE(::testing::Message() << (right ? "right" : "left") << " follower, " << angle << " rad");
      EXPECT_GT(p.peak_leader_twist_nm, 2.0) << "open loop, the arc error twists the beam";
      EXPECT_LT(s.peak_leader_twist_nm, 0.5);
      EXPECT_LT(s.peak_spacing_error_n, 5.0);
      EXPECT_LT(std::abs(s.final_spacing_m), 1e-3);
    }
  }
}

}  // namespace
}  // namespace rcc::core
