// Lockstep of the --fast co-simulation: the executive's world never runs more than `lead_s` of
// simulated time ahead of what the owning supervisor has acknowledged.
//
// Contract (times are simulated µs unless named *_wall_ns):
//   - The acknowledged time is the utime of the owner's newest heartbeat (which echoes the newest
//     executive time the supervisor has seen) or accepted command, clamped to the world's own
//     time: nobody acknowledges a future the world has not reached. It only moves forward, except
//     at restart() (a rebuilt world starts its clock again).
//   - gate(step): kRun while world + step − acknowledged ≤ lead_s (the next step stays inside).
//     Past lead_s − beacon_margin_s (the margin at most half the lead) it asks once per
//     acknowledged time for a beacon (an immediate executive heartbeat), so that the echo usually
//     arrives before the bound (and calls the beacon hook, if set, to wake the I/O thread at
//     once). Otherwise: kWait — the world waits, frozen, for the echo. Each echo acknowledges
//     the beacon's time, so there is one round trip per (lead − margin) of simulated time: the
//     margin only has to cover the round trip (`rcc ping`'s command round trip, 0.17 ms median
//     on an idle 2-core machine: 0.02 s simulated at 140x).
//     kDead when, waiting, no owner heartbeat has arrived for liveness_timeout_s of wall
//     time: the supervisor is declared dead and the running motion stops.
//   - The watchdog in --fast acts in simulated time: expired() when world − acknowledged exceeds
//     watchdog_timeout_s (with the defaults, lead 0.3 s ≤ watchdog 0.3 s, the world waits before
//     the watchdog could fire, and liveness decides).
// Result: a seeded --fast run gives the same numbers on an idle or a loaded machine and with a
// slow supervisor. In --realtime no Lockstep is used: the wall clock rules.
//
// Thread use: acknowledge(), heartbeat_seen() and take_beacon_request() from the I/O thread;
// the rest from the control thread. Lock-free (atomics), no allocation.
#pragma once

#include <atomic>
#include <cstdint>

namespace rcc::executive {

class Lockstep {
 public:
  enum class Gate { kRun, kWait, kDead };

  /// `beacon_margin_s` is clamped to half the lead.
  Lockstep(double lead_s, double liveness_timeout_s, double watchdog_timeout_s, double beacon_margin_s);

  // -- I/O thread --
  /// The owner acknowledged simulated time `utime` (a heartbeat's or an accepted command's).
  void acknowledge(int64_t utime) noexcept;
  /// An owner heartbeat arrived at wall time `wall_ns` (liveness).
  void heartbeat_seen(int64_t wall_ns) noexcept;
  /// True once per request: publish a heartbeat now.
  bool take_beacon_request() noexcept;
  /// Called (from the control thread, inside gate()) whenever a beacon is requested, so the
  /// I/O thread need not wait for its next poll timeout (io_wakeup.h). Set before the loop runs.
  using BeaconHook = void (*)(void* context) noexcept;
  void set_beacon_hook(BeaconHook hook, void* context) noexcept {
    beacon_hook_ = hook;
    beacon_context_ = context;
  }

  // -- control thread --
  /// The world's clock, every F/T sample.
  void set_world(int64_t utime) noexcept;
  /// A new world (its clock restarted) or the start of a motion: everything up to `world_utime`
  /// counts as acknowledged, and liveness counts from `wall_ns`.
  void restart(int64_t world_utime, int64_t wall_ns) noexcept;
  Gate gate(int64_t wall_ns, int64_t step_us) noexcept;
  /// The sim-time watchdog (see the contract).
  bool expired() const noexcept;

  int64_t world_utime() const noexcept { return world_utime_.load(std::memory_order_relaxed); }
  int64_t acknowledged_utime() const noexcept { return acked_utime_.load(std::memory_order_relaxed); }
  int64_t waits() const noexcept { return waits_.load(std::memory_order_relaxed); }
  double lead_s() const noexcept { return static_cast<double>(lead_us_) * 1e-6; }
  double liveness_timeout_s() const noexcept { return static_cast<double>(liveness_ns_) * 1e-9; }

 private:
  int64_t lead_us_;
  int64_t beacon_at_us_;  // ahead of the acknowledged time past which a beacon is asked for
  int64_t liveness_ns_;
  int64_t watchdog_us_;
  std::atomic<int64_t> world_utime_{0};
  std::atomic<int64_t> acked_utime_{0};
  std::atomic<int64_t> last_heartbeat_wall_ns_{0};
  std::atomic<bool> beacon_wanted_{false};
  std::atomic<int64_t> waits_{0};     // samples at which the world had to wait (diagnostics)
  int64_t beacon_requested_for_ = -1;  // control thread: the acked time a beacon was asked for
  bool waiting_ = false;
  BeaconHook beacon_hook_ = nullptr;
  void* beacon_context_ = nullptr;
};

}  // namespace rcc::executive
