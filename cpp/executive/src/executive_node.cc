// The executive process: I/O thread and control thread (see executive_node.h).
#include "rcc/executive/executive_node.h"

#include <algorithm>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <vector>

#include "rcc/command_ack_t.hpp"
#include "rcc/fiducial_observation_t.hpp"
#include "rcc/heartbeat_t.hpp"
#include "rcc/executive/lcm_messages.h"
#include "rcc/executive/lcm_self_test.h"
#include "rcc/executive/safe_decode.h"
#include "rcc_channels.h"

namespace rcc::executive {
namespace {

using Cmd = rcc::command_t;

/// KIND_CAPTURE_REFERENCES: the wheels stop and the world settles this long (10 action ticks)
/// before the averaged wrench becomes the formation reference; ours (the paper zeroes the forces
/// "in formation with minimal forces" and sets the references to the initial values, §4.1).
constexpr double kReferenceSettleS = 1.0;
// The I/O thread's longest wait with nothing to do (the control thread wakes it when it has
// something, io_wakeup.h); a stop signal delivered to another thread is seen within this.
constexpr int kIdleWaitMs = 50;

void set_reason(MotionOutcome& outcome, const std::string& text) {
  std::snprintf(outcome.reason, sizeof outcome.reason, "%s", text.c_str());
}

constexpr int kBothRovers = (1 << core::kRoverCount) - 1;  // holding_mask_ with both grippers closed

/// "srr holds", "srr2k holds", "srr and srr2k hold" for a holding mask that is not 0.
std::string holders(int mask) {
  std::string names;
  for (int r = 0; r < core::kRoverCount; ++r) {
    if ((mask & (1 << r)) == 0) continue;
    names += (names.empty() ? "" : " and ") + std::string(core::rover_name(static_cast<core::RoverId>(r)));
  }
  return names + (mask == kBothRovers ? " hold" : " holds");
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

ExecutiveNode::ExecutiveNode(const config::RccConfig& config, PlantSetup plant, NodeOptions options)
    : config_(config),
      plant_setup_(std::move(plant)),
      options_(std::move(options)),
      lcm_(with_receive_buffer(options_.lcm_url)),
      sessions_(config_.executive.session_timeout_s),
      lockstep_(config_.executive.lockstep_lead_s, config_.executive.liveness_timeout_s,
                config_.executive.watchdog_timeout_s, config_.executive.lockstep_beacon_margin_s) {
  interrupts_.watchdog_timeout_s = config_.executive.watchdog_timeout_s;
  const PlantSetup& setup = plant_setup_;
  observation_ = std::make_unique<ObservationService>(config_, setup.geometry.beam, setup.world_seed);
  plant_ = setup.make_plant(PlantRequest{static_cast<int64_t>(setup.world_seed), std::nullopt});
  loop_ = std::make_unique<ControlLoop>(*plant_, config_, setup.geometry, setup.world_seed, telemetry_);
  loop_->settle_and_capture(1.0 / config_.timing.action_rate_hz);
  holding_mask_ = setup.start_grasped ? kBothRovers : 0;
  sim_utime_ = loop_->utime();
  lockstep_.restart(loop_->utime(), steady_now_ns());
  lockstep_.set_beacon_hook(&IoWakeup::notify_hook, &io_wakeup_);
  telemetry_.wake = &IoWakeup::notify_hook;
  telemetry_.wake_context = &io_wakeup_;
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
  // Deep queues (LCM's default is 30 messages): a burst waits here rather than being dropped.
  lcm_.subscribe(channels::kRCC_COMMAND, &ExecutiveNode::on_command, this)->setQueueCapacity(100000);
  lcm_.subscribe(channels::kRCC_HEARTBEAT_SUPERVISOR, &ExecutiveNode::on_supervisor_heartbeat, this)
      ->setQueueCapacity(10000);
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
    if (lockstep_.take_beacon_request()) publish_heartbeat();  // --fast: the world waits for its echo
    // Input, or the control thread's wake-up (a beacon request, a tick's records, a result:
    // io_wakeup.h) ends the wait at once; otherwise the next heartbeat, at most kIdleWaitMs (a
    // stop signal caught by another thread is seen within that).
    const int until_heartbeat_ms = static_cast<int>(std::ceil((next_heartbeat_s - steady_now_s()) * 1e3));
    const int wait_ms = std::clamp(until_heartbeat_ms, 1, kIdleWaitMs);
    const IoWakeup::Wake wake = io_wakeup_.wait_for_input(lcm_.getFileno(), wait_ms);
    if (wake == IoWakeup::Wake::kError || (wake == IoWakeup::Wake::kInput && lcm_.handle() < 0)) {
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
    if (!decode_whole(command, buffer->data, buffer->data_size)) {
      ++counters_.malformed;
      ++counters_.rejected;
      rcc::command_t unknown{};
      unknown.kind = -1;
      publish_ack(unknown, CommandVerdict::reject(
                               rcc::command_ack_t::REASON_MALFORMED,
                               "message of " + std::to_string(buffer->data_size) +
                                   " bytes on RCC_COMMAND does not decode as rcc.command_t "
                                   "(wrong type, fingerprint, truncated or trailing bytes)"));
      return;
    }
    if (!authentic(*buffer)) {
      if (config_.executive.open_stop && command.kind == Cmd::KIND_STOP) {
        handle_command(command, *buffer, /*authenticated=*/false);
        return;
      }
      ++counters_.auth_rejected;
      ++counters_.rejected;
      const bool missing =
          trailing_mac_is_zero(static_cast<const uint8_t*>(buffer->data), buffer->data_size);
      rcc::command_t anonymous{};
      anonymous.kind = command.kind;
      publish_ack(anonymous,
                  CommandVerdict::reject(
                      rcc::command_ack_t::REASON_UNAUTHENTICATED,
                      std::string(missing ? "mac is missing (all zero)" : "mac is wrong") +
                          " on a " + kind_name(command.kind) + " claiming session " +
                          std::to_string(command.session_id) + " seq " +
                          std::to_string(command.seq) +
                          "; accepted: HMAC-SHA256 with this executive's key (rcc keygen)"));
      return;
    }
    if (answer_resend(command, *buffer)) return;  // the same authentic bytes: changes nothing
    if (const std::string why = outside_window(command.wall_utime); !why.empty()) {
      ++counters_.replay_rejected;
      ++counters_.rejected;
      rcc::command_t anonymous{};
      anonymous.kind = command.kind;
      publish_ack(anonymous, CommandVerdict::reject(
                                 rcc::command_ack_t::REASON_EXPIRED,
                                 kind_name(command.kind) + " of session " +
                                     std::to_string(command.session_id) + " seq " +
                                     std::to_string(command.seq) + ": " + why));
      return;
    }
    seq_gaps_.observe(command.session_id, command.seq);
    handle_command(command, *buffer);
  } catch (const std::exception& error) {
    ++counters_.handler_errors;
    std::fprintf(stderr, "rcc-executive: error handling a command: %s\n", error.what());
  } catch (...) {
    ++counters_.handler_errors;
    std::fprintf(stderr, "rcc-executive: unknown error handling a command\n");
  }
}

bool ExecutiveNode::authentic(const lcm::ReceiveBuffer& buffer) const {
  if (!options_.key) return true;
  return verify_trailing_mac(*options_.key, static_cast<const uint8_t*>(buffer.data),
                             buffer.data_size);
}

std::string ExecutiveNode::outside_window(int64_t wall_utime) const {
  const double offset_s = static_cast<double>(wall_utime - wall_utime_now()) * 1e-6;
  if (std::abs(offset_s) <= config_.executive.auth_window_s) return "";
  char text[200];
  std::snprintf(text, sizeof text,
                "wall_utime is %.3f s %s the executive's clock; accepted: within "
                "executive.auth_window_s = %g s (a replayed or delayed message)",
                std::abs(offset_s), offset_s < 0 ? "behind" : "ahead of",
                config_.executive.auth_window_s);
  return text;
}

void ExecutiveNode::on_supervisor_heartbeat(const lcm::ReceiveBuffer* buffer, const std::string&) {
  try {
    rcc::heartbeat_t heartbeat;
    if (!decode_whole(heartbeat, buffer->data, buffer->data_size)) return;
    if (!authentic(*buffer)) {
      ++counters_.auth_rejected;
      return;
    }
    const auto last = beat_counts_.find(heartbeat.session_id);
    if (!outside_window(heartbeat.wall_utime).empty() ||
        (last != beat_counts_.end() && heartbeat.count <= last->second)) {
      ++counters_.replay_rejected;
      return;
    }
    if (last == beat_counts_.end() && beat_counts_.size() >= kMaxBeatSessions) beat_counts_.clear();
    beat_counts_[heartbeat.session_id] = heartbeat.count;
    sessions_.heartbeat(heartbeat.session_id, steady_now_s());
    if (heartbeat.session_id != 0 && heartbeat.session_id == sessions_.owner()) {
      const int64_t now_ns = steady_now_ns();
      interrupts_.supervisor_heartbeat_ns = now_ns;
      lockstep_.heartbeat_seen(now_ns);
      lockstep_.acknowledge(heartbeat.utime);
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
    case Cmd::KIND_INDEPENDENT_CRAB: r.kind = MotionKind::kIndependentCrab; break;
    case Cmd::KIND_INDEPENDENT_TURN: r.kind = MotionKind::kIndependentTurn; break;
    case Cmd::KIND_ARM: r.kind = MotionKind::kArm; break;
    default: r.kind = MotionKind::kNone; break;
  }
  r.distance_m = c.distance_m;
  r.angle_rad = c.angle_rad;
  const bool crab = r.kind == MotionKind::kCrab || r.kind == MotionKind::kIndependentCrab;
  const double default_speed_cmps = crab
                                        ? config_.control.crab.base_speed_cmps
                                        : config_.control.drive.base_speed_cmps;
  r.base_speed_mps = c.speed_mps > 0.0 ? c.speed_mps : default_speed_cmps * 0.01;
  r.velocity_control = c.velocity_control;
  r.leader_delay_s = c.leader_delay_s >= 0.0 ? c.leader_delay_s : config_.formation.leader_delay_s;
  r.own_distance_m = {c.srr_distance_m, c.srr2k_distance_m};
  r.own_angle_rad = {c.srr_angle_rad, c.srr2k_angle_rad};
  r.arm.lift_m = c.arm_height_m;
  r.arm.extend_m = c.arm_reach_m;
  r.rovers.srr = c.rover.empty() || c.rover == "srr";
  r.rovers.srr2k = c.rover.empty() || c.rover == "srr2k";
  return r;
}

bool ExecutiveNode::answer_resend(const rcc::command_t& command, const lcm::ReceiveBuffer& buffer) {
  const LastExchange& last = last_exchange_;
  if (last.session_id == 0 || command.session_id != last.session_id || command.seq != last.seq) {
    return false;
  }
  // The same content: every byte but the last 40 (wall_utime and mac, the two last fields), so
  // that a re-send may be signed afresh (inside the replay window) and still be a re-send.
  constexpr std::size_t kSignature = 8 + kMacBytes;
  const auto* data = static_cast<const uint8_t*>(buffer.data);
  if (buffer.data_size != last.bytes.size() || buffer.data_size < kSignature ||
      !std::equal(last.bytes.begin(), last.bytes.end() - kSignature, data)) {
    return false;  // the same seq with other content: admission rejects it as a duplicate
  }
  ++counters_.resent;
  publish_ack(command, last.verdict);
  for (const rcc::fiducial_observation_t& o : last.observations) {
    lcm_.publish(o.rover == "srr" ? channels::kRCC_OBSERVATION_SRR : channels::kRCC_OBSERVATION_SRR2K, &o);
  }
  if (last.result) publish_signed(channels::kRCC_MOTION_RESULT, *last.result);
  return true;
}

void ExecutiveNode::handle_command(const rcc::command_t& command, const lcm::ReceiveBuffer& buffer,
                                   bool authenticated) {
  const double now = steady_now_s();
  // An unauthenticated (open) STOP claims nothing, whatever session it names.
  CommandVerdict verdict = authenticated ? admit(command, sessions_, busy_.load(), now)
                                         : check_content(command);
  if (verdict.accepted && command.kind == Cmd::KIND_INJECT_FAULT) {  // against the world's clock
    verdict = check_fault_command(command, static_cast<double>(sim_utime_.load()) * 1e-6);
  }
  if (verdict.accepted && latched_ && moves_hardware(command.kind)) {
    verdict = CommandVerdict::reject(
        rcc::command_ack_t::REASON_LATCHED,
        kind_name(command.kind) + " refused: a stop is latched (" + latch_reason_ +
            "); accepted now: reset_latch (then a new motion), stop, ping, observe, reset_world");
  }
  if (verdict.accepted && needs_free_grippers(command.kind) && holding_mask_.load() != 0) {
    verdict = CommandVerdict::reject(
        rcc::command_ack_t::REASON_HOLDING_BEAM,
        kind_name(command.kind) + " refused: " + holders(holding_mask_.load()) +
            " a beam, which unequal crabs or turns would shear; release first, or move the team "
            "(crab, turn)");
  }
  // An unauthenticated (open) STOP is answered as session 0, seq 0: the executive signs its
  // acks, so echoing a keyless sender's session and seq would let it answer another session's
  // command in the executive's name.
  rcc::command_t anonymous{};
  anonymous.kind = command.kind;
  publish_ack(authenticated ? command : anonymous, verdict);
  if (!verdict.accepted) {
    ++counters_.rejected;
    return;
  }
  ++counters_.accepted;
  if (command.kind == Cmd::KIND_PING) return;
  if (authenticated && !is_foreign_stop(command, sessions_)) {
    sessions_.record_accepted(command, now);
    const auto* data = static_cast<const uint8_t*>(buffer.data);
    last_exchange_ = LastExchange{command.session_id, command.seq,
                                  std::vector<uint8_t>(data, data + buffer.data_size), verdict,
                                  std::nullopt};
    interrupts_.supervisor_heartbeat_ns = steady_now_ns();  // a command is a sign of life too
    lockstep_.heartbeat_seen(steady_now_ns());
    lockstep_.acknowledge(command.utime);
  }

  if (command.kind == Cmd::KIND_RESET_LATCH) {
    JobResult result;
    result.session_id = command.session_id;
    result.seq = command.seq;
    result.kind = command.kind;
    set_reason(result.outcome, latched_ ? "latch reset (was: " + latch_reason_ +
                                              "); the next motion starts afresh"
                                        : std::string("nothing was latched"));
    latched_ = false;
    latch_reason_.clear();
    result.outcome.end_time_s = static_cast<double>(sim_utime_.load()) * 1e-6;
    publish_result(result);
    return;
  }
  if (command.kind == Cmd::KIND_RESET_WORLD) {  // a new simulated world: no latched stop in it
    latched_ = false;
    latch_reason_.clear();
  }
  if (command.kind == Cmd::KIND_STOP) {
    JobResult result;
    result.session_id = authenticated ? command.session_id : 0;
    result.seq = authenticated ? command.seq : 0;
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
    lockstep_.set_world(loop_->utime());
    physics_steps_ = loop_->steps();
    action_ticks_ = loop_->stack(core::RoverId::kSrr).ticks();
    link_sent_ = loop_->link().sent();
    link_lost_ = loop_->link().lost();
    if (pacer_) {
      std::lock_guard<std::mutex> lock(pacing_mutex_);
      pacing_ = pacer_->stats();
    }
    while (!results_.try_push(result)) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    io_wakeup_.notify();  // the result (and the observations before it) go out at once
    if (interrupts_.shutdown.load()) {
      std::lock_guard<std::mutex> lock(job_mutex_);
      if (quit_) return;
    }
  }
}

void ExecutiveNode::rebuild_world(const rcc::command_t& c) {
  PlantRequest request;
  request.seed = c.world_seed;
  if (c.set_start) request.start = TeamStart{c.start_x_m, c.start_y_m, c.start_yaw_rad, c.start_grasped};
  const double error_x_m = c.formation_error_x_m;
  const double error_y_m = c.formation_error_y_m;
  std::unique_ptr<core::Plant> rebuilt = plant_setup_.make_plant(request);
  const bool grasped = request.start ? request.start->grasped : plant_setup_.start_grasped;
  holding_mask_ = grasped ? kBothRovers : 0;
  loop_->rebind_plant(*rebuilt, static_cast<uint64_t>(c.world_seed));
  observation_->reseed(static_cast<uint64_t>(c.world_seed));
  plant_ = std::move(rebuilt);
  lockstep_.restart(loop_->utime(), steady_now_ns());  // the rebuilt world's clock starts again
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
      case Cmd::KIND_INDEPENDENT_CRAB:
      case Cmd::KIND_INDEPENDENT_TURN:
      case Cmd::KIND_ARM:
        o = loop_->run(job.request, interrupts_, pacer_.get(), lockstep_);
        return result;
      case Cmd::KIND_GRIP:
      case Cmd::KIND_RELEASE: {
        std::string missed;
        for (int r = 0; r < core::kRoverCount; ++r) {
          const auto id = static_cast<core::RoverId>(r);
          if (!job.request.rovers.has(id)) continue;
          const int bit = 1 << r;
          if (c.kind == Cmd::KIND_RELEASE) {
            plant_->release(id);
            holding_mask_ &= ~bit;
          } else if (!plant_->grip(id)) {
            missed += (missed.empty() ? "" : ", ") + std::string(core::rover_name(id));
          } else {
            holding_mask_ |= bit;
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
          const auto target = c.observe_target == Cmd::TARGET_STORAGE ? vision::ObserveTarget::kStorage
                                                                      : vision::ObserveTarget::kStructure;
          RoverObservation seen = observation_->observe(*plant_, id, c.observe_repeats, downscale,
                                                        target, &loop_->faults());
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
      case Cmd::KIND_INJECT_FAULT: {
        core::FaultSpec spec;
        const std::string why = core::check_fault(c.fault, c.rover, c.fault_start_s, c.fault_duration_s,
                                                  c.fault_magnitude, plant_->time_s(), &spec);
        if (!why.empty() || !loop_->faults().add(spec)) {
          o.status = MotionStatus::kFailed;
          o.failure = MotionFailure::kPlantFault;
          set_reason(o, why.empty() ? "fault schedule full (" +
                                          std::to_string(core::FaultSchedule::kCapacity) + " faults)"
                                    : why);
        } else {
          set_reason(o, "fault scheduled: " + core::describe(spec));
        }
        break;
      }
      case Cmd::KIND_SET_ROLES:
        loop_->set_leader(c.leader == "srr2k" ? core::RoverId::kSrr2k : core::RoverId::kSrr);
        set_reason(o, "leader = " + c.leader);
        break;
      case Cmd::KIND_RESET_WORLD:
        rebuild_world(c);
        o.start_time_s = 0.0;  // the rebuilt world's clock: its duration is the new world's settling
        set_reason(o, "world rebuilt with seed " + std::to_string(c.world_seed) +
                          (c.set_start ? ", team at (" + std::to_string(c.start_x_m) + ", " +
                                             std::to_string(c.start_y_m) + ") m heading " +
                                             std::to_string(c.start_yaw_rad) + " rad" +
                                             (c.start_grasped ? " holding a beam" : " without a beam")
                                       : std::string()) +
                          ", follower repositioned by (" + std::to_string(c.formation_error_x_m) +
                          ", " + std::to_string(c.formation_error_y_m) +
                          ") m; formation references kept");
        break;
      case Cmd::KIND_CAPTURE_REFERENCES: {
        loop_->settle_and_capture(kReferenceSettleS);
        const core::FormationReference srr = loop_->stack(core::RoverId::kSrr).reference();
        const core::FormationReference srr2k = loop_->stack(core::RoverId::kSrr2k).reference();
        set_reason(o, "formation references captured after " + std::to_string(kReferenceSettleS) +
                          " s at rest: srr T_Z0 " + std::to_string(srr.torque_z0_nm) + " N·m, F_Y0 " +
                          std::to_string(srr.force_y0_n) + " N; srr2k T_Z0 " +
                          std::to_string(srr2k.torque_z0_nm) + " N·m, F_Y0 " +
                          std::to_string(srr2k.force_y0_n) + " N");
        break;
      }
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
