// The executive's I/O thread: decoding and authenticating what arrives on RCC_COMMAND and
// RCC_HEARTBEAT_SUPERVISOR (undecodable input is counted, never answered; a command with a wrong
// mac is answered at a bounded rate), admission (command_check.h), re-sends inside the replay
// window, and the answers given at once:
// ping, stop, reset_latch; every other accepted command is queued as the control thread's job
// (see executive_node.h for the contract).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <vector>

#include "rcc/command_ack_t.hpp"
#include "rcc/fiducial_observation_t.hpp"
#include "rcc/heartbeat_t.hpp"
#include "rcc/executive/executive_node.h"
#include "rcc/executive/safe_decode.h"
#include "rcc_channels.h"
#include "node_common.h"
#include "signed_publish.h"

namespace rcc::executive {
namespace {

using Cmd = rcc::command_t;

}  // namespace

void ExecutiveNode::on_command(const lcm::ReceiveBuffer* buffer, const std::string&) {
  try {
    ++counters_.commands;
    rcc::command_t command;
    if (!decode_whole(command, buffer->data, buffer->data_size)) {
      ++counters_.malformed;  // counted (loop_status_t.malformed_dropped), never answered
      return;
    }
    // A hello is signed with the long-term key; every other command with its session's key once
    // the session has one (key_for).
    const MacKey* key = command.kind == Cmd::KIND_HELLO ? long_term_key() : key_for(command.session_id);
    if (!authentic(*buffer, key)) {
      if (config_.executive.open_stop && command.kind == Cmd::KIND_STOP) {
        handle_command(command, *buffer, /*authenticated=*/false);
        return;
      }
      reject_unauthenticated(command, *buffer);
      return;
    }
    // The replay window first: a re-send is answered only while it is fresh, so that a captured
    // command cannot make the executive publish its answers again at any age.
    if (const std::string why = outside_window(command.wall_utime); !why.empty()) {
      ++counters_.replay_rejected;
      reject_anonymously(command, rcc::command_ack_t::REASON_EXPIRED,
                         kind_name(command.kind) + " of session " +
                             std::to_string(command.session_id) + " seq " +
                             std::to_string(command.seq) + ": " + why);
      return;
    }
    if (command.kind == Cmd::KIND_HELLO) {
      answer_hello(command);
      return;
    }
    if (answer_resend(command, *buffer)) return;  // the same authentic bytes: changes nothing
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

void ExecutiveNode::reject_unauthenticated(const rcc::command_t& command,
                                           const lcm::ReceiveBuffer& buffer) {
  const int64_t session = command.kind == Cmd::KIND_HELLO ? 0 : command.session_id;
  reject_anonymously(command, rcc::command_ack_t::REASON_UNAUTHENTICATED,
                     mac_failure(buffer, session) + " on a " + kind_name(command.kind) +
                         " claiming session " + std::to_string(command.session_id) + " seq " +
                         std::to_string(command.seq));
}

void ExecutiveNode::reject_anonymously(const rcc::command_t& command, int16_t reason_code,
                                       const std::string& reason) {
  ++counters_.rejected;
  if (!anonymous_acks_.take(steady_now_s())) {
    ++counters_.unauthenticated_unanswered;  // over the rate limit: counted, not answered
    return;
  }
  rcc::command_t anonymous{};  // session 0, seq 0: no session takes it for its own answer
  anonymous.kind = command.kind;
  publish_ack(anonymous, CommandVerdict::reject(reason_code, reason));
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
    if (!decode_whole(heartbeat, buffer->data, buffer->data_size)) {
      ++counters_.malformed;
      return;
    }
    if (!authentic(*buffer, key_for(heartbeat.session_id))) {
      mac_failure(*buffer, heartbeat.session_id);  // counted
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
    publish_signed(o.rover == "srr" ? channels::kRCC_OBSERVATION_SRR : channels::kRCC_OBSERVATION_SRR2K, o,
                   key_for(o.session_id));
  }
  if (last.result) publish_signed(channels::kRCC_MOTION_RESULT, *last.result, key_for(last.result->session_id));
  return true;
}

void ExecutiveNode::handle_command(const rcc::command_t& command, const lcm::ReceiveBuffer& buffer,
                                   bool authenticated) {
  const double now = steady_now_s();
  const CommandVerdict verdict = admit(command, admission_state(now, authenticated));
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
  const Handler handler = find_kind(command.kind)->handler;  // accepted: a known kind
  if (handler == Handler::kIoPing) return;
  if (authenticated && !is_foreign_stop(command, sessions_)) {
    record_exchange(command, buffer, verdict, now);
  }
  switch (handler) {
    case Handler::kIoResetLatch: answer_reset_latch(command); return;
    case Handler::kIoStop: answer_stop(command, authenticated); return;
    case Handler::kJobResetWorld: clear_latch(); break;  // a new simulated world: no latched stop in it
    default: break;
  }
  queue_job(command);
}

AdmissionState ExecutiveNode::admission_state(double wall_now_s, bool authenticated) const {
  return AdmissionState{sessions_,
                        busy_.load(),
                        wall_now_s,
                        authenticated,
                        static_cast<double>(sim_utime_.load()) * 1e-6,
                        latched_ ? &latch_reason_ : nullptr,
                        holding_mask_.load()};
}

void ExecutiveNode::record_exchange(const rcc::command_t& command, const lcm::ReceiveBuffer& buffer,
                                    const CommandVerdict& verdict, double wall_now_s) {
  sessions_.record_accepted(command, wall_now_s);
  const auto* data = static_cast<const uint8_t*>(buffer.data);
  last_exchange_ = LastExchange{command.session_id, command.seq,
                                std::vector<uint8_t>(data, data + buffer.data_size), verdict,
                                std::nullopt, {}};
  interrupts_.supervisor_heartbeat_ns = steady_now_ns();  // a command is a sign of life too
  lockstep_.heartbeat_seen(steady_now_ns());
  lockstep_.acknowledge(command.utime);
}

void ExecutiveNode::answer_reset_latch(const rcc::command_t& command) {
  JobResult result;
  result.session_id = command.session_id;
  result.seq = command.seq;
  result.kind = command.kind;
  set_reason(result.outcome, latched_ ? "latch reset (was: " + latch_reason_ +
                                            "); the next motion starts afresh"
                                      : std::string("nothing was latched"));
  clear_latch();
  result.outcome.end_time_s = static_cast<double>(sim_utime_.load()) * 1e-6;
  publish_result(result);
}

void ExecutiveNode::answer_stop(const rcc::command_t& command, bool authenticated) {
  JobResult result;
  result.session_id = authenticated ? command.session_id : 0;
  result.seq = authenticated ? command.seq : 0;
  result.kind = command.kind;
  set_reason(result.outcome, busy_.load() ? "stop requested: the running job stops now"
                                          : "stopped: nothing was moving");
  if (busy_.load()) interrupts_.stop = true;
  result.outcome.end_time_s = static_cast<double>(sim_utime_.load()) * 1e-6;
  publish_result(result);
}

void ExecutiveNode::clear_latch() {
  latched_ = false;
  latch_reason_.clear();
}

void ExecutiveNode::queue_job(const rcc::command_t& command) {
  {
    std::lock_guard<std::mutex> lock(job_mutex_);
    interrupts_.stop = false;
    pending_job_ = Job{command, to_request(command)};
    busy_ = true;
  }
  job_ready_.notify_one();
}

MotionRequest ExecutiveNode::to_request(const rcc::command_t& c) const {
  MotionRequest r;
  const KindSpec* spec = find_kind(c.kind);
  r.kind = spec != nullptr ? spec->motion : MotionKind::kNone;
  r.distance_m = c.distance_m;
  r.angle_rad = c.angle_rad;
  const bool crab = r.kind == MotionKind::kCrab || r.kind == MotionKind::kIndependentCrab;
  const double default_speed_cmps = crab
                                        ? config_.control.crab.base_speed_cmps
                                        : config_.control.drive.base_speed_cmps;
  r.base_speed_mps = c.speed_mps > 0.0 ? c.speed_mps : default_speed_cmps * 0.01;
  r.velocity_control = c.velocity_control;
  r.relief = c.relief;
  r.formation_law = c.formation_law == rcc::command_t::FORMATION_DEFAULT
                        ? core::formation_law_named(config_.control.formation)
                        : static_cast<core::FormationLaw>(c.formation_law);
  r.leader_delay_s = c.leader_delay_s >= 0.0 ? c.leader_delay_s : config_.formation.leader_delay_s;
  r.own_distance_m = {c.srr_distance_m, c.srr2k_distance_m};
  r.own_angle_rad = {c.srr_angle_rad, c.srr2k_angle_rad};
  r.arm.lift_m = c.arm_height_m;
  r.arm.extend_m = c.arm_reach_m;
  r.rovers.srr = c.rover.empty() || c.rover == "srr";
  r.rovers.srr2k = c.rover.empty() || c.rover == "srr2k";
  return r;
}

}  // namespace rcc::executive
