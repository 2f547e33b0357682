// Wall-clock pacing for --realtime (see pacer.h).
#include "rcc/executive/pacer.h"

#include <algorithm>
#include <thread>

namespace rcc::executive {

Pacer::Pacer(double period_s, double factor)
    : period_(std::chrono::duration_cast<std::chrono::steady_clock::duration>(
          std::chrono::duration<double>(period_s / factor))),
      factor_(factor),
      next_(std::chrono::steady_clock::now()) {}

void Pacer::restart() noexcept {
  next_ = std::chrono::steady_clock::now();
  has_last_ = false;
}

void Pacer::wait() noexcept {
  next_ += period_;
  std::this_thread::sleep_until(next_);
  const auto now = std::chrono::steady_clock::now();
  if (now - next_ > period_) {
    ++overruns_;
    next_ = now;
  }
  if (has_last_) {
    const double period = std::chrono::duration<double>(now - last_wake_).count();
    const int bin = std::clamp(static_cast<int>(period / kBinS), 0, kBins - 1);
    ++histogram_[static_cast<std::size_t>(bin)];
    max_period_s_ = std::max(max_period_s_, period);
    ++ticks_;
  }
  last_wake_ = now;
  has_last_ = true;
}

PacingStats Pacer::stats() const noexcept {
  PacingStats stats;
  stats.ticks = ticks_;
  stats.overruns = overruns_;
  stats.period_max_s = max_period_s_;
  if (ticks_ == 0) return stats;
  const int64_t p50_rank = (ticks_ + 1) / 2;
  const int64_t p99_rank = std::max<int64_t>(1, (ticks_ * 99 + 99) / 100);
  int64_t seen = 0;
  bool have_p50 = false;
  for (int bin = 0; bin < kBins; ++bin) {
    seen += histogram_[static_cast<std::size_t>(bin)];
    if (!have_p50 && seen >= p50_rank) {
      stats.period_p50_s = (bin + 0.5) * kBinS;
      have_p50 = true;
    }
    if (seen >= p99_rank) {
      stats.period_p99_s = (bin + 0.5) * kBinS;
      break;
    }
  }
  return stats;
}

}  // namespace rcc::executive
