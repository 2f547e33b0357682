// The executive's fixed-rate loop (see control_loop.h).
#include "rcc/executive/control_loop.h"

#include <algorithm>
#include <chrono>
#include <thread>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "rcc/core/fault_port.h"
#include "rcc/core/formation_error.h"

namespace rcc::executive {
namespace {

constexpr double kRestSpeedMps = 0.002;
constexpr int kRestTicks = 10;
constexpr double kStopSettleS = 0.5;          // wheels at zero this long before the world freezes
constexpr std::size_t kMaxStatTicks = 200000;  // 5.5 h of action ticks at 10 Hz

core::RoverId other(core::RoverId id) {
  return id == core::RoverId::kSrr ? core::RoverId::kSrr2k : core::RoverId::kSrr;
}

int64_t to_utime(double t_s) { return static_cast<int64_t>(std::llround(t_s * 1e6)); }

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
      faults_(config.faults, world_seed) {
  set_leader(config.formation.leader == "srr2k" ? core::RoverId::kSrr2k : core::RoverId::kSrr);
  for (auto& samples : tick_samples_) samples.reserve(kMaxStatTicks);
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
  for (auto& batch : wrench_batches_) batch.n = 0;
}

void ControlLoop::set_leader(core::RoverId leader) noexcept {
  leader_ = leader;
  stacks_[static_cast<int>(leader)].set_role(Role::kLeader);
  stacks_[static_cast<int>(other(leader))].set_role(Role::kFollower);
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
  plant_->command_body_velocity(other(rover), core::BodyVelocityCommand{});
  for (int64_t i = 0; i < move_steps + settle_steps; ++i) {
    if (i == move_steps) plant_->command_body_velocity(rover, core::BodyVelocityCommand{});
    physics_step();
    if (steps_ % steps_per_sample_ != 0) continue;
    for (auto& stack : stacks_) stack.on_ft_sample(plant_->read_wrench(stack.id()));
  }
  for (auto& stack : stacks_) stack.reset_safety();
}

void ControlLoop::record_wrench(int rover, double now_s, const core::Wrench& sample,
                                bool flush) noexcept {
  WrenchBatchRecord& batch = wrench_batches_[static_cast<std::size_t>(rover)];
  if (batch.n == 0) {
    batch.rover = static_cast<int8_t>(rover);
    batch.first_sample_index = samples_;
  }
  const auto i = static_cast<std::size_t>(batch.n);
  batch.utime[i] = to_utime(now_s);
  batch.wrench[i] = WrenchValues::of(sample);
  batch.saturated[i] = false;
  ++batch.n;
  if (flush || batch.n == WrenchBatchRecord::kMaxSamples) {
    if (config_.motion.telemetry) telemetry_.wrenches.try_push(batch);
    batch.n = 0;
  }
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
  telemetry_.truth.try_push(record);
}

void ControlLoop::finish_stats(MotionOutcome& outcome, double window_start_s,
                               double window_end_s) const {
  for (int r = 0; r < core::kRoverCount; ++r) {
    WrenchStats stats;
    stats.window_start_s = window_start_s;
    stats.window_end_s = window_end_s;
    double sum_t = 0, sum_tt = 0, sum_f = 0, sum_ff = 0, sum_e = 0, sum_ee = 0;
    RawSums raw;
    for (const TickSample& s : tick_samples_[static_cast<std::size_t>(r)]) {
      if (s.time_s < window_start_s || s.time_s > window_end_s) continue;
      ++stats.samples;
      sum_t += s.torque_z_nm;
      sum_tt += s.torque_z_nm * s.torque_z_nm;
      sum_f += s.force_y_n;
      sum_ff += s.force_y_n * s.force_y_n;
      sum_e += s.drive_error_nm;
      sum_ee += s.drive_error_nm * s.drive_error_nm;
      raw += s.raw;
    }
    // Sample standard deviation (n - 1), as a table of mean ± σ reports.
    auto sample_std = [](double n, double sum, double sum_sq) {
      const double mean = sum / n;
      return std::sqrt(std::max(0.0, (sum_sq - n * mean * mean) / std::max(1.0, n - 1.0)));
    };
    if (raw.n > 0) {
      stats.raw_samples = raw.n;
      stats.torque_z_raw_std_nm = sample_std(static_cast<double>(raw.n), raw.torque_z, raw.torque_z_sq);
      stats.force_y_raw_std_n = sample_std(static_cast<double>(raw.n), raw.force_y, raw.force_y_sq);
    }
    if (stats.samples > 0) {
      const double n = static_cast<double>(stats.samples);
      stats.torque_z_mean_nm = sum_t / n;
      stats.force_y_mean_n = sum_f / n;
      stats.torque_z_std_nm = sample_std(n, sum_t, sum_tt);
      stats.force_y_std_n = sample_std(n, sum_f, sum_ff);
      stats.drive_error_mean_nm = sum_e / n;
      stats.drive_error_std_nm = sample_std(n, sum_e, sum_ee);
    }
    outcome.stats[static_cast<std::size_t>(r)] = stats;
  }
}

MotionOutcome ControlLoop::run(const MotionRequest& request, Interrupts& interrupts, Pacer* pacer,
                               Lockstep& lockstep) {
  MotionOutcome outcome;
  ++motion_id_;
  link_.clear();
  notices_.clear();
  apply_wheel_slip();
  for (auto& samples : tick_samples_) samples.clear();
  raw_tick_ = {};
  for (auto& stack : stacks_) {
    stack.reset_safety();
    stack.begin(motion_id_, plant_->odometry(stack.id()));
  }
  if (request.kind == MotionKind::kArm) {
    for (auto& stack : stacks_) {
      if (request.rovers.has(stack.id())) plant_->command_arm(stack.id(), request.arm);
    }
  }
  TeamAction action;
  action.motion_id = motion_id_;
  action.request = request;
  action.sync_time_s = plant_->time_s();
  outcome.start_time_s = action.sync_time_s;
  const double deadline_s = action.sync_time_s +
                            config_.motion.motion_timeout_factor * nominal_duration_s(request) +
                            config_.motion.motion_timeout_margin_s;
  if (pacer != nullptr) pacer->restart();
  const bool lockstepped = pacer == nullptr;
  bool supervisor_dead = false;  // --fast: declared dead by the liveness timeout
  // The command that started this motion acknowledged the world's time (it was frozen since).
  lockstep.restart(utime(), std::chrono::duration_cast<std::chrono::nanoseconds>(
                                std::chrono::steady_clock::now().time_since_epoch())
                                .count());

  std::array<int, core::kRoverCount> rest_ticks{};
  std::array<bool, core::kRoverCount> done{};
  double end_time_s = -1.0;   // both finished; the world settles kStopSettleS more
  double leader_decel_s = -1.0;
  const int samples_per_tick = config_.timing.ft_samples_per_action;
  auto on_trip = [&](const RoverStack& stack, double now) {
    plant_->command_body_velocity(stack.id(), core::BodyVelocityCommand{});  // stop at once
    const int r = static_cast<int>(stack.id());
    outcome.trip_tick[static_cast<std::size_t>(r)] = ticks_;
    if (outcome.first_tripped_rover < 0) {
      outcome.first_tripped_rover = r;
      outcome.first_trip_time_s = now;
    }
    telemetry_.safety.try_push(SafetyRecord{to_utime(now), static_cast<int8_t>(r), stack.trip()});
    telemetry_.pushed();
  };

  publish_truth();  // the world as the motion starts (and as it ends, below)
  while (true) {
    physics_step();
    if (steps_ % steps_per_sample_ != 0) continue;
    ++samples_;
    const double now = plant_->time_s();
    if (faults_.abort_due(now)) {  // fault injection: the executive dies as on a crash
      std::fprintf(stderr, "rcc-executive: injected fault executive_abort at %.3f s of simulated time\n", now);
      std::abort();
    }
    for (auto& stack : stacks_) {
      core::Wrench sample = plant_->read_wrench(stack.id());
      const bool present = faults_.apply_ft(static_cast<int>(stack.id()), now, sample);
      if (present) {
        record_wrench(static_cast<int>(stack.id()), now, sample, samples_ % samples_per_tick == 0);
        raw_tick_[static_cast<std::size_t>(stack.id())].add(
            sample.torque_nm.z() - stack.reference().torque_z0_nm, sample.force_n.y() - stack.reference().force_y0_n);
      }
      if (present ? stack.on_ft_sample(sample) : stack.on_ft_missing()) on_trip(stack, now);
    }
    if (pacer != nullptr) pacer->wait();
    lockstep.set_world(to_utime(now));
    if (lockstepped && !supervisor_dead && end_time_s < 0.0) {
      supervisor_dead = wait_for_supervisor(lockstep, interrupts);
      if (supervisor_dead) {  // stop at once, not at the next action tick (it records the failure)
        for (auto& stack : stacks_) plant_->command_body_velocity(stack.id(), core::BodyVelocityCommand{});
      }
    }
    if (samples_ % samples_per_tick != 0) continue;

    // ---- action tick ----
    ++ticks_;
    if (end_time_s < 0.0) {
      // The follower acts on its own clock (link.clock_offset_s, clock_drift_ppm); the sync
      // instant it receives and the leader's silence check compare the two rovers' clocks.
      const double follower_clock =
          now + config_.link.clock_offset_s + config_.link.clock_drift_ppm * 1e-6 * now;
      const RoverStack& lead = stacks_[static_cast<int>(leader_)];
      const RoverStack& follow = stacks_[static_cast<int>(other(leader_))];
      action.sent_s = now;
      action.leader_stopped = lead.tripped();
      const FollowerNotice notice{motion_id_, follow.tripped(), follower_clock};
      if (faults_.link_drops(now)) {  // injected link fault: the radio is down both ways
        link_.lose();
        notices_.lose();
      } else {
        link_.send(action, now);      // the leader repeats its action every tick
        notices_.send(notice, now);  // the follower says every tick whether it stopped
      }
      const FollowerNotice* heard = notices_.receive(now);
      const bool heard_now = heard != nullptr && heard->motion_id == motion_id_;
      for (auto& stack : stacks_) {
        const core::WheelOdometry odometry = plant_->odometry(stack.id());
        const bool leads = stack.role() == Role::kLeader;
        const TeamAction* seen = leads ? &action : link_.receive(now);
        const double local = leads ? now : follower_clock;
        // The partner's stop, told over the link: stop too (§3.2.2, "stop both rovers upon
        // failure"); the leader also stops when the follower falls silent.
        const bool partner_stopped =
            leads ? heard_now && heard->stopped
                  : seen != nullptr && seen->motion_id == motion_id_ && seen->leader_stopped;
        const double partner_sent_s = heard_now ? heard->sent_s : action.sync_time_s;
        const char* partner = core::rover_name(other(stack.id()));
        if (stack.on_partner(partner_stopped, partner, partner_sent_s, local)) on_trip(stack, now);
        RoverStatusRecord status{};
        status.utime = to_utime(now);
        const bool was_tripped = stack.tripped();
        const core::BodyVelocityCommand command = stack.on_action_tick(local, odometry, seen, &status);
        if (!was_tripped && stack.tripped()) on_trip(stack, now);  // link silence
        if (!stack.tripped()) plant_->command_body_velocity(stack.id(), command);
        if (config_.motion.telemetry) telemetry_.statuses.try_push(status);
        const int r = static_cast<int>(stack.id());
        // Relative to the rover's formation reference (the paper zeroes forces and torques before
        // setting the references to the initial values, §4.1).
        tick_samples_[static_cast<std::size_t>(r)].push_back(
            TickSample{now, stack.mean().torque_nm.z() - stack.reference().torque_z0_nm,
                       stack.mean().force_n.y() - stack.reference().force_y0_n,
                       core::drive_error_nm(stack.mean(), stack.reference(),
                                            config_.control.lateral_force_lever_arm_m),
                       raw_tick_[static_cast<std::size_t>(r)]});
        raw_tick_[static_cast<std::size_t>(r)] = RawSums{};
        rest_ticks[static_cast<std::size_t>(r)] =
            std::abs(status.actual_velocity_mps) < kRestSpeedMps ? rest_ticks[static_cast<std::size_t>(r)] + 1 : 0;
      }
      action.leader_done = lead.finished() && !lead.tripped();
      if (lead.decelerating() && leader_decel_s < 0.0) leader_decel_s = lead.decel_start_s();

      const bool any_tripped = stacks_[0].tripped() || stacks_[1].tripped();
      for (int r = 0; r < core::kRoverCount; ++r) {
        const RoverStack& stack = stacks_[static_cast<std::size_t>(r)];
        done[static_cast<std::size_t>(r)] =
            stack.finished() || (any_tripped && rest_ticks[static_cast<std::size_t>(r)] >= kRestTicks);
      }
      auto fail = [&](MotionStatus status, MotionFailure failure, const char* why) {
        outcome.status = status;
        outcome.failure = failure;
        std::snprintf(outcome.reason, sizeof outcome.reason, "%s", why);
        end_time_s = now;
      };
      if (interrupts.shutdown.load()) {
        fail(MotionStatus::kFailed, MotionFailure::kShutdown, "the executive is shutting down");
      } else if (interrupts.stop.load()) {
        fail(MotionStatus::kStopped, MotionFailure::kStopCommand, "stopped by a stop command");
      } else if (lockstepped && supervisor_dead) {
        char why[160];
        std::snprintf(why, sizeof why,
                      "supervisor declared dead: no heartbeat for %.1f s of wall time while the world "
                      "waited for it (--fast lockstep): motion stopped",
                      lockstep.liveness_timeout_s());
        fail(MotionStatus::kFailed, MotionFailure::kWatchdog, why);
      } else if (lockstepped && lockstep.expired()) {
        char why[160];
        std::snprintf(why, sizeof why,
                      "supervisor acknowledged nothing for more than %.2f s of simulated time: motion "
                      "stopped", interrupts.watchdog_timeout_s);
        fail(MotionStatus::kFailed, MotionFailure::kWatchdog, why);
      } else if (!lockstepped && watchdog_expired(interrupts)) {
        char why[128];
        std::snprintf(why, sizeof why, "supervisor heartbeat silent for more than %.2f s: motion stopped",
                      interrupts.watchdog_timeout_s);
        fail(MotionStatus::kFailed, MotionFailure::kWatchdog, why);
      } else if (done[0] && done[1]) {
        end_time_s = now;
      } else if (now > deadline_s) {
        fail(MotionStatus::kFailed, MotionFailure::kTimeout, "motion timed out");
      }
      if (end_time_s >= 0.0) {
        for (auto& stack : stacks_) plant_->command_body_velocity(stack.id(), core::BodyVelocityCommand{});
      }
    }
    const bool last_tick = end_time_s >= 0.0 && now >= end_time_s + kStopSettleS;
    const int every = config_.motion.truth_every_ticks;
    const bool truth_now = last_tick || (every > 0 && ticks_ % every == 0);
    if (truth_now) publish_truth();
    // Wake the I/O thread only when this tick left records for it (a quiet campaign executive
    // pushes none on most ticks: no eventfd write on the control path then).
    if (truth_now || config_.motion.telemetry) telemetry_.pushed();
    if (last_tick) break;
  }

  for (int r = 0; r < core::kRoverCount; ++r) {
    RoverStack& stack = stacks_[static_cast<std::size_t>(r)];
    outcome.achieved_m[static_cast<std::size_t>(r)] = stack.progress();
    stack.end_motion();
  }
  if (request.kind == MotionKind::kTurn) {
    outcome.achieved_angle_rad = (request.angle_rad < 0 ? -1.0 : 1.0) *
                                 stacks_[static_cast<int>(leader_)].progress();
  }
  outcome.end_time_s = end_time_s;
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
  double window_end = leader_decel_s >= 0.0 ? leader_decel_s : end_time_s;
  if (outcome.first_tripped_rover >= 0) window_end = std::min(window_end, outcome.first_trip_time_s);
  finish_stats(outcome, leader_start + config_.motion.stats_settle_time_s, window_end);
  return outcome;
}

}  // namespace rcc::executive
