// Wall-clock pacing of the simulated loop for --realtime [FACTOR].
//
// ros2_control style: an absolute deadline on steady_clock, next += period; sleep_until(next),
// so there is no drift. A wake-up later than one period after its deadline is an overrun (the
// deadline is then moved to now, so one slow step is not followed by a burst). The period between
// successive wake-ups goes into a fixed histogram (10 µs bins up to 100 ms) for p50/p99/max.
// --fast uses no pacer at all. RT safe after construction (no allocation).
#pragma once

#include <array>
#include <chrono>
#include <cstdint>

namespace rcc::executive {

struct PacingStats {
  int64_t ticks = 0;
  int64_t overruns = 0;
  double period_p50_s = 0.0;
  double period_p99_s = 0.0;
  double period_max_s = 0.0;
};

class Pacer {
 public:
  /// `period_s`: simulated time per paced tick; `factor`: simulated seconds per wall second.
  Pacer(double period_s, double factor);

  /// Sleeps until this tick's deadline. Call once per simulated period.
  void wait() noexcept;
  /// Restarts the deadline from now (after the world was frozen between motions).
  void restart() noexcept;
  PacingStats stats() const noexcept;
  double factor() const noexcept { return factor_; }

 private:
  static constexpr int kBins = 10000;
  static constexpr double kBinS = 1.0e-5;

  std::chrono::steady_clock::duration period_;
  double factor_;
  std::chrono::steady_clock::time_point next_;
  std::chrono::steady_clock::time_point last_wake_;
  bool has_last_ = false;
  std::array<int32_t, kBins> histogram_{};
  int64_t ticks_ = 0;
  int64_t overruns_ = 0;
  double max_period_s_ = 0.0;
};

}  // namespace rcc::executive
