// The supervisor's LCM receive path: every message on a gated subscription passes the packet
// gate (packet_gate.h) in C++ before anything reaches Python.
//
// Contract:
//   - LcmGate(url): one LCM instance on `url` (std::runtime_error when LCM cannot open it).
//   - open(key, rule): one LCM subscription to `key` (a channel name or an LCM pattern) whose
//     messages are checked by `rule`; opening a key again replaces its rule. close(key) ends it
//     (messages of it not yet taken are dropped uncounted: nobody listens any more).
//     set_capacity(key, n): the LCM queue length of its subscription.
//   - set_keys(keys): the keys the next checks use.
//   - wait(timeout_ms): handles LCM messages until one passes, an LCM error, or timeout_ms has
//     passed (with timeout_ms 0: what is already queued, at most kMaxPerWait messages). Returns
//     the passed messages in arrival order, each with its subscription's key, and a status: -1 on
//     an LCM error, else the number of messages handled (junk included).
//   - A message that fails is never returned: drops() counts it on its channel under its
//     verdict's reason (packet_gate.h: reason()).
//   - publish(channel, data, size): LCM's publish (thread-safe, as LCM's is). Every other call
//     holds one mutex for its duration (a wait in one thread delays an open in another until it
//     returns).
#pragma once

#include <cstddef>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include <lcm/lcm-cpp.hpp>

#include "rcc/gate/packet_gate.h"

namespace rcc::gate {

class LcmGate {
 public:
  static constexpr int kMaxPerWait = 10000;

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
  ~LcmGate();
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
    lcm::Subscription* subscription = nullptr;
    void handle(const lcm::ReceiveBuffer* buffer, const std::string& channel);
  };
  void take(const Entry& entry, const lcm::ReceiveBuffer& buffer, const std::string& channel);

  lcm::LCM lcm_;
  mutable std::mutex mutex_;
  std::map<std::string, std::unique_ptr<Entry>> entries_;
  Keys keys_;
  DropCounts drops_;
  std::vector<Delivery> pending_;
};

}  // namespace rcc::gate
