// The supervisor's LCM receive path (see lcm_gate.h).
#include "rcc/gate/lcm_gate.h"

#include <algorithm>
#include <chrono>
#include <stdexcept>
#include <thread>

namespace rcc::gate {
namespace {

using Clock = std::chrono::steady_clock;
constexpr auto kJunkPause = std::chrono::duration_cast<Clock::duration>(std::chrono::microseconds(LcmGate::kJunkPauseUs));

int milliseconds_until(Clock::time_point deadline) {
  const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now());
  return static_cast<int>(std::max<int64_t>(0, left.count()));
}

bool plain_channel(const std::string& key) {
  return key.find_first_of(".*+?[](){}^$|\\") == std::string::npos;
}

}  // namespace

LcmGate::LcmGate(const std::string& url) : lcm_(url) {
  if (!lcm_.good()) throw std::runtime_error("LCM could not open " + url);
  if (url.rfind("udpm://", 0) == 0) udpm_ = std::make_unique<UdpmReceiver>(url);
}

LcmGate::~LcmGate() {
  std::lock_guard<std::mutex> lock(mutex_);
  for (auto& [key, entry] : entries_) {
    if (entry->subscription != nullptr) lcm_.unsubscribe(entry->subscription);
  }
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
  if (!plain_channel(key)) entry->pattern.emplace(key);
  if (!udpm_) entry->subscription = lcm_.subscribe(key, &Entry::handle, entry.get());
}

void LcmGate::close(const std::string& key) {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto found = entries_.find(key);
  if (found == entries_.end()) return;
  if (found->second->subscription != nullptr) lcm_.unsubscribe(found->second->subscription);
  entries_.erase(found);
  pending_.erase(std::remove_if(pending_.begin(), pending_.end(),
                                [&](const Delivery& d) { return d.key == key; }),
                 pending_.end());
}

void LcmGate::set_capacity(const std::string& key, int capacity) {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto found = entries_.find(key);
  if (found != entries_.end() && found->second->subscription != nullptr) {
    found->second->subscription->setQueueCapacity(capacity);
  }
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
    const int handled = receive(left_ms);
    if (handled < 0) {
      batch.status = -1;
      break;
    }
    if (handled == 0) break;  // nothing more within the time
    batch.status += handled;
    if (left_ms == 0 && timeout_ms > 0) break;  // the time is up: junk alone does not extend it
    if (pending_.empty() && udpm_ && handled < UdpmReceiver::kBatch) {
      // Junk only, fewer than a batch: let packets gather rather than wake for each one.
      std::this_thread::sleep_for(std::min(kJunkPause, deadline - Clock::now()));
    }
  }
  batch.messages.swap(pending_);
  return batch;
}

int LcmGate::receive(int timeout_ms) {
  if (udpm_) return udpm_->receive(timeout_ms, *this);
  const int handled = lcm_.handleTimeout(timeout_ms);
  return handled > 0 ? 1 : handled;
}

int LcmGate::publish(const std::string& channel, const uint8_t* data, std::size_t size) {
  return lcm_.publish(channel, data, static_cast<unsigned int>(size));
}

LcmGate::DropCounts LcmGate::drops() const {
  std::lock_guard<std::mutex> lock(mutex_);
  DropCounts counts = drops_;
  if (udpm_ && udpm_->not_lcm() > 0) counts["(not LCM)"]["malformed"] = udpm_->not_lcm();
  return counts;
}

void LcmGate::Entry::handle(const lcm::ReceiveBuffer* buffer, const std::string& channel) {
  gate->take(*this, static_cast<const uint8_t*>(buffer->data), buffer->data_size, channel);
}

bool LcmGate::wants(const std::string& channel) {
  if (entries_.count(channel) > 0) return true;
  return std::any_of(entries_.begin(), entries_.end(), [&](const auto& item) {
    return item.second->pattern && std::regex_match(channel, *item.second->pattern);
  });
}

void LcmGate::message(const std::string& channel, const uint8_t* data, std::size_t size) {
  for (const auto& [key, entry] : entries_) {
    if (key == channel || (entry->pattern && std::regex_match(channel, *entry->pattern))) {
      take(*entry, data, size, channel);
    }
  }
}

void LcmGate::incomplete(const std::string& channel) { ++drops_[channel]["malformed"]; }

void LcmGate::take(const Entry& entry, const uint8_t* data, std::size_t size, const std::string& channel) {
  const Verdict verdict = check(entry.rule, keys_, data, size);
  if (verdict != Verdict::kPass) {
    ++drops_[channel][reason(verdict)];
    return;
  }
  pending_.push_back(Delivery{entry.key, channel, std::vector<uint8_t>(data, data + size)});
}

}  // namespace rcc::gate
