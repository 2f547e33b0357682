// The supervisor's LCM receive path: every message on a gated subscription passes the packet
// gate (packet_gate.h) in C++ before anything reaches Python.
//
// Contract:
//   - LcmGate(url, channel_filter): one LCM instance on `url`, which publishes (std::runtime_error when LCM
//     cannot open it). On a udpm:// URL the gate receives on a socket of its own
//     (udpm_receiver.h: many packets per system call) in a thread of its own, named "rcc-gate",
//     which reads the socket whenever packets wait, whatever the caller is doing, and checks them
//     at once, so that junk never fills the kernel's buffer while the caller is busy; while only
//     junk arrives (a read of fewer than a batch, none passed) it pauses kJunkPauseUs before the
//     next read, so that a flood is read in batches rather than one wake-up per packet (a real
//     message then waits at most that long more; without junk, not at all). On any other URL
//     (memq://) it receives through LCM's subscriptions, in wait().
//   - open(key, rule): a subscription to `key` (a channel name, or a regular expression matched
//     against the whole name, as LCM's) whose messages are checked by `rule`; opening a key
//     again replaces its rule. On udpm with `channel_filter` the socket's kernel filter
//     (udpm_receiver.h: accept_only) keeps out the short messages of every other channel while
//     no key is a pattern, so that the executive's telemetry nobody here reads and a flood on
//     other channels cost the gate nothing. close(key) ends it (messages of it not yet taken are dropped
//     uncounted: nobody listens any more). set_capacity(key, n): how many passed messages of
//     the key wait for wait() (default kDefaultCapacity on udpm; LCM's queue otherwise); one
//     more is dropped and counted as "queue_full".
//   - set_keys(keys): the keys the next checks use.
//   - wait(timeout_ms): the passed messages in arrival order, each with its subscription's key,
//     as soon as there is one, or none after timeout_ms; status: -1 on a socket or LCM error,
//     else the number of messages returned (through LCM: the number handled, junk included).
//   - A message that fails is never returned: drops() counts it on its channel under its
//     verdict's reason (packet_gate.h: reason()); a fragmented one left incomplete as
//     "malformed"; packets that are not LCM's as "malformed" on the channel "(not LCM)"; packets
//     the kernel dropped for a full socket buffer (a flood faster than the receive thread) as
//     "buffer_full" on "(kernel)", their channels unknown, when the gate has no channel filter
//     (with one the kernel counts its filter's drops in the same count: not reported).
//   - shutdown(): the receive thread ends and the gate's socket and subscriptions close (the
//     destructor does it too); afterwards wait() returns status -1 at once, open() throws
//     std::logic_error, drops() still reports what was counted, publish() still publishes.
//   - publish(channel, data, size): LCM's publish (thread-safe, as LCM's is). Every other call
//     and the receive thread's checks hold one mutex (never while waiting for packets).
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <regex>
#include <string>
#include <thread>
#include <vector>

#include <lcm/lcm-cpp.hpp>

#include "rcc/gate/packet_gate.h"
#include "rcc/gate/udpm_receiver.h"

namespace rcc::gate {

class LcmGate : private UdpmReceiver::Sink {
 public:
  static constexpr int kMaxPerWait = 10000;
  static constexpr int kJunkPauseUs = 1000;
  static constexpr std::size_t kDefaultCapacity = 100000;

  struct Delivery {
    std::string key;
    std::string channel;
    std::vector<uint8_t> data;
  };
  struct Batch {
    int status = 0;
    std::vector<Delivery> messages;
  };
  using DropCounts = std::map<std::string, std::map<std::string, uint64_t>>;

  explicit LcmGate(const std::string& url, bool channel_filter = true);
  ~LcmGate() override;
  LcmGate(const LcmGate&) = delete;
  LcmGate& operator=(const LcmGate&) = delete;

  void open(const std::string& key, const Rule& rule);
  void close(const std::string& key);
  void set_capacity(const std::string& key, int capacity);
  void set_keys(const Keys& keys);
  Batch wait(int timeout_ms);
  void shutdown();
  int publish(const std::string& channel, const uint8_t* data, std::size_t size);
  DropCounts drops() const;

 private:
  struct Entry {
    LcmGate* gate = nullptr;
    std::string key;
    Rule rule;
    std::optional<std::regex> pattern;  // a key that is not a plain channel name
    lcm::Subscription* subscription = nullptr;
    std::size_t capacity = kDefaultCapacity;
    std::size_t queued = 0;  // passed, not yet taken by wait()
    void handle(const lcm::ReceiveBuffer* buffer, const std::string& channel);
  };
  void take(Entry& entry, const uint8_t* data, std::size_t size, const std::string& channel);
  Batch wait_for_lcm(int timeout_ms);
  void receive_loop();
  void refilter();  // the socket's kernel filter: the entries' channels (all of them for a pattern)
  bool wants(const std::string& channel) override;
  void message(const std::string& channel, const uint8_t* data, std::size_t size) override;
  void incomplete(const std::string& channel) override;

  lcm::LCM lcm_;
  std::unique_ptr<UdpmReceiver> udpm_;  // on a udpm:// URL
  mutable std::mutex mutex_;
  std::condition_variable arrived_;
  std::map<std::string, std::unique_ptr<Entry>> entries_;
  Keys keys_;
  DropCounts drops_;
  std::vector<Delivery> pending_;
  std::atomic<bool> stop_{false};
  std::atomic<bool> failed_{false};
  std::atomic<bool> shut_{false};
  uint64_t not_lcm_ = 0;          // udpm_'s counts, kept when it closes
  std::optional<uint64_t> kernel_dropped_ = 0;
  bool channel_filter_ = true;
  std::thread receiver_;  // on a udpm:// URL: receive_loop()
};

}  // namespace rcc::gate
