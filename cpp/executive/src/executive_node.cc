// The executive process's I/O side (see executive_node.h).
#include "rcc/executive/executive_node.h"

#include <chrono>
#include <cstdio>
#include <exception>

#include "rcc/command_ack_t.hpp"
#include "rcc/heartbeat_t.hpp"
#include "rcc/motion_result_t.hpp"
#include "rcc/executive/lcm_self_test.h"
#include "rcc_channels.h"

namespace rcc::executive {

double steady_now_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

int64_t wall_utime_now() {
  return std::chrono::duration_cast<std::chrono::microseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

ExecutiveNode::ExecutiveNode(config::RccConfig config, std::string lcm_url)
    : config_(std::move(config)),
      lcm_url_(std::move(lcm_url)),
      lcm_(lcm_url_),
      sessions_(config_.executive.session_timeout_s) {}

std::string ExecutiveNode::self_test(double timeout_s) { return lcm_self_test(lcm_, lcm_url_, timeout_s); }

int ExecutiveNode::run(const std::atomic<bool>& stop) {
  lcm_.subscribe(channels::kRCC_COMMAND, &ExecutiveNode::on_command, this);
  lcm_.subscribe(channels::kRCC_HEARTBEAT_SUPERVISOR, &ExecutiveNode::on_supervisor_heartbeat, this);
  double next_heartbeat_s = steady_now_s();
  while (!stop.load()) {
    const double now = steady_now_s();
    if (now >= next_heartbeat_s) {
      publish_heartbeat();
      next_heartbeat_s += config_.executive.heartbeat_period_s;
      if (next_heartbeat_s < now) next_heartbeat_s = now + config_.executive.heartbeat_period_s;
    }
    const int wait_ms = static_cast<int>(std::max(0.0, (next_heartbeat_s - now) * 1000.0)) + 1;
    if (lcm_.handleTimeout(std::min(wait_ms, 50)) < 0) {
      if (stop.load()) break;  // interrupted by the stop signal
      std::fprintf(stderr, "rcc-executive: LCM receive failed on %s\n", lcm_url_.c_str());
      return 1;
    }
  }
  publish_heartbeat();
  return 0;
}

void ExecutiveNode::on_command(const lcm::ReceiveBuffer* buffer, const std::string&) {
  // Never let an exception cross LCM's C frames.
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
  } catch (...) {
    ++counters_.handler_errors;
  }
}

void ExecutiveNode::handle_command(const rcc::command_t& command) {
  const double now = steady_now_s();
  const bool busy = state_ == rcc::heartbeat_t::STATE_MOVING;
  CommandVerdict verdict = admit(command, sessions_, busy, now);
  if (verdict.accepted && is_motion_kind(command.kind)) {
    verdict = CommandVerdict::reject(
        rcc::command_ack_t::REASON_NOT_AVAILABLE,
        kind_name(command.kind) +
            " is a valid command but this executive has no plant yet (the ODE world and the "
            "motion executor are not built in); accepted now: ping, stop, set_roles");
  }
  publish_ack(command, verdict);
  if (!verdict.accepted) {
    ++counters_.rejected;
    return;
  }
  ++counters_.accepted;
  if (command.kind == rcc::command_t::KIND_PING) return;
  sessions_.record_accepted(command, now);
  execute(command);
}

void ExecutiveNode::execute(const rcc::command_t& command) {
  using Result = rcc::motion_result_t;
  switch (command.kind) {
    case rcc::command_t::KIND_STOP:
      state_ = rcc::heartbeat_t::STATE_IDLE;
      publish_result(command, Result::STATUS_DONE, Result::REASON_NONE, "stopped: nothing was moving");
      break;
    case rcc::command_t::KIND_SET_ROLES:
      config_.formation.leader = command.leader;
      publish_result(command, Result::STATUS_DONE, Result::REASON_NONE,
                     "leader = " + command.leader);
      break;
    default:
      publish_result(command, Result::STATUS_FAILED, Result::REASON_PLANT_FAULT,
                     kind_name(command.kind) + " has no executor");
  }
}

void ExecutiveNode::publish_ack(const rcc::command_t& command, const CommandVerdict& verdict) {
  rcc::command_ack_t ack{};
  ack.utime = sim_utime_;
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

void ExecutiveNode::publish_result(const rcc::command_t& command, int8_t status,
                                   int16_t reason_code, const std::string& reason) {
  rcc::motion_result_t result{};
  result.utime = sim_utime_;
  result.session_id = command.session_id;
  result.seq = command.seq;
  result.kind = command.kind;
  result.status = status;
  result.reason_code = reason_code;
  result.reason = reason;
  lcm_.publish(channels::kRCC_MOTION_RESULT, &result);
}

void ExecutiveNode::publish_heartbeat() {
  rcc::heartbeat_t heartbeat{};
  heartbeat.utime = sim_utime_;
  heartbeat.wall_utime = wall_utime_now();
  heartbeat.sender = "rcc-executive";
  heartbeat.version = kExecutiveVersion;
  heartbeat.session_id = sessions_.owner();
  heartbeat.count = ++heartbeat_count_;
  heartbeat.state = state_;
  lcm_.publish(channels::kRCC_HEARTBEAT_EXECUTIVE, &heartbeat);
}

}  // namespace rcc::executive
