// The supervisor's LCM receive path (see lcm_gate.h).
#include "rcc/gate/lcm_gate.h"

#include <pthread.h>

#include <algorithm>
#include <chrono>
#include <stdexcept>

namespace rcc::gate {
namespace {

using Clock = std::chrono::steady_clock;
constexpr int kIdleWaitMs = 50;  // the receive thread sees a stop within this

int milliseconds_until(Clock::time_point deadline) {
  const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now());
  return static_cast<int>(std::max<int64_t>(0, left.count()));
}

bool plain_channel(const std::string& key) {
  return key.find_first_of(".*+?[](){}^$|\\") == std::string::npos;
}

}  // namespace

LcmGate::LcmGate(const std::string& url, bool channel_filter) : lcm_(url), channel_filter_(channel_filter) {
  if (!lcm_.good()) throw std::runtime_error("LCM could not open " + url);
  if (url.rfind("udpm://", 0) == 0) {
    udpm_ = std::make_unique<UdpmReceiver>(url);
    receiver_ = std::thread([this] { receive_loop(); });
    // Named before the constructor returns (what ps, top and /proc show for it).
    pthread_setname_np(receiver_.native_handle(), "rcc-gate");
  }
}

LcmGate::~LcmGate() { shutdown(); }

void LcmGate::shutdown() {
  stop_ = true;
  if (receiver_.joinable()) receiver_.join();
  std::lock_guard<std::mutex> lock(mutex_);
  if (udpm_) {
    not_lcm_ = udpm_->not_lcm();
    kernel_dropped_ = udpm_->kernel_dropped();
  }
  udpm_.reset();  // its socket closes here
  for (auto& [key, entry] : entries_) {
    if (entry->subscription != nullptr) lcm_.unsubscribe(entry->subscription);
    entry->subscription = nullptr;
  }
  shut_ = true;
  arrived_.notify_all();
}

void LcmGate::open(const std::string& key, const Rule& rule) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (shut_) throw std::logic_error("the receive gate is shut down: cannot subscribe to " + key);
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
  refilter();
}

void LcmGate::refilter() {
  if (!udpm_ || !channel_filter_) return;
  std::vector<std::string> channels;
  for (const auto& [key, entry] : entries_) {
    if (entry->pattern) {  // a pattern: every channel may be one of its
      udpm_->accept_all();
      return;
    }
    channels.push_back(key);
  }
  // Refused (a kernel without socket filters): no filter, and wants() reads only these, at a
  // read each.
  if (!udpm_->accept_only(channels)) udpm_->accept_all();
}

void LcmGate::close(const std::string& key) {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto found = entries_.find(key);
  if (found == entries_.end()) return;
  if (found->second->subscription != nullptr) lcm_.unsubscribe(found->second->subscription);
  entries_.erase(found);
  refilter();
  pending_.erase(std::remove_if(pending_.begin(), pending_.end(),
                                [&](const Delivery& d) { return d.key == key; }),
                 pending_.end());
}

void LcmGate::set_capacity(const std::string& key, int capacity) {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto found = entries_.find(key);
  if (found == entries_.end()) return;
  found->second->capacity = static_cast<std::size_t>(std::max(1, capacity));
  if (found->second->subscription != nullptr) found->second->subscription->setQueueCapacity(capacity);
}

void LcmGate::set_keys(const Keys& keys) {
  std::lock_guard<std::mutex> lock(mutex_);
  keys_ = keys;
}

LcmGate::Batch LcmGate::wait(int timeout_ms) {
  if (shut_) return Batch{-1, {}};
  if (!udpm_) return wait_for_lcm(timeout_ms);
  std::unique_lock<std::mutex> lock(mutex_);
  const Clock::time_point deadline = Clock::now() + std::chrono::milliseconds(std::max(0, timeout_ms));
  arrived_.wait_until(lock, deadline, [this] { return !pending_.empty() || failed_.load(); });
  Batch batch;
  batch.messages.swap(pending_);
  for (auto& [key, entry] : entries_) entry->queued = 0;
  batch.status = failed_ ? -1 : static_cast<int>(batch.messages.size());
  return batch;
}

LcmGate::Batch LcmGate::wait_for_lcm(int timeout_ms) {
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
  for (auto& [key, entry] : entries_) entry->queued = 0;
  return batch;
}

void LcmGate::receive_loop() {
  while (!stop_) {
    const int ready = udpm_->readable(kIdleWaitMs);
    if (ready <= 0) {
      if (ready < 0) failed_ = true;
      continue;
    }
    int read = 0;
    bool passed = false;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      const std::size_t before = pending_.size();
      read = udpm_->read(*this);
      passed = pending_.size() > before;
    }
    if (read < 0) failed_ = true;
    if (passed || read < 0) {
      arrived_.notify_all();
    } else if (read < UdpmReceiver::kBatch) {
      // Junk only, fewer than a batch: let packets gather rather than wake for each one.
      std::this_thread::sleep_for(std::chrono::microseconds(kJunkPauseUs));
    }
  }
}

int LcmGate::publish(const std::string& channel, const uint8_t* data, std::size_t size) {
  return lcm_.publish(channel, data, static_cast<unsigned int>(size));
}

LcmGate::DropCounts LcmGate::drops() const {
  std::lock_guard<std::mutex> lock(mutex_);
  DropCounts counts = drops_;
  const uint64_t not_lcm = udpm_ ? udpm_->not_lcm() : not_lcm_;
  if (not_lcm > 0) counts["(not LCM)"]["malformed"] = not_lcm;
  const std::optional<uint64_t> kernel = udpm_ ? udpm_->kernel_dropped() : kernel_dropped_;
  if (kernel.value_or(0) > 0) counts["(kernel)"]["buffer_full"] = *kernel;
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
  for (auto& [key, entry] : entries_) {
    if (key == channel || (entry->pattern && std::regex_match(channel, *entry->pattern))) {
      take(*entry, data, size, channel);
    }
  }
}

void LcmGate::incomplete(const std::string& channel) { ++drops_[channel]["malformed"]; }

void LcmGate::take(Entry& entry, const uint8_t* data, std::size_t size, const std::string& channel) {
  const Verdict verdict = check(entry.rule, keys_, data, size);
  if (verdict != Verdict::kPass) {
    ++drops_[channel][reason(verdict)];
    return;
  }
  if (udpm_ && entry.queued >= entry.capacity) {
    ++drops_[channel]["queue_full"];
    return;
  }
  ++entry.queued;
  pending_.push_back(Delivery{entry.key, channel, std::vector<uint8_t>(data, data + size)});
}

}  // namespace rcc::gate
