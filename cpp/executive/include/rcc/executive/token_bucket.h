// A token bucket: at most `rate_hz` takes per second on average, `rate_hz` * `burst_s` at once.
//
// Contract: take(now_s) is true and spends one token when one is left; tokens refill at rate_hz
// up to the bucket's capacity (full at construction). `now_s` is a steady clock in seconds; a
// clock that steps back refills nothing. Not thread-safe (the executive's I/O thread owns one).
#pragma once

#include <algorithm>

namespace rcc::executive {

class TokenBucket {
 public:
  explicit TokenBucket(double rate_hz, double burst_s = 1.0)
      : rate_hz_(rate_hz), capacity_(std::max(1.0, rate_hz * burst_s)), tokens_(capacity_) {}

  bool take(double now_s) {
    if (started_) tokens_ = std::min(capacity_, tokens_ + std::max(0.0, now_s - last_s_) * rate_hz_);
    started_ = true;
    last_s_ = std::max(last_s_, now_s);
    if (tokens_ < 1.0) return false;
    tokens_ -= 1.0;
    return true;
  }

 private:
  double rate_hz_;
  double capacity_;
  double tokens_;
  double last_s_ = 0.0;
  bool started_ = false;
};

}  // namespace rcc::executive
