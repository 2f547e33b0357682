// The executive process: LCM in and out, command admission, heartbeats, the watchdog and
// session ownership.
//
// Contract (lcm_types/command_t.lcm, command_ack_t.lcm, motion_result_t.lcm):
//   - every command_t received gets exactly one command_ack_t, accepted or rejected with a
//     reason code and a text naming the field, the value and what is accepted;
//   - a message on RCC_COMMAND that does not decode as command_t gets a REASON_MALFORMED ack
//     (session 0, seq 0) and changes nothing;
//   - every accepted command other than PING gets exactly one motion_result_t;
//   - a heartbeat on RCC_HEARTBEAT_EXECUTIVE every executive.heartbeat_period_s (wall clock);
//   - nothing thrown inside an LCM handler escapes it (errors are counted and reported).
// Not RT code: this is the I/O side. The fixed-rate control loop runs separately.
#pragma once

#include <atomic>
#include <cstdint>
#include <string>

#include <lcm/lcm-cpp.hpp>

#include "rcc/command_t.hpp"
#include "rcc/config/rcc_config.h"
#include "rcc/executive/command_check.h"

namespace rcc::executive {

inline constexpr const char* kExecutiveVersion = "0.1.0";

struct NodeCounters {
  int64_t commands = 0;     // every message on RCC_COMMAND
  int64_t accepted = 0;
  int64_t rejected = 0;
  int64_t malformed = 0;
  int64_t handler_errors = 0;
};

class ExecutiveNode {
 public:
  ExecutiveNode(config::RccConfig config, std::string lcm_url);

  /// The LCM self-test; "" on success, else the failure with the fix to print.
  std::string self_test(double timeout_s = 1.0);

  /// Serves until `stop` becomes true (set by SIGINT/SIGTERM), then publishes a last heartbeat.
  /// Returns the process exit code.
  int run(const std::atomic<bool>& stop);

  const NodeCounters& counters() const { return counters_; }

 private:
  void on_command(const lcm::ReceiveBuffer* buffer, const std::string& channel);
  void on_supervisor_heartbeat(const lcm::ReceiveBuffer* buffer, const std::string& channel);
  void handle_command(const rcc::command_t& command);
  void execute(const rcc::command_t& command);
  void publish_ack(const rcc::command_t& command, const CommandVerdict& verdict);
  void publish_result(const rcc::command_t& command, int8_t status, int16_t reason_code,
                      const std::string& reason);
  void publish_heartbeat();

  config::RccConfig config_;
  std::string lcm_url_;
  lcm::LCM lcm_;
  SessionTracker sessions_;
  NodeCounters counters_;
  int64_t heartbeat_count_ = 0;
  int64_t sim_utime_ = 0;   // simulated time; frozen while idle in --fast
  int8_t state_ = 0;        // heartbeat_t::STATE_*
};

/// Wall clock in seconds (steady, for intervals) and in µs since the epoch (for messages).
double steady_now_s();
int64_t wall_utime_now();

}  // namespace rcc::executive
