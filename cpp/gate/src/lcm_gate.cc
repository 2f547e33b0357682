// The supervisor's LCM receive path (see lcm_gate.h).
#include "rcc/gate/lcm_gate.h"

#include <algorithm>
#include <chrono>
#include <stdexcept>

namespace rcc::gate {
namespace {

using Clock = std::chrono::steady_clock;

int milliseconds_until(Clock::time_point deadline) {
  const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now());
  return static_cast<int>(std::max<int64_t>(0, left.count()));
}

}  // namespace

LcmGate::LcmGate(const std::string& url) : lcm_(url) {
  if (!lcm_.good()) throw std::runtime_error("LCM could not open " + url);
}

LcmGate::~LcmGate() {
  std::lock_guard<std::mutex> lock(mutex_);
  for (auto& [key, entry] : entries_) lcm_.unsubscribe(entry->subscription);
}

void LcmGate::open(const std::string& key, const Rule& rule) {
  std::lock_guard<std::mutex> lock(mutex_);
  auto& entry = entries_[key];
  if (entry) {
    entry->rule = rule;
    return;
  }
  entry = std::make_unique<Entry>();
  entry->gate = this;
  entry->key = key;
  entry->rule = rule;
  entry->subscription = lcm_.subscribe(key, &Entry::handle, entry.get());
}

void LcmGate::close(const std::string& key) {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto found = entries_.find(key);
  if (found == entries_.end()) return;
  lcm_.unsubscribe(found->second->subscription);
  entries_.erase(found);
  pending_.erase(std::remove_if(pending_.begin(), pending_.end(),
                                [&](const Delivery& d) { return d.key == key; }),
                 pending_.end());
}

void LcmGate::set_capacity(const std::string& key, int capacity) {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto found = entries_.find(key);
  if (found != entries_.end()) found->second->subscription->setQueueCapacity(capacity);
}

void LcmGate::set_keys(const Keys& keys) {
  std::lock_guard<std::mutex> lock(mutex_);
  keys_ = keys;
}

LcmGate::Batch LcmGate::wait(int timeout_ms) {
  std::lock_guard<std::mutex> lock(mutex_);
  const Clock::time_point deadline = Clock::now() + std::chrono::milliseconds(std::max(0, timeout_ms));
  Batch batch;
  while (pending_.empty() && batch.status < kMaxPerWait) {
    const int left_ms = milliseconds_until(deadline);
    const int handled = lcm_.handleTimeout(left_ms);
    if (handled < 0) {
      batch.status = -1;
      break;
    }
    if (handled == 0) break;  // nothing more within the time
    ++batch.status;
    if (left_ms == 0 && timeout_ms > 0) break;  // the time is up: junk alone does not extend it
  }
  batch.messages.swap(pending_);
  return batch;
}

int LcmGate::publish(const std::string& channel, const uint8_t* data, std::size_t size) {
  return lcm_.publish(channel, data, static_cast<unsigned int>(size));
}

LcmGate::DropCounts LcmGate::drops() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return drops_;
}

void LcmGate::Entry::handle(const lcm::ReceiveBuffer* buffer, const std::string& channel) {
  gate->take(*this, *buffer, channel);
}

void LcmGate::take(const Entry& entry, const lcm::ReceiveBuffer& buffer, const std::string& channel) {
  const auto* data = static_cast<const uint8_t*>(buffer.data);
  const Verdict verdict = check(entry.rule, keys_, data, buffer.data_size);
  if (verdict != Verdict::kPass) {
    ++drops_[channel][reason(verdict)];
    return;
  }
  pending_.push_back(Delivery{entry.key, channel, std::vector<uint8_t>(data, data + buffer.data_size)});
}

}  // namespace rcc::gate
