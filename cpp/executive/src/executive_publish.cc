// The executive's publishing (see executive_node.h): acks and results, heartbeats, the loop
// status, observations and the telemetry the control thread hands over through its rings, every
// message signed (signed_publish.h): answers with their session's key (key_for), telemetry and a
// hello's ack with the long-term key.
// All of it runs on the I/O thread; the control thread never touches LCM.
#include <algorithm>
#include <iterator>
#include <vector>

#include "rcc/command_ack_t.hpp"
#include "rcc/fiducial_observation_t.hpp"
#include "rcc/heartbeat_t.hpp"
#include "rcc/image_t.hpp"
#include "rcc/loop_status_t.hpp"
#include "rcc/motion_result_t.hpp"
#include "rcc/rover_status_t.hpp"
#include "rcc/safety_event_t.hpp"
#include "rcc/sim_truth_t.hpp"
#include "rcc/wrench_t.hpp"
#include "rcc/executive/executive_node.h"
#include "rcc/executive/lcm_messages.h"
#include "rcc_channels.h"
#include "signed_publish.h"

namespace rcc::executive {
namespace {

const char* wrench_channel(int rover) {
  return rover == 0 ? channels::kRCC_WRENCH_SRR : channels::kRCC_WRENCH_SRR2K;
}
const char* status_channel(int rover) {
  return rover == 0 ? channels::kRCC_ROVER_STATUS_SRR : channels::kRCC_ROVER_STATUS_SRR2K;
}

}  // namespace

void ExecutiveNode::publish_ack(const rcc::command_t& command, const CommandVerdict& verdict,
                               const Nonce& executive_nonce) {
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
  nonce_to_halves(executive_nonce, ack.session_nonce_high, ack.session_nonce_low);
  // A hello's ack (with or without a nonce) is signed with the long-term key: the supervisor
  // derives the session key from it.
  publish_signed(channels::kRCC_COMMAND_ACK, ack,
                 command.kind == rcc::command_t::KIND_HELLO ? long_term_key() : key_for(command.session_id));
}

void ExecutiveNode::publish_result(const JobResult& job) {
  const rcc::motion_result_t result = to_message(job);
  if (result.reason_code == rcc::motion_result_t::REASON_SAFETY_STOP ||
      result.reason_code == rcc::motion_result_t::REASON_WATCHDOG) {
    latched_ = true;
    latch_reason_ = kind_name(result.kind) + " seq " + std::to_string(result.seq) + ": " + result.reason;
  }
  publish_signed(channels::kRCC_MOTION_RESULT, result, key_for(result.session_id));
  if (job.session_id == last_exchange_.session_id && job.seq == last_exchange_.seq) {
    last_exchange_.result = result;
  }
}

void ExecutiveNode::publish_heartbeat() {
  rcc::heartbeat_t heartbeat{};
  heartbeat.utime = lockstep_.world_utime();  // the world's clock now, also mid-motion
  heartbeat.wall_utime = wall_utime_now();
  heartbeat.sender = "rcc-executive";
  heartbeat.version = kExecutiveVersion;
  heartbeat.session_id = sessions_.owner();
  heartbeat.count = ++heartbeat_count_;
  heartbeat.state = busy_.load() ? rcc::heartbeat_t::STATE_MOVING
                    : latched_    ? rcc::heartbeat_t::STATE_STOPPED
                                  : rcc::heartbeat_t::STATE_IDLE;
  publish_signed(channels::kRCC_HEARTBEAT_EXECUTIVE, heartbeat, long_term_key());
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
  status.commands_resent = counters_.resent.load();
  status.auth_rejected = counters_.auth_rejected.load();
  status.replay_rejected = counters_.replay_rejected.load();
  status.seq_gaps = seq_gaps_.gaps();
  status.seq_gaps_recovered = seq_gaps_.recovered();
  status.seq_gaps_open = seq_gaps_.open();
  status.receive_overruns = receive_filtered_ ? -1 : udp_receive_drops();
  status.malformed_dropped = counters_.malformed.load();
  status.unauthenticated_unanswered = counters_.unauthenticated_unanswered.load();
  status.lockstep_waits = lockstep_.waits();
  publish_signed(channels::kRCC_LOOP_STATUS, status, long_term_key());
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
    const bool srr = item.observation.rover == core::RoverId::kSrr;
    const rcc::fiducial_observation_t message = to_message(item.observation, item.session_id, item.seq);
    publish_signed(srr ? channels::kRCC_OBSERVATION_SRR : channels::kRCC_OBSERVATION_SRR2K, message,
                   key_for(item.session_id));
    if (item.session_id == last_exchange_.session_id && item.seq == last_exchange_.seq) {
      last_exchange_.observations.push_back(message);
    }
    if (!item.observation.has_images) continue;
    for (const bool left : {true, false}) {
      const rcc::image_t image = to_image(item.observation, left, item.session_id, item.seq);
      publish_signed(srr ? channels::kRCC_IMAGE_SRR : channels::kRCC_IMAGE_SRR2K, image, key_for(item.session_id));
    }
  }
}

void ExecutiveNode::drain_records() {
  WrenchBatchRecord batch;
  while (telemetry_.wrenches.try_pop(batch)) {
    const rcc::wrench_t message = to_message(batch);
    publish_signed(wrench_channel(batch.rover), message, long_term_key());
  }
  RoverStatusRecord status;
  while (telemetry_.statuses.try_pop(status)) {
    const rcc::rover_status_t message = to_message(status);
    publish_signed(status_channel(status.rover), message, long_term_key());
  }
  SafetyRecord safety;
  while (telemetry_.safety.try_pop(safety)) {
    const rcc::safety_event_t message = to_message(safety, sessions_.owner(), sessions_.last_seq());
    publish_signed(channels::kRCC_SAFETY_EVENT, message, long_term_key());
  }
  TruthRecord truth;
  while (telemetry_.truth.try_pop(truth)) {
    const rcc::sim_truth_t message = to_message(truth);
    publish_signed(channels::kSIM_TRUTH, message, long_term_key());
  }
}

}  // namespace rcc::executive
