// The executive process: I/O thread and control thread (see executive_node.h).
#include "rcc/executive/executive_node.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>

#include "rcc/command_ack_t.hpp"
#include "rcc/fiducial_observation_t.hpp"
#include "rcc/heartbeat_t.hpp"
#include "rcc/image_t.hpp"
#include "rcc/loop_status_t.hpp"
#include "rcc/motion_result_t.hpp"
#include "rcc/rover_status_t.hpp"
#include "rcc/safety_event_t.hpp"
#include "rcc/sim/world.h"
#include "rcc/sim_truth_t.hpp"
#include "rcc/wrench_t.hpp"
#include "rcc/executive/lcm_self_test.h"
#include "rcc_channels.h"

namespace rcc::executive {
namespace {

using Cmd = rcc::command_t;
using Result = rcc::motion_result_t;

const char* wrench_channel(int rover) {
  return rover == 0 ? channels::kRCC_WRENCH_SRR : channels::kRCC_WRENCH_SRR2K;
}
const char* status_channel(int rover) {
  return rover == 0 ? channels::kRCC_ROVER_STATUS_SRR : channels::kRCC_ROVER_STATUS_SRR2K;
}
const char* rover_label(int rover) { return rover == 0 ? "srr" : "srr2k"; }

int16_t result_reason(MotionFailure failure) {
  switch (failure) {
    case MotionFailure::kNone: return Result::REASON_NONE;
    case MotionFailure::kSafetyStop: return Result::REASON_SAFETY_STOP;
    case MotionFailure::kWatchdog: return Result::REASON_WATCHDOG;
    case MotionFailure::kStopCommand: return Result::REASON_STOP_COMMAND;
    case MotionFailure::kNotVisible: return Result::REASON_NOT_VISIBLE;
    case MotionFailure::kPlantFault: return Result::REASON_PLANT_FAULT;
    case MotionFailure::kShutdown: return Result::REASON_SHUTDOWN;
    case MotionFailure::kTimeout: return Result::REASON_TIMEOUT;
    case MotionFailure::kNoBeam: return Result::REASON_NO_BEAM;
  }
  return Result::REASON_PLANT_FAULT;
}

int8_t safety_cause(core::SafetyAxis axis) {
  switch (axis) {
    case core::SafetyAxis::kTorqueZ: return rcc::safety_event_t::CAUSE_TORQUE_Z;
    case core::SafetyAxis::kForceY: return rcc::safety_event_t::CAUSE_FORCE_Y;
    default: return rcc::safety_event_t::CAUSE_NON_FINITE;
  }
}

int64_t to_utime(double t_s) { return static_cast<int64_t>(std::llround(t_s * 1e6)); }

void set_reason(MotionOutcome& outcome, const std::string& text) {
  std::snprintf(outcome.reason, sizeof outcome.reason, "%s", text.c_str());
}

}  // namespace

double steady_now_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

int64_t steady_now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

int64_t wall_utime_now() {
  return std::chrono::duration_cast<std::chrono::microseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

ExecutiveNode::ExecutiveNode(const config::RccConfig& config, NodeOptions options)
    : config_(config),
      options_(std::move(options)),
      lcm_(options_.lcm_url),
      sessions_(config_.executive.session_timeout_s) {
  interrupts_.watchdog_timeout_s = config_.executive.watchdog_timeout_s;
  observation_ = std::make_unique<ObservationService>(config_);
  plant_ = std::make_unique<sim::World>(config_.world, config_.timing.physics_dt_s);
  loop_ = std::make_unique<ControlLoop>(*plant_, config_, telemetry_);
  loop_->settle_and_capture(1.0 / config_.timing.action_rate_hz);
  sim_utime_ = loop_->utime();
  if (options_.realtime_factor > 0.0) {
    pacer_ = std::make_unique<Pacer>(config_.timing.ft_period_s(), options_.realtime_factor);
  }
  control_thread_ = std::thread([this] { control_main(); });
}

ExecutiveNode::~ExecutiveNode() {
  {
    std::lock_guard<std::mutex> lock(job_mutex_);
    quit_ = true;
  }
  interrupts_.shutdown = true;
  job_ready_.notify_all();
  if (control_thread_.joinable()) control_thread_.join();
}

std::string ExecutiveNode::self_test(double timeout_s) {
  return lcm_self_test(lcm_, options_.lcm_url, timeout_s);
}

// ---------------------------------------------------------------------------------------------
// I/O thread

int ExecutiveNode::run(const std::atomic<bool>& stop) {
  lcm_.subscribe(channels::kRCC_COMMAND, &ExecutiveNode::on_command, this);
  lcm_.subscribe(channels::kRCC_HEARTBEAT_SUPERVISOR, &ExecutiveNode::on_supervisor_heartbeat, this);
  double next_heartbeat_s = steady_now_s();
  int code = 0;
  while (!stop.load()) {
    const double now = steady_now_s();
    if (now >= next_heartbeat_s) {
      publish_heartbeat();
      publish_loop_status();
      next_heartbeat_s += config_.executive.heartbeat_period_s;
      if (next_heartbeat_s < now) next_heartbeat_s = now + config_.executive.heartbeat_period_s;
    }
    if (lcm_.handleTimeout(2) < 0) {
      if (stop.load()) break;  // interrupted by the stop signal
      std::fprintf(stderr, "rcc-executive: LCM receive failed on %s\n", options_.lcm_url.c_str());
      code = 1;
      break;
    }
    drain_telemetry();
  }
  // Shutdown: stop any motion, let its result out, then a last heartbeat.
  interrupts_.shutdown = true;
  {
    std::lock_guard<std::mutex> lock(job_mutex_);
    quit_ = true;
  }
  job_ready_.notify_all();
  if (control_thread_.joinable()) control_thread_.join();
  drain_telemetry();
  publish_heartbeat();
  return code;
}

void ExecutiveNode::on_command(const lcm::ReceiveBuffer* buffer, const std::string&) {
  try {
    ++counters_.commands;
    rcc::command_t command;
    if (command.decode(buffer->data, 0, buffer->data_size) < 0) {
      ++counters_.malformed;
      ++counters_.rejected;
      rcc::command_t unknown{};
      unknown.kind = -1;
      publish_ack(unknown, CommandVerdict::reject(
                               rcc::command_ack_t::REASON_MALFORMED,
                               "message of " + std::to_string(buffer->data_size) +
                                   " bytes on RCC_COMMAND does not decode as rcc.command_t "
                                   "(wrong type, fingerprint or truncated)"));
      return;
    }
    handle_command(command);
  } catch (const std::exception& error) {
    ++counters_.handler_errors;
    std::fprintf(stderr, "rcc-executive: error handling a command: %s\n", error.what());
  } catch (...) {
    ++counters_.handler_errors;
    std::fprintf(stderr, "rcc-executive: unknown error handling a command\n");
  }
}

void ExecutiveNode::on_supervisor_heartbeat(const lcm::ReceiveBuffer* buffer, const std::string&) {
  try {
    rcc::heartbeat_t heartbeat;
    if (heartbeat.decode(buffer->data, 0, buffer->data_size) < 0) return;
    sessions_.heartbeat(heartbeat.session_id, steady_now_s());
    if (heartbeat.session_id != 0 && heartbeat.session_id == sessions_.owner()) {
      interrupts_.supervisor_heartbeat_ns = steady_now_ns();
    }
  } catch (...) {
    ++counters_.handler_errors;
  }
}

MotionRequest ExecutiveNode::to_request(const rcc::command_t& c) const {
  MotionRequest r;
  switch (c.kind) {
    case Cmd::KIND_DRIVE: r.kind = MotionKind::kDrive; break;
    case Cmd::KIND_CRAB: r.kind = MotionKind::kCrab; break;
    case Cmd::KIND_TURN: r.kind = MotionKind::kTurn; break;
    case Cmd::KIND_INDEPENDENT_DRIVE: r.kind = MotionKind::kIndependentDrive; break;
    case Cmd::KIND_ARM: r.kind = MotionKind::kArm; break;
    default: r.kind = MotionKind::kNone; break;
  }
  r.distance_m = c.distance_m;
  r.angle_rad = c.angle_rad;
  const double default_speed_cmps = r.kind == MotionKind::kCrab
                                        ? config_.control.crab.base_speed_cmps
                                        : config_.control.drive.base_speed_cmps;
  r.base_speed_mps = c.speed_mps > 0.0 ? c.speed_mps : default_speed_cmps * 0.01;
  r.velocity_control = c.velocity_control;
  r.leader_delay_s = c.leader_delay_s >= 0.0 ? c.leader_delay_s : config_.formation.leader_delay_s;
  r.own_distance_m = {c.srr_distance_m, c.srr2k_distance_m};
  r.arm.lift_m = c.arm_height_m;
  r.arm.extend_m = c.arm_reach_m;
  r.rovers.srr = c.rover.empty() || c.rover == "srr";
  r.rovers.srr2k = c.rover.empty() || c.rover == "srr2k";
  return r;
}

void ExecutiveNode::handle_command(const rcc::command_t& command) {
  const double now = steady_now_s();
  const CommandVerdict verdict = admit(command, sessions_, busy_.load(), now);
  publish_ack(command, verdict);
  if (!verdict.accepted) {
    ++counters_.rejected;
    return;
  }
  ++counters_.accepted;
  if (command.kind == Cmd::KIND_PING) return;
  if (!is_foreign_stop(command, sessions_)) {
    sessions_.record_accepted(command, now);
    interrupts_.supervisor_heartbeat_ns = steady_now_ns();  // a command is a sign of life too
  }

  if (command.kind == Cmd::KIND_STOP) {
    JobResult result;
    result.session_id = command.session_id;
    result.seq = command.seq;
    result.kind = command.kind;
    set_reason(result.outcome, busy_.load() ? "stop requested: the running job stops now"
                                            : "stopped: nothing was moving");
    if (busy_.load()) interrupts_.stop = true;
    result.outcome.end_time_s = static_cast<double>(sim_utime_.load()) * 1e-6;
    publish_result(result);
    return;
  }
  {
    std::lock_guard<std::mutex> lock(job_mutex_);
    interrupts_.stop = false;
    pending_job_ = Job{command, to_request(command)};
    busy_ = true;
  }
  job_ready_.notify_one();
}

void ExecutiveNode::publish_ack(const rcc::command_t& command, const CommandVerdict& verdict) {
  rcc::command_ack_t ack{};
  ack.utime = sim_utime_.load();
  ack.session_id = command.session_id;
  ack.seq = command.seq;
  ack.kind = command.kind;
  ack.accepted = verdict.accepted;
  ack.reason_code = verdict.reason_code;
  ack.reason = verdict.reason;
  ack.executive_version = kExecutiveVersion;
  ack.wall_utime = wall_utime_now();
  lcm_.publish(channels::kRCC_COMMAND_ACK, &ack);
}

void ExecutiveNode::publish_result(const JobResult& job) {
  const MotionOutcome& o = job.outcome;
  rcc::motion_result_t result{};
  result.utime = to_utime(o.end_time_s);
  result.session_id = job.session_id;
  result.seq = job.seq;
  result.kind = job.kind;
  result.status = static_cast<int8_t>(o.status);
  result.reason_code = result_reason(o.failure);
  result.reason = o.reason;
  result.first_tripped_rover = o.first_tripped_rover >= 0 ? rover_label(o.first_tripped_rover) : "";
  result.first_trip_utime = o.first_tripped_rover >= 0 ? to_utime(o.first_trip_time_s) : 0;
  result.srr_achieved_m = o.achieved_m[0];
  result.srr2k_achieved_m = o.achieved_m[1];
  result.achieved_angle_rad = o.achieved_angle_rad;
  result.duration_s = o.end_time_s - o.start_time_s;
  for (int r = 0; r < core::kRoverCount; ++r) {
    const auto i = static_cast<std::size_t>(r);
    result.trip_tick[r] = o.trip_tick[i];
    result.trip_utime[r] = 0;
    result.stats_ticks[r] = static_cast<int32_t>(o.stats[i].samples);
    result.torque_z_mean_nm[r] = o.stats[i].torque_z_mean_nm;
    result.torque_z_std_nm[r] = o.stats[i].torque_z_std_nm;
    result.force_y_mean_n[r] = o.stats[i].force_y_mean_n;
    result.force_y_std_n[r] = o.stats[i].force_y_std_n;
  }
  if (o.first_tripped_rover >= 0) {
    result.trip_utime[o.first_tripped_rover] = to_utime(o.first_trip_time_s);
  }
  result.stats_start_utime = to_utime(o.stats[0].window_start_s);
  result.stats_end_utime = to_utime(o.stats[0].window_end_s);
  lcm_.publish(channels::kRCC_MOTION_RESULT, &result);
}

void ExecutiveNode::publish_heartbeat() {
  rcc::heartbeat_t heartbeat{};
  heartbeat.utime = sim_utime_.load();
  heartbeat.wall_utime = wall_utime_now();
  heartbeat.sender = "rcc-executive";
  heartbeat.version = kExecutiveVersion;
  heartbeat.session_id = sessions_.owner();
  heartbeat.count = ++heartbeat_count_;
  heartbeat.state = busy_.load() ? rcc::heartbeat_t::STATE_MOVING : rcc::heartbeat_t::STATE_IDLE;
  lcm_.publish(channels::kRCC_HEARTBEAT_EXECUTIVE, &heartbeat);
}

void ExecutiveNode::publish_loop_status() {
  rcc::loop_status_t status{};
  status.utime = sim_utime_.load();
  status.wall_utime = wall_utime_now();
  status.mode = options_.realtime_factor > 0.0 ? rcc::loop_status_t::MODE_REALTIME
                                               : rcc::loop_status_t::MODE_FAST;
  status.realtime_factor_target = options_.realtime_factor;
  status.realtime_factor_achieved = last_real_time_factor_.load();
  status.physics_steps = physics_steps_.load();
  status.action_ticks = action_ticks_.load();
  {
    std::lock_guard<std::mutex> lock(pacing_mutex_);
    status.overruns = pacing_.overruns;
    status.period_p50_s = pacing_.period_p50_s;
    status.period_p99_s = pacing_.period_p99_s;
    status.period_max_s = pacing_.period_max_s;
  }
  status.telemetry_dropped = telemetry_.dropped();
  status.link_sent = link_sent_.load();
  status.link_lost = link_lost_.load();
  lcm_.publish(channels::kRCC_LOOP_STATUS, &status);
}

void ExecutiveNode::drain_telemetry() {
  drain_records();
  JobResult result;
  while (results_.try_pop(result)) {
    drain_records();  // everything the job produced goes out before its result
    publish_observations();
    publish_result(result);
    busy_ = false;
  }
}

void ExecutiveNode::publish_observations() {
  std::vector<PendingObservation> pending;
  {
    std::lock_guard<std::mutex> lock(observations_mutex_);
    pending.swap(observations_out_);
  }
  for (const PendingObservation& item : pending) {
    const vision::Observation& o = item.observation.observation;
    const int r = static_cast<int>(item.observation.rover);
    rcc::fiducial_observation_t message{};
    message.utime = to_utime(item.observation.time_s);
    message.rover = rover_label(r);
    message.session_id = item.session_id;
    message.seq = item.seq;
    message.valid = o.valid;
    message.reason_code = static_cast<int16_t>(o.reason_code);
    message.reason = o.reason;
    message.attempts = o.attempts;
    message.range_x_m = o.range_x_m;
    message.lateral_y_m = o.lateral_y_m;
    message.range_left_m = o.range_left_m;
    message.range_right_m = o.range_right_m;
    message.delta_x_t_m = o.delta_x_t_m;
    message.delta_y_t_m = o.delta_y_t_m;
    message.heading_rad = o.heading_rad;
    message.residual_m = o.residual_m;
    message.end = o.left_end ? rcc::fiducial_observation_t::END_LEFT : rcc::fiducial_observation_t::END_RIGHT;
    message.both_ends = o.both_ends;
    message.n_points = static_cast<int32_t>(o.points_m.size());
    message.points_m.resize(o.points_m.size());
    for (std::size_t i = 0; i < o.points_m.size(); ++i) {
      message.points_m[i] = {o.points_m[i].x(), o.points_m[i].y(), o.points_m[i].z()};
    }
    lcm_.publish(r == 0 ? channels::kRCC_OBSERVATION_SRR : channels::kRCC_OBSERVATION_SRR2K, &message);
    if (!item.observation.has_images) continue;
    for (int side = 0; side < 2; ++side) {
      const EncodedImage& encoded = side == 0 ? item.observation.left : item.observation.right;
      rcc::image_t image{};
      image.utime = message.utime;
      image.rover = rover_label(r);
      image.camera = side == 0 ? "left" : "right";
      image.session_id = item.session_id;
      image.seq = item.seq;
      image.attempt = o.attempts;
      image.width = encoded.width;
      image.height = encoded.height;
      image.downscale = encoded.downscale;
      image.format = rcc::image_t::FORMAT_PNG;
      image.size = static_cast<int32_t>(encoded.png.size());
      image.data.assign(encoded.png.begin(), encoded.png.end());
      lcm_.publish(r == 0 ? channels::kRCC_IMAGE_SRR : channels::kRCC_IMAGE_SRR2K, &image);
    }
  }
}

void ExecutiveNode::drain_records() {
  WrenchBatchRecord batch;
  rcc::wrench_t wrench_message{};
  while (telemetry_.wrenches.try_pop(batch)) {
    const auto n = static_cast<std::size_t>(batch.n);
    wrench_message.utime = batch.utime[n - 1];
    wrench_message.rover = rover_label(batch.rover);
    wrench_message.frame = std::string(rover_label(batch.rover)) + "/wrist_ft";
    wrench_message.first_sample_index = batch.first_sample_index;
    wrench_message.n_samples = batch.n;
    wrench_message.sample_utime.assign(batch.utime.begin(), batch.utime.begin() + batch.n);
    wrench_message.force_n.resize(n);
    wrench_message.torque_nm.resize(n);
    wrench_message.saturated.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      wrench_message.force_n[i].assign(batch.wrench[i].force_n.begin(), batch.wrench[i].force_n.end());
      wrench_message.torque_nm[i].assign(batch.wrench[i].torque_nm.begin(), batch.wrench[i].torque_nm.end());
      wrench_message.saturated[i] = batch.saturated[i];
    }
    lcm_.publish(wrench_channel(batch.rover), &wrench_message);
  }
  RoverStatusRecord status;
  rcc::rover_status_t status_message{};
  while (telemetry_.statuses.try_pop(status)) {
    status_message.utime = status.utime;
    status_message.rover = rover_label(status.rover);
    status_message.role = static_cast<int8_t>(status.role);
    status_message.mode = static_cast<int8_t>(status.mode);
    status_message.tick = status.tick;
    status_message.base_velocity_mps = status.base_velocity_mps;
    status_message.commanded_velocity_mps = status.commanded_velocity_mps;
    status_message.actual_velocity_mps = status.actual_velocity_mps;
    status_message.pi_error = status.pi_error;
    status_message.pi_integral = status.pi_integral;
    status_message.pi_output_mps = status.pi_output_mps;
    for (int i = 0; i < 3; ++i) {
      status_message.avg_force_n[i] = status.mean.force_n[static_cast<std::size_t>(i)];
      status_message.avg_torque_nm[i] = status.mean.torque_nm[static_cast<std::size_t>(i)];
    }
    status_message.reference_force_y_n = status.reference_force_y_n;
    status_message.reference_torque_z_nm = status.reference_torque_z_nm;
    status_message.odometry_m = status.odometry_m;
    status_message.safety_state = status.tripped ? rcc::rover_status_t::SAFETY_TRIPPED
                                                 : rcc::rover_status_t::SAFETY_OK;
    status_message.safety_reason = status.tripped ? core::describe(status.stop) : "";
    lcm_.publish(status_channel(status.rover), &status_message);
  }
  SafetyRecord safety;
  while (telemetry_.safety.try_pop(safety)) {
    rcc::safety_event_t event{};
    event.utime = safety.utime;
    event.rover = rover_label(safety.rover);
    event.cause = safety_cause(safety.stop.axis);
    event.value = safety.stop.value;
    event.threshold = safety.stop.threshold;
    event.sustained_samples = safety.stop.samples;
    event.session_id = sessions_.owner();
    event.seq = sessions_.last_seq();
    event.description = core::describe(safety.stop);
    lcm_.publish(channels::kRCC_SAFETY_EVENT, &event);
  }
  TruthRecord truth;
  while (telemetry_.truth.try_pop(truth)) {
    rcc::sim_truth_t message{};
    message.utime = truth.utime;
    message.step = truth.step;
    message.n_bodies = truth.n_bodies;
    const auto n = static_cast<std::size_t>(truth.n_bodies);
    message.body_names.resize(n);
    message.position_m.resize(n);
    message.quaternion_wxyz.resize(n);
    message.linear_velocity_mps.resize(n);
    message.angular_velocity_radps.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      message.body_names[i] = truth.names[i].data();
      message.position_m[i].assign(truth.position_m[i].begin(), truth.position_m[i].end());
      message.quaternion_wxyz[i].assign(truth.quaternion_wxyz[i].begin(), truth.quaternion_wxyz[i].end());
      message.linear_velocity_mps[i].assign(truth.linear_velocity_mps[i].begin(), truth.linear_velocity_mps[i].end());
      message.angular_velocity_radps[i].assign(truth.angular_velocity_radps[i].begin(),
                                               truth.angular_velocity_radps[i].end());
    }
    lcm_.publish(channels::kSIM_TRUTH, &message);
  }
}

// ---------------------------------------------------------------------------------------------
// Control thread

void ExecutiveNode::control_main() {
  while (true) {
    Job job;
    {
      std::unique_lock<std::mutex> lock(job_mutex_);
      job_ready_.wait(lock, [this] { return quit_ || pending_job_.has_value(); });
      if (!pending_job_.has_value()) return;  // quit with nothing pending
      job = *pending_job_;
      pending_job_.reset();
    }
    const double wall_start = steady_now_s();
    const int64_t steps_before = loop_->steps();
    const double sim_start = plant_->time_s();
    JobResult result = execute(job);
    result.wall_duration_s = steady_now_s() - wall_start;
    result.steps = loop_->steps() - steps_before;
    const double sim_elapsed = plant_->time_s() - sim_start;
    if (result.wall_duration_s > 0.0 && sim_elapsed > 0.0) {
      last_real_time_factor_ = sim_elapsed / result.wall_duration_s;
    }
    sim_utime_ = loop_->utime();
    physics_steps_ = loop_->steps();
    action_ticks_ = loop_->stack(core::RoverId::kSrr).ticks();
    link_sent_ = loop_->link().sent();
    link_lost_ = loop_->link().lost();
    if (pacer_) {
      std::lock_guard<std::mutex> lock(pacing_mutex_);
      pacing_ = pacer_->stats();
    }
    while (!results_.try_push(result)) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    if (interrupts_.shutdown.load()) {
      std::lock_guard<std::mutex> lock(job_mutex_);
      if (quit_) return;
    }
  }
}

void ExecutiveNode::rebuild_world(int seed, double error_x_m, double error_y_m) {
  sim::WorldConfig world = config_.world;
  world.seed = seed;
  auto rebuilt = std::make_unique<sim::World>(world, config_.timing.physics_dt_s);
  loop_->rebind_plant(*rebuilt);
  plant_ = std::move(rebuilt);
  const core::RoverId follower =
      loop_->leader() == core::RoverId::kSrr ? core::RoverId::kSrr2k : core::RoverId::kSrr;
  loop_->reposition(follower, error_x_m, error_y_m);
}

JobResult ExecutiveNode::execute(const Job& job) {
  const rcc::command_t& c = job.command;
  JobResult result;
  result.session_id = c.session_id;
  result.seq = c.seq;
  result.kind = c.kind;
  MotionOutcome& o = result.outcome;
  o.start_time_s = plant_->time_s();
  try {
    switch (c.kind) {
      case Cmd::KIND_DRIVE:
      case Cmd::KIND_CRAB:
      case Cmd::KIND_TURN:
      case Cmd::KIND_INDEPENDENT_DRIVE:
      case Cmd::KIND_ARM:
        o = loop_->run(job.request, interrupts_, pacer_.get());
        return result;
      case Cmd::KIND_GRIP:
      case Cmd::KIND_RELEASE: {
        std::string missed;
        for (int r = 0; r < core::kRoverCount; ++r) {
          const auto id = static_cast<core::RoverId>(r);
          if (!job.request.rovers.has(id)) continue;
          if (c.kind == Cmd::KIND_RELEASE) {
            plant_->release(id);
          } else if (!plant_->grip(id)) {
            missed += (missed.empty() ? "" : ", ") + std::string(core::rover_name(id));
          }
        }
        if (!missed.empty()) {
          o.status = MotionStatus::kFailed;
          o.failure = MotionFailure::kNoBeam;
          set_reason(o, "grip: no beam end within reach of " + missed);
        } else {
          set_reason(o, c.kind == Cmd::KIND_GRIP ? "gripped" : "released");
        }
        break;
      }
      case Cmd::KIND_OBSERVE: {
        const int downscale = c.observe_images == Cmd::IMAGES_FULL         ? 1
                              : c.observe_images == Cmd::IMAGES_DOWNSCALED ? 4
                                                                           : 0;
        std::string not_visible;
        for (int r = 0; r < core::kRoverCount; ++r) {
          const auto id = static_cast<core::RoverId>(r);
          if (!job.request.rovers.has(id)) continue;
          RoverObservation seen = observation_->observe(*plant_, id, c.observe_repeats, downscale);
          if (!seen.observation.valid) {
            not_visible += (not_visible.empty() ? "" : "; ") + std::string(core::rover_name(id)) +
                           ": " + seen.observation.reason;
          }
          std::lock_guard<std::mutex> lock(observations_mutex_);
          observations_out_.push_back(PendingObservation{c.session_id, c.seq, std::move(seen)});
        }
        if (!not_visible.empty()) {
          o.status = MotionStatus::kFailed;
          o.failure = MotionFailure::kNotVisible;
          set_reason(o, "not visible: " + not_visible);
        } else {
          set_reason(o, "observed");
        }
        break;
      }
      case Cmd::KIND_SET_ROLES:
        loop_->set_leader(c.leader == "srr2k" ? core::RoverId::kSrr2k : core::RoverId::kSrr);
        set_reason(o, "leader = " + c.leader);
        break;
      case Cmd::KIND_RESET_WORLD:
        rebuild_world(c.world_seed, c.formation_error_x_m, c.formation_error_y_m);
        set_reason(o, "world rebuilt with seed " + std::to_string(c.world_seed) +
                          ", follower repositioned by (" + std::to_string(c.formation_error_x_m) +
                          ", " + std::to_string(c.formation_error_y_m) +
                          ") m; formation references kept");
        break;
      default:
        o.status = MotionStatus::kFailed;
        o.failure = MotionFailure::kPlantFault;
        set_reason(o, "no executor for this kind");
    }
  } catch (const std::exception& error) {
    o.status = MotionStatus::kFailed;
    o.failure = MotionFailure::kPlantFault;
    set_reason(o, std::string("plant fault: ") + error.what());
  }
  o.end_time_s = plant_->time_s();
  return result;
}

}  // namespace rcc::executive
