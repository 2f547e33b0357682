// One rover's real-time stack (see rover_stack.h).
#include "rcc/executive/rover_stack.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "rcc/core/leader_pace.h"

namespace rcc::executive {
namespace {

constexpr double kTargetToleranceM = 1.0e-3;     // a drive/crab ends within 1 mm of its target
constexpr double kTargetToleranceRad = 1.0e-3;   // a turn within 0.06 deg
// A rover whose progress grew by more than this in one action tick is rolling (its wheels have
// reached the motion's steering angles: they roll only once steered, core/plant.h).
constexpr double kRollingStepM = 1.0e-5;
constexpr double kCreepFraction = 0.05;          // the profile never slows below 5 % of V_B short of the target

double sign_of(double value) { return value < 0.0 ? -1.0 : 1.0; }

/// A motion the steering law runs: velocity control on, the law steering (core/formation_steering.h).
bool steered(const MotionRequest& r) {
  return r.velocity_control && r.formation_law == core::FormationLaw::kSteering;
}

/// What this rover moves, signed: the team's distance (m) or angle (rad), or its own for an
/// independent kind; 0 for a kind that does not move the chassis.
double signed_target(const MotionRequest& r, core::RoverId id) {
  const auto i = static_cast<std::size_t>(id);
  switch (r.kind) {
    case MotionKind::kDrive:
    case MotionKind::kCrab: return r.distance_m;
    case MotionKind::kTurn: return r.angle_rad;
    case MotionKind::kIndependentDrive:
    case MotionKind::kIndependentCrab: return r.own_distance_m[i];
    case MotionKind::kIndependentTurn: return r.own_angle_rad[i];
    default: return 0.0;
  }
}

}  // namespace

FormationPlace formation_place(const BelievedGeometry& geometry, core::RoverId rover) {
  const BelievedRover& built = geometry.of(rover);
  // SRR carries the beam's left end (+y), SRR2K its right end (Fig. 1).
  const double half_spacing = geometry.beam.grasp_spacing_m() / 2.0;
  const double grasp_y = rover == core::RoverId::kSrr ? half_spacing : -half_spacing;
  FormationPlace place;
  place.x_m = -built.arm_reach_m;
  place.y_m = grasp_y - built.gripper_offset_y_m;
  place.side = rover == core::RoverId::kSrr ? core::FollowerSide::kLeft : core::FollowerSide::kRight;
  return place;
}

double team_turn_radius_m(const BelievedGeometry& geometry) {
  const FormationPlace a = formation_place(geometry, core::RoverId::kSrr);
  const FormationPlace b = formation_place(geometry, core::RoverId::kSrr2k);
  return std::max(std::hypot(a.x_m, a.y_m), std::hypot(b.x_m, b.y_m));
}

RoverStack::RoverStack(core::RoverId id, const config::RccConfig& config,
                       const BelievedGeometry& geometry)
    : id_(id),
      motion_config_(config.motion),
      action_period_s_(1.0 / config.timing.action_rate_hz),
      silence_timeout_s_(config.link.silence_timeout_s),
      place_(formation_place(geometry, id)),
      turn_radius_max_m_(team_turn_radius_m(geometry)),
      averager_(config.timing.ft_samples_per_action),
      safety_(config.safety),
      follower_(config.control),
      steering_(config.control.steering),
      settle_(config.control.steering.settle),
      pace_(config.control.steering.leader_pace),
      crab_heading_(config.control.steering.crab_heading),
      both_wrists_along_(config.control.steering.drive_along_both_wrists),
      first_step_mps_{config.control.drive.max_step_cmps * 0.01, config.control.crab.max_step_cmps * 0.01} {}

bool RoverStack::on_ft_sample(const core::Wrench& sample) noexcept {
  const bool was_tripped = safety_.tripped();
  const bool tripped_now = safety_.check(sample) && !was_tripped;
  if (averager_.add(sample)) tick_ready_ = true;
  if (tripped_now) {
    finished_ = true;
    moving_ = false;
    commanded_speed_ = 0.0;
  }
  return tripped_now;
}

bool RoverStack::on_ft_missing() noexcept {
  const bool was_tripped = safety_.tripped();
  const bool tripped_now = safety_.missing() && !was_tripped;
  if (tripped_now) {
    finished_ = true;
    moving_ = false;
    commanded_speed_ = 0.0;
  }
  return tripped_now;
}

void RoverStack::new_world() noexcept {
  averager_.reset();
  safety_.reset();
  tick_ready_ = false;
  tick_ = 0;
}

bool RoverStack::capture_reference() noexcept { return follower_.capture_reference(averager_.mean()); }

bool RoverStack::on_partner(bool partner_stopped, const char* partner, double partner_sent_s,
                            double now_s) noexcept {
  if (!active_ || finished_ || safety_.tripped()) return false;
  if (partner_stopped) {
    safety_.trip_partner_stopped(partner);
  } else if (role_ == Role::kLeader && now_s - partner_sent_s > silence_timeout_s_) {
    safety_.trip_link_silent(now_s - partner_sent_s, silence_timeout_s_, "follower");
  }
  return safety_.tripped();
}

void RoverStack::begin(int64_t motion_id, const core::WheelOdometry& odometry, bool relief) noexcept {
  if (relief) {
    safety_.allow_relief(averager_.mean());
  } else {
    safety_.end_relief();
  }
  motion_id_ = motion_id;
  active_ = true;
  moving_ = false;
  finished_ = false;
  decel_started_ = false;
  decel_start_s_ = 0.0;
  started_at_s_ = -1.0;
  start_odometry_ = odometry;
  progress_ = 0.0;
  last_progress_ = 0.0;
  rolling_ = false;
  profile_speed_ = 0.0;
  commanded_speed_ = 0.0;
  follower_.end_motion();
  steering_.begin();
  crab_heading_.begin(odometry.gyro_yaw_rad);
  settle_start_s_ = -1.0;
}

void RoverStack::end_motion() noexcept {
  active_ = false;
  moving_ = false;
  finished_ = true;
  commanded_speed_ = 0.0;
  follower_.end_motion();
}

double RoverStack::progress_along(const TeamAction& action,
                                  const core::WheelOdometry& odometry) const noexcept {
  const double dx = odometry.x_m - start_odometry_.x_m;
  const double dy = odometry.y_m - start_odometry_.y_m;
  const double c = std::cos(start_odometry_.yaw_rad);
  const double s = std::sin(start_odometry_.yaw_rad);
  const MotionRequest& r = action.request;
  const double sign = sign_of(signed_target(r, id_));
  switch (r.kind) {
    case MotionKind::kDrive:
    case MotionKind::kIndependentDrive:
      return sign * (dx * c + dy * s);
    case MotionKind::kCrab:
    case MotionKind::kIndependentCrab:
      return sign * (-dx * s + dy * c);
    case MotionKind::kTurn:
    case MotionKind::kIndependentTurn:
      return sign * std::remainder(odometry.yaw_rad - start_odometry_.yaw_rad, 2.0 * M_PI);
    default:
      return 0.0;
  }
}

double RoverStack::target_of(const TeamAction& action) const noexcept {
  return std::abs(signed_target(action.request, id_));
}

RoverMode RoverStack::mode_of(const TeamAction& action) const noexcept {
  switch (action.request.kind) {
    case MotionKind::kDrive: return RoverMode::kDrive;
    case MotionKind::kCrab: return RoverMode::kCrab;
    case MotionKind::kTurn: return RoverMode::kTurn;
    case MotionKind::kIndependentDrive: return RoverMode::kIndependentDrive;
    case MotionKind::kIndependentCrab: return RoverMode::kIndependentCrab;
    case MotionKind::kIndependentTurn: return RoverMode::kIndependentTurn;
    case MotionKind::kArm: return RoverMode::kArm;
    default: return RoverMode::kIdle;
  }
}

double RoverStack::profile_speed(double remaining, double max_speed, double accel) noexcept {
  const double stopping = std::sqrt(2.0 * accel * std::max(remaining, 0.0));
  const double ramp = profile_speed_ + accel * action_period_s_;
  double speed = std::min({max_speed, ramp, stopping});
  speed = std::max(speed, std::min(kCreepFraction * max_speed, stopping));
  profile_speed_ = speed;
  return speed;
}

core::BodyVelocityCommand RoverStack::on_action_tick(double now_s, const core::WheelOdometry& odometry,
                                                     const TeamAction* action,
                                                     RoverStatusRecord* status) noexcept {
  ++tick_;
  tick_ready_ = false;
  TickPlan plan;
  const bool usable = active_ && action != nullptr && action->motion_id == motion_id_;
  if (usable) {
    plan = follow(now_s, odometry, *action);
  } else if (active_) {
    plan.mode = RoverMode::kWaitingStart;
  }
  if (status != nullptr) fill_status(plan, *status);
  last_progress_ = progress_;
  return plan.command;
}

RoverStack::TickPlan RoverStack::follow(double now_s, const core::WheelOdometry& odometry,
                                        const TeamAction& action) noexcept {
  TickPlan plan;
  const MotionRequest& r = action.request;
  plan.mode = mode_of(action);
  progress_ = progress_along(action, odometry);
  if (std::abs(progress_ - last_progress_) > kRollingStepM) rolling_ = true;
  const double remaining = target_of(action) - progress_;
  const bool formation_move = r.kind == MotionKind::kDrive || r.kind == MotionKind::kCrab;
  const bool leader = role_ == Role::kLeader;
  const double start_at = leader && formation_move ? leader_start_s(action) : action.sync_time_s;

  if (!leader && !safety_.tripped() && !finished_ && now_s - action.sent_s > silence_timeout_s_) {
    safety_.trip_link_silent(now_s - action.sent_s, silence_timeout_s_);  // stale action: stop
  }
  if (safety_.tripped()) {
    finished_ = true;
    plan.mode = RoverMode::kStopped;
  } else if (finished_) {
    plan.mode = RoverMode::kStopped;
  } else if (!leader && action.leader_done && !is_independent(r.kind)) {
    if (!settle(now_s, action, plan)) {
      finished_ = true;  // the leader reached its target: stop with it (a turn: once settled)
      plan.mode = RoverMode::kStopped;
    }
  } else if (r.kind == MotionKind::kArm) {
    const double lift_error = std::abs(odometry.arm_position_m[0] - r.arm.lift_m);
    const double extend_error = std::abs(odometry.arm_position_m[1] - r.arm.extend_m);
    if (!r.rovers.has(id_) ||
        (lift_error < motion_config_.arm_tolerance_m && extend_error < motion_config_.arm_tolerance_m)) {
      finished_ = true;
    }
  } else if (now_s + 1e-9 < start_at) {
    plan.mode = RoverMode::kWaitingStart;
  } else {
    plan.command = move(now_s, action, remaining, plan);
    steer(action, plan.command);
    hold_crab_heading(action, odometry, plan.command);
  }
  if (finished_ || safety_.tripped()) {
    plan.command = core::BodyVelocityCommand{};
    commanded_speed_ = 0.0;
  }
  return plan;
}

core::BodyVelocityCommand RoverStack::move(double now_s, const TeamAction& action, double remaining,
                                           TickPlan& plan) noexcept {
  const MotionRequest& r = action.request;
  if (!moving_) {
    moving_ = true;
    started_at_s_ = now_s;
  }
  const bool turn = r.kind == MotionKind::kTurn || r.kind == MotionKind::kIndependentTurn;
  const double max_speed = turn ? r.base_speed_mps / turn_radius_max_m_ : r.base_speed_mps;
  const double accel = turn ? motion_config_.accel_mps2 / turn_radius_max_m_ : motion_config_.accel_mps2;
  const double tolerance = turn ? kTargetToleranceRad : kTargetToleranceM;
  plan.base_speed = max_speed;
  const bool leader = role_ == Role::kLeader;
  const bool formation_move = r.kind == MotionKind::kDrive || r.kind == MotionKind::kCrab;
  const bool closed_loop = !leader && formation_move && r.velocity_control;
  const bool leaders_arc = !leader && r.kind == MotionKind::kTurn && steered(r);
  double speed = 0.0;
  if (closed_loop) {
    speed = follower_speed(action, plan.pi);
  } else if (leaders_arc) {
    speed = std::isfinite(action.leader_speed) ? std::clamp(action.leader_speed, 0.0, max_speed) : 0.0;
  } else if (remaining <= tolerance) {
    finished_ = true;
    speed = 0.0;
  } else {
    const bool was_decelerating = decel_started_;
    const double cap = leader ? leader_pace(r) * max_speed : max_speed;
    speed = profile_speed(remaining, cap, accel);
    if (!was_decelerating && leader && speed < cap - 1e-12 && std::sqrt(2.0 * accel * remaining) < cap) {
      decel_started_ = true;
      decel_start_s_ = now_s;
    }
  }
  if (finished_) speed = 0.0;
  commanded_speed_ = speed;
  return body_command(r, sign_of(signed_target(r, id_)), speed);
}

double RoverStack::leader_pace(const MotionRequest& r) const noexcept {
  // Drives and team turns only: a crab's leader wrist carries the crab's own lateral load
  // (T_FY of a spacing the crab law is still closing), which no waiting relieves.
  const bool paced = r.kind == MotionKind::kDrive || r.kind == MotionKind::kTurn;
  if (!paced || !steered(r)) return 1.0;
  const double own = core::drive_error_nm(averager_.mean(), follower_.reference(), follower_.lever_arm_m());
  return core::leader_pace_fraction(own, pace_);
}

bool RoverStack::along_track_law(const MotionRequest& r, double leader_drive_error_nm) const noexcept {
  return r.kind == MotionKind::kDrive && steered(r) && both_wrists_along_ && std::isfinite(leader_drive_error_nm);
}

double RoverStack::leader_start_s(const TeamAction& action) noexcept {
  const MotionRequest& r = action.request;
  if (!steered(r)) {
    return action.sync_time_s + r.leader_delay_s;  // the paper's law: on the clock (§3.2.2)
  }
  // Not before the follower rolls either: +inf (wait) until its notice says so.
  if (std::isnan(action.follower_rolling_s)) return std::numeric_limits<double>::infinity();
  return std::max(action.sync_time_s + r.leader_delay_s, action.follower_rolling_s);
}

double RoverStack::follower_speed(const TeamAction& action, core::PiStep& pi) noexcept {
  const MotionRequest& r = action.request;
  if (!rolling_) {
    // The wheels are still steering to this motion's direction. Eq. 4 and 7 wait for them:
    // run now, the rate limit would ramp V against wheels that cannot roll yet and release
    // that speed at once when they do (wind-up: a follower that starts at 3.5·V_B into a
    // residual strain and trips the F_Y limit before the leader moves). The first step from
    // rest, ΔV_MAX, is commanded so that the wheels steer; the law starts when they roll.
    return std::min(r.base_speed_mps, first_step_mps_[r.kind == MotionKind::kDrive ? 0 : 1]);
  }
  if (!follower_.in_motion()) {
    const core::MotionAxis axis =
        r.kind == MotionKind::kDrive ? core::MotionAxis::kDrive : core::MotionAxis::kCrab;
    const core::Direction direction =
        r.distance_m >= 0.0 ? core::Direction::kPositive : core::Direction::kNegative;
    follower_.begin_motion(axis, direction, place_.side, r.base_speed_mps, commanded_speed_);
  }
  const core::Wrench& mean = averager_.mean();
  if (along_track_law(r, action.leader_drive_error_nm)) {
    const double own = core::drive_error_nm(mean, follower_.reference(), follower_.lever_arm_m());
    pi = follower_.step_on_drive_error(mean, core::along_error_nm(own, action.leader_drive_error_nm));
  } else {
    pi = follower_.step(mean);
  }
  return pi.velocity_mps;
}

bool RoverStack::settle(double now_s, const TeamAction& action, TickPlan& plan) noexcept {
  const MotionRequest& r = action.request;
  if (r.kind != MotionKind::kTurn || !steered(r) || !settle_.follows(r.angle_rad)) {
    return false;
  }
  if (settle_start_s_ < 0.0) {
    settle_start_s_ = now_s;
    settle_.begin();
  }
  if (now_s - settle_start_s_ > settle_.duration_max_s()) return false;
  const core::Wrench& mean = averager_.mean();
  const double own = core::drive_error_nm(mean, follower_.reference(), follower_.lever_arm_m());
  const double along = core::along_error_nm(own, action.leader_drive_error_nm);
  const core::SettleStep step = settle_.step(place_.side, along, core::crab_error_n(mean, follower_.reference()));
  if (step.settled) return false;
  plan.mode = RoverMode::kTurn;
  plan.command = core::BodyVelocityCommand{};
  plan.command.vx_mps = step.vx_mps;
  plan.command.vy_mps = step.vy_mps;
  commanded_speed_ = std::hypot(step.vx_mps, step.vy_mps);
  return true;
}

void RoverStack::steer(const TeamAction& action, core::BodyVelocityCommand& command) noexcept {
  const MotionRequest& r = action.request;
  if (role_ == Role::kLeader || !steered(r)) return;
  core::SteeringInput in;
  switch (r.kind) {
    case MotionKind::kDrive: in.motion = core::SteeredMotion::kDrive; break;
    case MotionKind::kCrab: in.motion = core::SteeredMotion::kCrab; break;
    case MotionKind::kTurn: in.motion = core::SteeredMotion::kTurn; break;
    default: return;
  }
  const core::Wrench& mean = averager_.mean();
  in.side = place_.side;
  in.speed_mps = std::hypot(command.vx_mps, command.vy_mps);
  in.spacing_error_n = core::crab_error_n(mean, follower_.reference());
  in.drive_error_nm = core::drive_error_nm(mean, follower_.reference(), follower_.lever_arm_m());
  in.leader_drive_error_nm = action.leader_drive_error_nm;
  const core::SteeringStep step = steering_.step(in);
  command.vx_mps += step.dvx_mps;
  command.vy_mps += step.dvy_mps;
  command.yaw_rate_radps += step.dyaw_radps;
}

void RoverStack::hold_crab_heading(const TeamAction& action, const core::WheelOdometry& odometry,
                                   core::BodyVelocityCommand& command) noexcept {
  const MotionRequest& r = action.request;
  if (r.kind != MotionKind::kCrab || !steered(r)) return;
  const double speed = std::hypot(command.vx_mps, command.vy_mps);
  command.yaw_rate_radps += crab_heading_.yaw_rate_radps(odometry.gyro_yaw_rad, speed);
}

core::BodyVelocityCommand RoverStack::body_command(const MotionRequest& r, double direction,
                                                   double speed) const noexcept {
  core::BodyVelocityCommand command;
  switch (r.kind) {
    case MotionKind::kDrive:
    case MotionKind::kIndependentDrive:
      command.vx_mps = direction * speed;
      break;
    case MotionKind::kCrab:
    case MotionKind::kIndependentCrab:
      command.vy_mps = direction * speed;
      break;
    case MotionKind::kTurn: {
      // v = w z x (p - c): the chassis moves on a circle about the team centre.
      const double w = direction * speed;
      command.vx_mps = -w * place_.y_m;
      command.vy_mps = w * place_.x_m;
      command.yaw_rate_radps = w;
      break;
    }
    case MotionKind::kIndependentTurn:  // about the chassis' own centre: a point turn
      command.yaw_rate_radps = direction * speed;
      break;
    default:
      break;
  }
  return command;
}

void RoverStack::fill_status(const TickPlan& plan, RoverStatusRecord& status) const noexcept {
  const core::PiStep& pi = plan.pi;
  status.rover = static_cast<int8_t>(id_);
  status.role = role_;
  status.mode = safety_.tripped() ? RoverMode::kStopped : plan.mode;
  status.tick = tick_;
  status.base_velocity_mps = plan.base_speed;
  status.commanded_velocity_mps = commanded_speed_;
  status.actual_velocity_mps = (progress_ - last_progress_) / action_period_s_;
  status.pi_error = pi.status == core::PiStatus::kNotInMotion ? 0.0 : pi.error;
  status.pi_integral = pi.integral;
  status.pi_output_mps = pi.status == core::PiStatus::kUpdated ? pi.unlimited_mps - plan.base_speed : 0.0;
  status.mean = WrenchValues::of(averager_.mean());
  status.reference_force_y_n = follower_.reference().force_y0_n;
  status.reference_torque_z_nm = follower_.reference().torque_z0_nm;
  status.odometry_m = progress_;
  status.tripped = safety_.tripped();
  status.stop = safety_.reason();
}

}  // namespace rcc::executive
