// The executive process: construction, the I/O thread's loop and shutdown (see
// executive_node.h). Admission and the I/O thread's answers are in executive_admission.cc,
// publishing in executive_publish.cc, the control thread's jobs in control_jobs.cc.
#include "rcc/executive/executive_node.h"

#include <pthread.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>

#include "rcc/executive/lcm_messages.h"
#include "rcc/executive/lcm_self_test.h"
#include "rcc/gate/udpm_receiver.h"
#include "rcc_channels.h"
#include "node_common.h"

namespace rcc::executive {
namespace {

// The I/O thread's longest wait with nothing to do (the control thread wakes it when it has
// something, io_wakeup.h); a stop signal delivered to another thread is seen within this.
constexpr int kIdleWaitMs = 50;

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

// The udpm receive path: commands and supervisor heartbeats, handed to the same handlers as
// LCM's subscriptions; a fragmented message left incomplete counts as malformed.
struct ExecutiveNode::Inbound final : gate::UdpmReceiver::Sink {
  Inbound(ExecutiveNode& owner, const std::string& url, bool channel_filter) : node(owner), socket(url) {
    // The executive's own telemetry comes back on the group: the kernel drops it, not this thread.
    if (!channel_filter) return;
    if (!socket.accept_only({channels::kRCC_COMMAND, channels::kRCC_HEARTBEAT_SUPERVISOR})) {
      std::fprintf(stderr, "rcc-executive: no kernel channel filter (%s): every packet on the group is read\n",
                   std::strerror(errno));
    }
  }
  bool wants(const std::string& channel) override {
    return channel == channels::kRCC_COMMAND || channel == channels::kRCC_HEARTBEAT_SUPERVISOR;
  }
  void message(const std::string& channel, const uint8_t* data, std::size_t size) override {
    lcm::ReceiveBuffer buffer{const_cast<uint8_t*>(data), static_cast<uint32_t>(size), wall_utime_now()};
    if (channel == channels::kRCC_COMMAND) {
      node.on_command(&buffer, channel);
    } else {
      node.on_supervisor_heartbeat(&buffer, channel);
    }
  }
  void incomplete(const std::string&) override { ++node.counters_.malformed; }

  ExecutiveNode& node;
  gate::UdpmReceiver socket;
};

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
  observation_ = std::make_unique<ObservationService>(config_, setup.geometry.beam, setup.world_seed,
                                                      setup.make_renderer);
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
  // Named for ps, top and /proc (the I/O thread is the process's main thread, "rcc-executive").
  pthread_setname_np(control_thread_.native_handle(), "rcc-control");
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
  if (!lcm_.good() || options_.lcm_url.rfind("udpm://", 0) != 0) {
    return lcm_self_test(lcm_, options_.lcm_url, timeout_s);
  }
  // A probe of its own: a subscription on lcm_ would leave LCM's receive socket and thread
  // reading every packet on the group for the rest of the run.
  lcm::LCM probe(with_receive_buffer(options_.lcm_url));
  return lcm_self_test(probe, options_.lcm_url, timeout_s);
}

int ExecutiveNode::receive() {
  return inbound_ ? inbound_->socket.read(*inbound_) : lcm_.handle();
}

int ExecutiveNode::run(const std::atomic<bool>& stop) {
  if (options_.lcm_url.rfind("udpm://", 0) == 0) {
    inbound_ = std::make_unique<Inbound>(*this, with_receive_buffer(options_.lcm_url),
                                         config_.executive.channel_filter);
    receive_filtered_ = inbound_->socket.ever_filtered();
  } else {
    // Deep queues (LCM's default is 30 messages): a burst waits here rather than being dropped.
    lcm_.subscribe(channels::kRCC_COMMAND, &ExecutiveNode::on_command, this)->setQueueCapacity(100000);
    lcm_.subscribe(channels::kRCC_HEARTBEAT_SUPERVISOR, &ExecutiveNode::on_supervisor_heartbeat, this)
        ->setQueueCapacity(10000);
  }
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
    const int input = inbound_ ? inbound_->socket.fd() : lcm_.getFileno();
    const IoWakeup::Wake wake = io_wakeup_.wait_for_input(input, wait_ms);
    if (wake == IoWakeup::Wake::kError || (wake == IoWakeup::Wake::kInput && receive() < 0)) {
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

}  // namespace rcc::executive
