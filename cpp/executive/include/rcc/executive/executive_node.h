// The executive process: two threads.
//
//   I/O thread (run()):  LCM in and out — command admission and acknowledgement, supervisor
//                        heartbeats (the watchdog), executive heartbeats and loop status, and the
//                        publishing of everything the control thread hands over (wrench samples,
//                        rover status per tick, safety events, truth, results).
//   control thread:      owns the plant (built by the PlantSetup's factory, plant_factory.h:
//                        the simulated world in rcc-executive), the ControlLoop and the stereo
//                        observation; executes one job at a time (a motion, an observation,
//                        grip/release, set roles, reset world: each kind's handler,
//                        command_kinds.h) and hands back its outcome. Between jobs it waits and
//                        the world is frozen.
//
// Contract (lcm_types/command_t.lcm, command_ack_t.lcm, motion_result_t.lcm):
//   - every command_t received gets exactly one command_ack_t, accepted or rejected with a
//     reason code and a text naming the field, the value and what is accepted, except the
//     anonymous rejections (REASON_UNAUTHENTICATED, REASON_EXPIRED: session 0, seq 0), which are
//     answered at most executive.unauthenticated_ack_rate_hz per second and otherwise counted
//     (loop_status_t.unauthenticated_unanswered); a message on RCC_COMMAND or
//     RCC_HEARTBEAT_SUPERVISOR that does not decode is counted (malformed_dropped), never
//     answered: junk is not amplified;
//   - every message the executive publishes is signed with its key (signed_publish.h): acks,
//     results, observations, images, heartbeats, loop status, config, rover status, wrench,
//     safety events and truth; answers carry the (session, seq) of the command they answer;
//   - every accepted command other than PING gets exactly one motion_result_t (one execution);
//   - a re-sent command (the owner's last accepted seq again, byte for byte the same message but
//     for wall_utime and mac, so that it may be signed afresh, and inside the replay window like
//     every command) is not executed again: it gets its
//     original ack again, and its observations and result again once there are (the
//     supervisor's remedy for a lost ack or result; counted as `resent`);
//   - admission (command_check.h) decides every ack; ping, stop and reset_latch are answered on
//     the I/O thread at once, every other accepted kind becomes one job of the control thread;
//   - while a job runs only STOP and PING are accepted (REASON_BUSY);
//   - a motion stops, and its result says why, when the supervisor's heartbeats stop for
//     executive.watchdog_timeout_s (wall clock, --realtime); in --fast the world runs in lockstep
//     with the supervisor (lockstep.h: it waits when the supervisor lags, and the motion stops
//     when the supervisor is silent for executive.liveness_timeout_s); nothing resumes by itself;
//   - session keys (session_keys.h): a session's KIND_HELLO (signed with the long-term key)
//     is answered with the executive's nonce (ack signed with the long-term key); from then on
//     the session's commands and heartbeats are taken only with the session's key, and its
//     answers (acks, results, observations, images) are signed with it; a message of that session
//     signed with the long-term key is refused (REASON_UNAUTHENTICATED naming the session key;
//     auth_rejected). A session that sent no hello is served with the long-term key. Telemetry
//     (heartbeats, loop status, config, rover status, wrench, safety events, truth) and anonymous
//     rejections (session 0) are signed with the long-term key;
//   - authentication (message_auth.h): with a key, a command or supervisor heartbeat whose mac
//     is missing or wrong is rejected (REASON_UNAUTHENTICATED, ack with session 0 and seq 0, so
//     that no session takes it for the answer to its own command) and counted (auth_rejected); an
//     authentic one whose wall_utime is outside executive.auth_window_s, or a heartbeat whose
//     count is not above the session's last, is rejected as a replay (REASON_EXPIRED,
//     replay_rejected). Neither changes any state: no watchdog feed, no lockstep acknowledgement,
//     no seq, no ownership. With executive.open_stop a STOP without a valid mac is still taken,
//     as a foreign stop (it claims nothing). Without a key (--insecure-no-auth) macs are not
//     checked (the replay checks still are);
//   - loss is visible on RCC_LOOP_STATUS: seqs skipped in a session's commands (seq_gaps.h:
//     opened, recovered by a re-send, still open) and the kernel's drops on the receive socket;
//   - safety latch: a motion that ends in a safety stop or a watchdog stop latches; until the
//     owner's authenticated KIND_RESET_LATCH (or a KIND_RESET_WORLD: a new simulated world) every
//     kind that moves hardware is refused (REASON_LATCHED, naming the stop) and the heartbeat
//     says STATE_STOPPED; after the reset a new motion is needed (nothing resumes);
//   - nothing thrown inside an LCM handler escapes it.
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <unordered_map>
#include <vector>

#include <lcm/lcm-cpp.hpp>

#include "rcc/command_t.hpp"
#include "rcc/fiducial_observation_t.hpp"
#include "rcc/motion_result_t.hpp"
#include "rcc/config/rcc_config.h"
#include "rcc/core/plant.h"
#include "rcc/executive/command_check.h"
#include "rcc/executive/control_loop.h"
#include "rcc/executive/io_wakeup.h"
#include "rcc/executive/lockstep.h"
#include "rcc/executive/message_auth.h"
#include "rcc/executive/seq_gaps.h"
#include "rcc/executive/session_keys.h"
#include "rcc/executive/observation_service.h"
#include "rcc/executive/plant_factory.h"
#include "rcc/executive/telemetry.h"
#include "rcc/executive/token_bucket.h"

namespace rcc::gate {
class UdpmReceiver;
}  // namespace rcc::gate

namespace rcc::executive {

inline constexpr const char* kExecutiveVersion = RCC_VERSION;  // the project version (CMake)

struct NodeOptions {
  std::string lcm_url = "udpm://239.255.76.67:7667?ttl=0";
  double realtime_factor = 0.0;  // 0: --fast
  std::optional<MacKey> key;     // none: --insecure-no-auth (macs are not checked)
};

struct NodeCounters {
  std::atomic<int64_t> commands{0};  // every message on RCC_COMMAND
  std::atomic<int64_t> accepted{0};
  std::atomic<int64_t> rejected{0};
  std::atomic<int64_t> malformed{0};
  std::atomic<int64_t> handler_errors{0};
  std::atomic<int64_t> resent{0};    // re-sent commands answered from the last exchange
  std::atomic<int64_t> auth_rejected{0};    // commands and heartbeats with a missing or wrong mac
  // ... of them, signed with the long-term key for a session that has a session key
  std::atomic<int64_t> long_term_key_rejected{0};
  std::atomic<int64_t> replay_rejected{0};  // authentic but outside the window / count not above
  std::atomic<int64_t> unauthenticated_unanswered{0};  // anonymous rejections over the rate limit
};

/// A job for the control thread.
struct Job {
  rcc::command_t command;
  MotionRequest request;   // for motion kinds
};


class ExecutiveNode {
 public:
  /// Builds the plant through `plant.make_plant` (not RT: takes a moment). Throws on an invalid
  /// configuration or a plant that cannot be built.
  ExecutiveNode(const config::RccConfig& config, PlantSetup plant, NodeOptions options);
  ~ExecutiveNode();

  /// The LCM self-test; "" on success, else the failure with the fix to print.
  std::string self_test(double timeout_s = 1.0);

  /// Serves until `stop` becomes true (SIGINT/SIGTERM), then stops any motion, joins the control
  /// thread and publishes a last heartbeat. Returns the process exit code.
  int run(const std::atomic<bool>& stop);

  const NodeCounters& counters() const { return counters_; }

  /// Publishes the effective configuration once on RCC_CONFIG (config_t): the files and
  /// overrides it was loaded from and `listing`, its to_toml (the whole document of the run,
  /// which the supervisor hashes); call before run().
  void publish_config(const std::vector<std::string>& files, const std::vector<std::string>& overrides,
                      const std::string& listing);

 private:
  // I/O thread: decoding, authentication and admission of commands and heartbeats, and the
  // answers given at once (executive_admission.cc).
  /// What waits on the input: at most a batch of packets (udpm) or one message (LCM); <0 on error.
  int receive();
  void on_command(const lcm::ReceiveBuffer* buffer, const std::string& channel);
  void on_supervisor_heartbeat(const lcm::ReceiveBuffer* buffer, const std::string& channel);
  /// `authenticated` false only for an open STOP (executive.open_stop) without a valid mac.
  void handle_command(const rcc::command_t& command, const lcm::ReceiveBuffer& buffer,
                      bool authenticated = true);
  AdmissionState admission_state(double wall_now_s, bool authenticated) const;
  /// A decoded command whose mac is missing or wrong: counted, answered within the rate limit.
  void reject_unauthenticated(const rcc::command_t& command, const lcm::ReceiveBuffer& buffer);
  /// A REASON_UNAUTHENTICATED or REASON_EXPIRED ack (session 0, seq 0), rate limited.
  void reject_anonymously(const rcc::command_t& command, int16_t reason_code, const std::string& reason);
  /// True when the buffer's mac is right for `key` (always, with nullptr: no key).
  bool authentic(const lcm::ReceiveBuffer& buffer, const MacKey* key) const;
  /// The long-term key (nullptr without a key).
  const MacKey* long_term_key() const { return options_.key ? &*options_.key : nullptr; }
  /// The key of a session's messages: its session key once its hello was answered, else the
  /// long-term key (nullptr without a key).
  const MacKey* key_for(int64_t session_id) const;
  /// A hello (authentic, in the window): admission, then the session's key (session_keys.h),
  /// answered with the executive's nonce in an ack signed with the long-term key.
  void answer_hello(const rcc::command_t& command);
  /// Why an authentic-looking message of `session_id` failed its mac (counted as such).
  std::string mac_failure(const lcm::ReceiveBuffer& buffer, int64_t session_id);
  /// "" when `wall_utime` is inside the replay window, else why not.
  std::string outside_window(int64_t wall_utime) const;
  /// True (and answered) when `command` re-sends the owner's last accepted command.
  bool answer_resend(const rcc::command_t& command, const lcm::ReceiveBuffer& buffer);
  /// An accepted command of the owner: its session and seq, the exchange a re-send is answered
  /// from, and a sign of life (watchdog, lockstep acknowledgement).
  void record_exchange(const rcc::command_t& command, const lcm::ReceiveBuffer& buffer,
                       const CommandVerdict& verdict, double wall_now_s);
  void answer_reset_latch(const rcc::command_t& command);
  void answer_stop(const rcc::command_t& command, bool authenticated);
  void clear_latch();
  void queue_job(const rcc::command_t& command);
  MotionRequest to_request(const rcc::command_t& command) const;

  // I/O thread: publishing (executive_publish.cc, config_publisher.cc).
  /// `executive_nonce`: a hello's answer (zeros in every other ack).
  void publish_ack(const rcc::command_t& command, const CommandVerdict& verdict,
                   const Nonce& executive_nonce = Nonce{});
  void publish_result(const JobResult& result);
  /// Publishes an ack or a result signed with the key (its trailing mac, as command_t's), so that
  /// the supervisor can tell the executive's answers from forged ones; unsigned without a key.
  template <class Message>
  void publish_signed(const char* channel, Message message, const MacKey* key);
  void publish_heartbeat();
  void publish_loop_status();
  void drain_telemetry();  // records, then results (each result after the records before it)
  void drain_records();
  void publish_observations();

  // Control thread: one job at a time, each by its kind's handler (command_kinds.h;
  // control_jobs.cc).
  void control_main();
  JobResult execute(const Job& job);
  /// The handler of a job kind: fills the job's outcome (its reason, a failure).
  using JobHandler = void (ExecutiveNode::*)(const Job& job, MotionOutcome& outcome);
  static JobHandler job_handler(Handler handler);
  void grip_or_release(const Job& job, MotionOutcome& outcome);
  void observe(const Job& job, MotionOutcome& outcome);
  void inject_fault(const Job& job, MotionOutcome& outcome);
  void set_roles(const Job& job, MotionOutcome& outcome);
  void reset_world(const Job& job, MotionOutcome& outcome);
  void capture_references(const Job& job, MotionOutcome& outcome);
  /// KIND_RESET_WORLD: a new world from the command's seed (and start pose, when set_start), then
  /// the follower moved by the formation error; the stacks and their references are kept.
  void rebuild_world(const rcc::command_t& command);
  /// After a job: the counters and clocks the I/O thread reports.
  void publish_job_counters();

  config::RccConfig config_;
  PlantSetup plant_setup_;
  NodeOptions options_;
  lcm::LCM lcm_;  // publishes; receives only where the URL is not udpm://
  // On udpm:// the two subscribed channels are read from a socket of the node's own, many packets
  // per system call (rcc/gate/udpm_receiver.h), not through LCM's receive thread and its pipe
  // (one wake-up per packet, a junk flood's and the node's own telemetry's included).
  struct Inbound;
  std::unique_ptr<Inbound> inbound_;
  bool receive_filtered_ = false;  // the kernel filters inbound_'s socket: its drop count is not overruns
  SessionTracker sessions_;
  NodeCounters counters_;
  int64_t heartbeat_count_ = 0;
  // Newest authentic heartbeat count per session (I/O thread): a count not above it is a replay.
  // Only key holders can add entries; bounded (cleared at kMaxBeatSessions).
  static constexpr std::size_t kMaxBeatSessions = 64;
  std::unordered_map<int64_t, int64_t> beat_counts_;
  SeqGaps seq_gaps_;  // authentic commands' seqs per session (I/O thread)
  SessionKeys session_keys_;  // the sessions' keys, from their hellos (I/O thread)
  // The anonymous rejections' rate limit (I/O thread; executive.unauthenticated_ack_rate_hz).
  TokenBucket anonymous_acks_{config_.executive.unauthenticated_ack_rate_hz};
  // The safety latch (I/O thread): set by a safety or watchdog stop's result.
  bool latched_ = false;
  std::string latch_reason_;

  // The owner's last accepted command (I/O thread only): what a re-send is answered with.
  struct LastExchange {
    int64_t session_id = 0;
    int64_t seq = 0;
    std::vector<uint8_t> bytes;               // the command as received
    CommandVerdict verdict;                   // its ack
    std::optional<rcc::motion_result_t> result;  // its result, once published
    std::vector<rcc::fiducial_observation_t> observations;  // an observe's answers (no images)
  };
  LastExchange last_exchange_;

  // Shared between the threads.
  Telemetry telemetry_;
  Interrupts interrupts_;
  Lockstep lockstep_;
  IoWakeup io_wakeup_;  // the control thread's beacon requests wake the I/O thread at once
  SpscRing<JobResult> results_{16};
  std::atomic<bool> busy_{false};
  std::atomic<int64_t> sim_utime_{0};
  std::atomic<int64_t> physics_steps_{0};
  std::atomic<int64_t> action_ticks_{0};
  std::atomic<double> last_real_time_factor_{0.0};
  std::atomic<int64_t> link_sent_{0};
  std::atomic<int64_t> link_lost_{0};
  // Which grippers hold a beam (bit 1 << RoverId), as the executive commanded them: set by a
  // grip that caught its beam end, cleared by a release, set from the start pose by a world
  // reset. Written by the control thread between jobs; read by admission (independent crabs).
  std::atomic<int> holding_mask_{0};
  std::mutex job_mutex_;
  std::condition_variable job_ready_;
  std::optional<Job> pending_job_;
  bool quit_ = false;
  std::mutex pacing_mutex_;
  PacingStats pacing_;

  // Observations (with their images) made by the control thread, published by the I/O thread
  // before the observe command's result. Not a real-time path.
  struct PendingObservation {
    int64_t session_id;
    int64_t seq;
    RoverObservation observation;
  };
  std::mutex observations_mutex_;
  std::vector<PendingObservation> observations_out_;

  // Control thread only.
  std::unique_ptr<ObservationService> observation_;
  std::unique_ptr<core::Plant> plant_;
  std::unique_ptr<ControlLoop> loop_;
  std::unique_ptr<Pacer> pacer_;
  std::thread control_thread_;
};

/// Wall clock in seconds (steady, for intervals) and in µs since the epoch (for messages).
double steady_now_s();
int64_t steady_now_ns();
int64_t wall_utime_now();

}  // namespace rcc::executive
