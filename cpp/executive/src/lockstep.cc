// Lockstep of the --fast co-simulation (see lockstep.h).
#include "rcc/executive/lockstep.h"

#include <algorithm>
#include <cmath>

namespace rcc::executive {

Lockstep::Lockstep(double lead_s, double liveness_timeout_s, double watchdog_timeout_s,
                   double beacon_margin_s)
    : lead_us_(std::llround(lead_s * 1e6)),
      beacon_at_us_(lead_us_ - std::min<int64_t>(lead_us_ / 2, std::llround(beacon_margin_s * 1e6))),
      liveness_ns_(std::llround(liveness_timeout_s * 1e9)),
      watchdog_us_(std::llround(watchdog_timeout_s * 1e6)) {}

void Lockstep::acknowledge(int64_t utime) noexcept {
  const int64_t bounded = std::min(utime, world_utime_.load(std::memory_order_relaxed));
  int64_t current = acked_utime_.load(std::memory_order_relaxed);
  while (bounded > current &&
         !acked_utime_.compare_exchange_weak(current, bounded, std::memory_order_relaxed)) {
  }
}

void Lockstep::heartbeat_seen(int64_t wall_ns) noexcept {
  last_heartbeat_wall_ns_.store(wall_ns, std::memory_order_relaxed);
}

bool Lockstep::take_beacon_request() noexcept {
  return beacon_wanted_.exchange(false, std::memory_order_relaxed);
}

void Lockstep::set_world(int64_t utime) noexcept {
  world_utime_.store(utime, std::memory_order_relaxed);
}

void Lockstep::restart(int64_t world_utime, int64_t wall_ns) noexcept {
  world_utime_.store(world_utime, std::memory_order_relaxed);
  acked_utime_.store(world_utime, std::memory_order_relaxed);
  last_heartbeat_wall_ns_.store(std::max(wall_ns, last_heartbeat_wall_ns_.load()),
                                std::memory_order_relaxed);
  beacon_requested_for_ = -1;
  waiting_ = false;
}

Lockstep::Gate Lockstep::gate(int64_t wall_ns, int64_t step_us) noexcept {
  const int64_t world = world_utime_.load(std::memory_order_relaxed);
  const int64_t acked = acked_utime_.load(std::memory_order_relaxed);
  const int64_t ahead = world - acked;
  if (ahead > beacon_at_us_ && beacon_requested_for_ != acked) {
    beacon_requested_for_ = acked;
    beacon_wanted_.store(true, std::memory_order_relaxed);
    if (beacon_hook_ != nullptr) beacon_hook_(beacon_context_);
  }
  if (ahead + step_us <= lead_us_) {
    waiting_ = false;
    return Gate::kRun;
  }
  if (!waiting_) {
    waiting_ = true;
    waits_.fetch_add(1, std::memory_order_relaxed);
  }
  const int64_t last_beat = last_heartbeat_wall_ns_.load(std::memory_order_relaxed);
  if (wall_ns - last_beat > liveness_ns_) return Gate::kDead;
  return Gate::kWait;
}

bool Lockstep::expired() const noexcept {
  return world_utime_.load(std::memory_order_relaxed) - acked_utime_.load(std::memory_order_relaxed) >
         watchdog_us_;
}

}  // namespace rcc::executive
