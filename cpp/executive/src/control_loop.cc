// The executive's fixed-rate loop (see control_loop.h).
#include "rcc/executive/control_loop.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <thread>

#include "rcc/core/fault_port.h"
#include "rcc/executive/motion_end.h"

namespace rcc::executive {
namespace {

constexpr double kStopSettleS = 0.5;  // wheels at zero this long before the world freezes

}  // namespace

ControlLoop::ControlLoop(core::Plant& plant, const config::RccConfig& config,
                         const BelievedGeometry& geometry, uint64_t world_seed, Telemetry& telemetry)
    : plant_(&plant),
      config_(config),
      geometry_(geometry),
      telemetry_(telemetry),
      dt_s_(config.timing.physics_dt_s),
      steps_per_sample_(config.timing.physics_steps_per_ft_sample()),
      stacks_{RoverStack(core::RoverId::kSrr, config, geometry),
              RoverStack(core::RoverId::kSrr2k, config, geometry)},
      link_(config.link, world_seed),
      notices_(config.link, world_seed),
      faults_(config.faults, world_seed),
      action_tick_(config) {
  set_leader(config.formation.leader == "srr2k" ? core::RoverId::kSrr2k : core::RoverId::kSrr);
}

void ControlLoop::rebind_plant(core::Plant& plant, uint64_t seed) {
  plant_ = &plant;
  link_ = InterRoverLink(config_.link, seed);
  notices_ = FollowerNoticeLink(config_.link, seed);
  faults_.new_world(seed);
  steps_ = 0;
  samples_ = 0;
  ticks_ = 0;
  for (auto& stack : stacks_) stack.new_world();
  wrench_batches_.clear();
}

void ControlLoop::set_leader(core::RoverId leader) noexcept {
  leader_ = leader;
  stacks_[static_cast<int>(leader)].set_role(Role::kLeader);
  stacks_[static_cast<int>(partner_of(leader))].set_role(Role::kFollower);
}

int64_t ControlLoop::utime() const noexcept { return to_utime(plant_->time_s()); }

void ControlLoop::physics_step() noexcept {
  plant_->step(dt_s_);
  ++steps_;
}

void ControlLoop::apply_wheel_slip() const {
  core::FaultPort* port = plant_->fault_port();
  if (port == nullptr) return;
  for (int i = 0; i < faults_.size(); ++i) {
    const core::FaultSpec& f = faults_.at(i);
    if (f.kind != core::FaultKind::kWheelSlip) continue;
    port->set_traction_scale(static_cast<core::RoverId>(f.rover), f.magnitude, f.start_s,
                             f.start_s + f.duration_s);
  }
}

void ControlLoop::settle_and_capture(double duration_s) {
  for (int r = 0; r < core::kRoverCount; ++r) {
    plant_->command_body_velocity(static_cast<core::RoverId>(r), core::BodyVelocityCommand{});
  }
  const int64_t steps = std::max<int64_t>(
      static_cast<int64_t>(std::ceil(duration_s / dt_s_)),
      static_cast<int64_t>(steps_per_sample_) * config_.timing.ft_samples_per_action);
  for (int64_t i = 0; i < steps; ++i) {
    physics_step();
    if (steps_ % steps_per_sample_ != 0) continue;
    for (auto& stack : stacks_) stack.on_ft_sample(plant_->read_wrench(stack.id()));
  }
  for (auto& stack : stacks_) {
    stack.capture_reference();
    stack.reset_safety();  // a settling spike is not a formation failure
  }
}

void ControlLoop::reposition(core::RoverId rover, double dx_m, double dy_m) {
  constexpr double kSpeedMps = 0.01;
  constexpr double kSettleS = 1.0;
  const double distance = std::hypot(dx_m, dy_m);
  core::BodyVelocityCommand move;
  if (distance > 0.0) {
    move.vx_mps = kSpeedMps * dx_m / distance;
    move.vy_mps = kSpeedMps * dy_m / distance;
  }
  const int64_t move_steps = static_cast<int64_t>(std::llround(distance / kSpeedMps / dt_s_));
  const int64_t settle_steps = static_cast<int64_t>(std::llround(kSettleS / dt_s_));
  plant_->command_body_velocity(rover, move);
  plant_->command_body_velocity(partner_of(rover), core::BodyVelocityCommand{});
  for (int64_t i = 0; i < move_steps + settle_steps; ++i) {
    if (i == move_steps) plant_->command_body_velocity(rover, core::BodyVelocityCommand{});
    physics_step();
    if (steps_ % steps_per_sample_ != 0) continue;
    for (auto& stack : stacks_) stack.on_ft_sample(plant_->read_wrench(stack.id()));
  }
  for (auto& stack : stacks_) stack.reset_safety();
}

bool ControlLoop::watchdog_expired(const Interrupts& interrupts) const noexcept {
  const int64_t last = interrupts.supervisor_heartbeat_ns.load(std::memory_order_relaxed);
  const int64_t now = std::chrono::duration_cast<std::chrono::nanoseconds>(
                          std::chrono::steady_clock::now().time_since_epoch())
                          .count();
  return last == 0 || static_cast<double>(now - last) * 1e-9 > interrupts.watchdog_timeout_s;
}

bool ControlLoop::wait_for_supervisor(Lockstep& lockstep, const Interrupts& interrupts) const noexcept {
  const int64_t step_us = std::llround(config_.timing.ft_period_s() * 1e6);
  while (true) {
    const int64_t wall_ns = std::chrono::duration_cast<std::chrono::nanoseconds>(
                                std::chrono::steady_clock::now().time_since_epoch())
                                .count();
    switch (lockstep.gate(wall_ns, step_us)) {
      case Lockstep::Gate::kRun: return false;
      case Lockstep::Gate::kDead: return true;
      case Lockstep::Gate::kWait: break;
    }
    if (interrupts.shutdown.load() || interrupts.stop.load()) return false;
    std::this_thread::sleep_for(std::chrono::microseconds(50));
  }
}

double ControlLoop::nominal_duration_s(const MotionRequest& r) const {
  const double v = std::max(r.base_speed_mps, 1e-3);
  const double a = config_.motion.accel_mps2;
  switch (r.kind) {
    case MotionKind::kDrive:
    case MotionKind::kCrab:
      return std::abs(r.distance_m) / v + v / a + r.leader_delay_s;
    case MotionKind::kIndependentDrive:
    case MotionKind::kIndependentCrab:
      return std::max(std::abs(r.own_distance_m[0]), std::abs(r.own_distance_m[1])) / v + v / a;
    case MotionKind::kTurn:
      return std::abs(r.angle_rad) * team_turn_radius_m(geometry_) / v + v / a;
    case MotionKind::kIndependentTurn:  // at the team turn's yaw rate (rover_stack.cc)
      return std::max(std::abs(r.own_angle_rad[0]), std::abs(r.own_angle_rad[1])) *
                 team_turn_radius_m(geometry_) / v + v / a;
    case MotionKind::kArm:
      return config_.motion.arm_timeout_s / config_.motion.motion_timeout_factor;
    default:
      return 0.0;
  }
}

MotionOutcome ControlLoop::run(const MotionRequest& request, Interrupts& interrupts, Pacer* pacer,
                               Lockstep& lockstep) {
  MotionState motion = begin_motion(request, pacer, lockstep);
  Team rovers = team();
  TeamRadio radio{link_, notices_};
  const int samples_per_tick = config_.timing.ft_samples_per_action;
  publish_truth();  // the world as the motion starts (and as it ends, publish_tick)
  while (true) {
    physics_step();
    if (steps_ % steps_per_sample_ != 0) continue;
    ++samples_;
    const double now = plant_->time_s();
    abort_if_due(now);
    const bool closes_tick = samples_ % samples_per_tick == 0;
    sample_ft(rovers, faults_, FtPeriod{samples_, now, closes_tick, ticks_},
              FtSinks{wrench_batches_, config_.motion.telemetry, statistics_, motion.outcome});
    keep_pace(motion, interrupts, pacer, lockstep, now);
    if (!closes_tick) continue;
    ++ticks_;
    if (motion.end_time_s < 0.0) {
      action_tick_.run(rovers, radio, faults_, leader_, now, ticks_, statistics_, motion);
      judge_end(motion, interrupts, lockstep, now);
    }
    if (publish_tick(motion, now)) break;
  }
  return finish_motion(request, motion);
}

MotionState ControlLoop::begin_motion(const MotionRequest& request, Pacer* pacer, Lockstep& lockstep) {
  MotionState motion;
  ++motion_id_;
  link_.clear();
  notices_.clear();
  apply_wheel_slip();
  statistics_.clear();
  for (auto& stack : stacks_) {
    stack.reset_safety();
    stack.begin(motion_id_, plant_->odometry(stack.id()), request.relief);
  }
  if (request.kind == MotionKind::kArm) {
    for (auto& stack : stacks_) {
      if (request.rovers.has(stack.id())) plant_->command_arm(stack.id(), request.arm);
    }
  }
  TeamAction& action = motion.action;
  action.motion_id = motion_id_;
  action.request = request;
  action.sync_time_s = plant_->time_s();
  motion.outcome.start_time_s = action.sync_time_s;
  motion.deadline_s = action.sync_time_s +
                      config_.motion.motion_timeout_factor * nominal_duration_s(request) +
                      config_.motion.motion_timeout_margin_s;
  if (pacer != nullptr) pacer->restart();
  motion.lockstepped = pacer == nullptr;
  // The command that started this motion acknowledged the world's time (it was frozen since).
  lockstep.restart(utime(), std::chrono::duration_cast<std::chrono::nanoseconds>(
                                std::chrono::steady_clock::now().time_since_epoch())
                                .count());
  return motion;
}

void ControlLoop::abort_if_due(double now_s) const noexcept {
  if (!faults_.abort_due(now_s)) return;
  std::fprintf(stderr, "rcc-executive: injected fault executive_abort at %.3f s of simulated time\n", now_s);
  std::abort();
}

void ControlLoop::keep_pace(MotionState& motion, const Interrupts& interrupts, Pacer* pacer,
                            Lockstep& lockstep, double now_s) noexcept {
  if (pacer != nullptr) pacer->wait();
  lockstep.set_world(to_utime(now_s));
  if (!motion.lockstepped || motion.supervisor_dead || motion.end_time_s >= 0.0) return;
  motion.supervisor_dead = wait_for_supervisor(lockstep, interrupts);
  if (motion.supervisor_dead) {  // stop at once, not at the next action tick (it records the failure)
    Team rovers = team();
    stop_both(rovers);
  }
}

void ControlLoop::judge_end(MotionState& motion, const Interrupts& interrupts, const Lockstep& lockstep,
                            double now_s) noexcept {
  MotionEndInputs in;
  in.shutdown = interrupts.shutdown.load();
  in.stop_command = interrupts.stop.load();
  in.lockstepped = motion.lockstepped;
  in.supervisor_dead = motion.supervisor_dead;
  in.lockstep_expired = motion.lockstepped && lockstep.expired();
  in.heartbeat_silent = !motion.lockstepped && watchdog_expired(interrupts);
  in.both_done = motion.done[0] && motion.done[1];
  in.now_s = now_s;
  in.deadline_s = motion.deadline_s;
  in.liveness_timeout_s = lockstep.liveness_timeout_s();
  in.watchdog_timeout_s = interrupts.watchdog_timeout_s;
  const MotionEnd end = judge_motion_end(in);
  if (!end.ended) return;
  if (end.failure != MotionFailure::kNone) {
    motion.outcome.status = end.status;
    motion.outcome.failure = end.failure;
    std::snprintf(motion.outcome.reason, sizeof motion.outcome.reason, "%s", end.reason);
  }
  motion.end_time_s = now_s;
  Team rovers = team();
  stop_both(rovers);
}

bool ControlLoop::publish_tick(const MotionState& motion, double now_s) noexcept {
  const bool last_tick = motion.end_time_s >= 0.0 && now_s >= motion.end_time_s + kStopSettleS;
  const int every = config_.motion.truth_every_ticks;
  const bool truth_now = last_tick || (every > 0 && ticks_ % every == 0);
  if (truth_now) publish_truth();
  // Wake the I/O thread only when this tick left records for it (a quiet campaign executive
  // pushes none on most ticks: no eventfd write on the control path then).
  if (truth_now || config_.motion.telemetry) telemetry_.pushed();
  return last_tick;
}

MotionOutcome ControlLoop::finish_motion(const MotionRequest& request, MotionState& motion) {
  MotionOutcome& outcome = motion.outcome;
  for (int r = 0; r < core::kRoverCount; ++r) {
    RoverStack& stack = stacks_[static_cast<std::size_t>(r)];
    outcome.achieved_m[static_cast<std::size_t>(r)] = stack.progress();
    outcome.gyro_yaw_change_rad[static_cast<std::size_t>(r)] =
        plant_->odometry(stack.id()).gyro_yaw_rad - stack.start_odometry().gyro_yaw_rad;
    stack.end_motion();
  }
  if (request.kind == MotionKind::kTurn) {
    outcome.achieved_angle_rad = (request.angle_rad < 0 ? -1.0 : 1.0) *
                                 stacks_[static_cast<int>(leader_)].progress();
  }
  outcome.end_time_s = motion.end_time_s;
  if (outcome.first_tripped_rover >= 0 && outcome.failure == MotionFailure::kNone) {
    const RoverStack& first = stacks_[static_cast<std::size_t>(outcome.first_tripped_rover)];
    outcome.status = MotionStatus::kFailed;
    outcome.failure = MotionFailure::kSafetyStop;
    const std::string what = core::describe(first.trip());
    std::snprintf(outcome.reason, sizeof outcome.reason, "%s tripped first: %s",
                  core::rover_name(first.id()), what.c_str());
  }
  const RoverStack& lead = stacks_[static_cast<int>(leader_)];
  const double leader_start = lead.start_time_s() >= 0.0 ? lead.start_time_s() : outcome.start_time_s;
  double window_end = motion.leader_decel_s >= 0.0 ? motion.leader_decel_s : motion.end_time_s;
  if (outcome.first_tripped_rover >= 0) window_end = std::min(window_end, outcome.first_trip_time_s);
  outcome.stats = statistics_.finish(leader_start + config_.motion.stats_settle_time_s, window_end);
  return outcome;
}

void ControlLoop::publish_truth() noexcept {
  // Truth is for SIM_TRUTH only (tests, plots); the plant's snapshot allocates, at the truth rate.
  const core::PlantTruth truth = plant_->truth();
  TruthRecord record{};
  record.utime = to_utime(truth.time_s);
  record.step = steps_;
  int n = 0;
  auto add = [&](const char* name, const core::Pose3& pose, const Eigen::Vector3d& v,
                 const Eigen::Vector3d& w, bool seated = false) {
    if (n >= TruthRecord::kMaxBodies) return;
    std::snprintf(record.names[static_cast<std::size_t>(n)].data(), 24, "%s", name);
    record.position_m[static_cast<std::size_t>(n)] = to_vec3(pose.position_m);
    const auto& q = pose.orientation;
    record.quaternion_wxyz[static_cast<std::size_t>(n)] = {q.w(), q.x(), q.y(), q.z()};
    record.linear_velocity_mps[static_cast<std::size_t>(n)] = to_vec3(v);
    record.angular_velocity_radps[static_cast<std::size_t>(n)] = to_vec3(w);
    record.seated[static_cast<std::size_t>(n)] = seated;
    ++n;
  };
  for (int r = 0; r < core::kRoverCount; ++r) {
    const core::RoverTruth& rover = truth.rovers[static_cast<std::size_t>(r)];
    add(r == 0 ? "srr/chassis" : "srr2k/chassis", rover.chassis, rover.linear_velocity_mps,
        rover.angular_velocity_radps);
    add(r == 0 ? "srr/gripper" : "srr2k/gripper", rover.gripper, Eigen::Vector3d::Zero(),
        Eigen::Vector3d::Zero());
  }
  for (const core::BeamState& beam : truth.beams) {
    char name[24];
    std::snprintf(name, sizeof name, "beam%d/%s", beam.id, beam.where.c_str());
    add(name, beam.pose, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), beam.seated);
  }
  record.n_bodies = n;
  record.contact_episodes = static_cast<int>(truth.contacts.size());
  const int first = std::max(0, record.contact_episodes - TruthRecord::kMaxContacts);
  record.n_contacts = record.contact_episodes - first;
  for (int i = 0; i < record.n_contacts; ++i) {
    const core::ContactEpisodeTruth& e = truth.contacts[static_cast<std::size_t>(first + i)];
    const auto k = static_cast<std::size_t>(i);
    std::snprintf(record.contact_pairs[k].data(), 48, "%s|%s", e.body.c_str(), e.other.c_str());
    record.contact_start_s[k] = e.start_s;
    record.contact_peak_force_n[k] = e.peak_force_n;
  }
  telemetry_.truth.try_push(record);
}

}  // namespace rcc::executive
