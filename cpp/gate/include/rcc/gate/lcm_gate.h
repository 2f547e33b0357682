// The supervisor's LCM receive path: every message on a gated subscription passes the packet
// gate (packet_gate.h) in C++ before anything reaches Python.
//
// Contract:
//   - LcmGate(url): one LCM instance on `url`, which publishes (std::runtime_error when LCM
//     cannot open it). On a udpm:// URL the gate receives through its own socket
//     (udpm_receiver.h: many packets per system call); on any other (memq://) through LCM's
//     subscriptions.
//   - open(key, rule): a subscription to `key` (a channel name, or a regular expression matched
//     against the whole name, as LCM's) whose messages are checked by `rule`; opening a key
//     again replaces its rule. close(key) ends it (messages of it not yet taken are dropped
//     uncounted: nobody listens any more). set_capacity(key, n): the LCM queue length of its
//     subscription (without LCM's receiver, nothing queues beyond the kernel's buffer).
//   - set_keys(keys): the keys the next checks use.
//   - wait(timeout_ms): handles LCM messages until one passes, an LCM error, or timeout_ms has
//     passed (with timeout_ms 0: what is already queued, at most kMaxPerWait messages). Returns
//     the passed messages in arrival order, each with its subscription's key, and a status: -1 on
//     an LCM error, else the number of messages handled (junk included). On udpm, while only
//     junk arrives (a read of fewer than a batch, none passed) it pauses kJunkPauseUs before the
//     next read, so that a flood is read in batches rather than one wake-up per packet: a real
//     message waits at most that long more under a flood, and not at all without one.
//   - A message that fails is never returned: drops() counts it on its channel under its
//     verdict's reason (packet_gate.h: reason()); a fragmented one left incomplete as
//     "malformed"; packets that are not LCM's as "malformed" on the channel "(not LCM)".
//   - publish(channel, data, size): LCM's publish (thread-safe, as LCM's is). Every other call
//     holds one mutex for its duration (a wait in one thread delays an open in another until it
//     returns).
#pragma once

#include <cstddef>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <regex>
#include <string>
#include <vector>

#include <lcm/lcm-cpp.hpp>

#include "rcc/gate/packet_gate.h"
#include "rcc/gate/udpm_receiver.h"

namespace rcc::gate {

class LcmGate : private UdpmReceiver::Sink {
 public:
  static constexpr int kMaxPerWait = 10000;
  static constexpr int kJunkPauseUs = 1000;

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

  explicit LcmGate(const std::string& url);
  ~LcmGate() override;
  LcmGate(const LcmGate&) = delete;
  LcmGate& operator=(const LcmGate&) = delete;

  void open(const std::string& key, const Rule& rule);
  void close(const std::string& key);
  void set_capacity(const std::string& key, int capacity);
  void set_keys(const Keys& keys);
  Batch wait(int timeout_ms);
  int publish(const std::string& channel, const uint8_t* data, std::size_t size);
  DropCounts drops() const;

 private:
  struct Entry {
    LcmGate* gate = nullptr;
    std::string key;
    Rule rule;
    std::optional<std::regex> pattern;  // a key that is not a plain channel name
    lcm::Subscription* subscription = nullptr;
    void handle(const lcm::ReceiveBuffer* buffer, const std::string& channel);
  };
  void take(const Entry& entry, const uint8_t* data, std::size_t size, const std::string& channel);
  int receive(int timeout_ms);
  bool wants(const std::string& channel) override;
  void message(const std::string& channel, const uint8_t* data, std::size_t size) override;
  void incomplete(const std::string& channel) override;

  lcm::LCM lcm_;
  std::unique_ptr<UdpmReceiver> udpm_;  // on a udpm:// URL
  mutable std::mutex mutex_;
  std::map<std::string, std::unique_ptr<Entry>> entries_;
  Keys keys_;
  DropCounts drops_;
  std::vector<Delivery> pending_;
};

}  // namespace rcc::gate
