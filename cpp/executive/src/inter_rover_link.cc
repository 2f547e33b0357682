// The simulated inter-rover radio (see inter_rover_link.h).
#include "rcc/executive/inter_rover_link.h"

namespace rcc::executive {
namespace {

// splitmix64: a small, fully specified generator, so the losses are the same on every platform.
uint64_t splitmix64(uint64_t& state) noexcept {
  uint64_t z = (state += 0x9E3779B97F4A7C15ULL);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

}  // namespace

InterRoverLink::InterRoverLink(const core::LinkConfig& config, uint64_t seed)
    : config_(config), rng_state_(seed ^ 0x4C494E4B5F524343ULL /* "LINK_RCC" */) {}

double InterRoverLink::uniform01() noexcept {
  return static_cast<double>(splitmix64(rng_state_) >> 11) * 0x1.0p-53;
}

bool InterRoverLink::send(const TeamAction& action, double now_s) noexcept {
  ++sent_;
  if (config_.loss_probability > 0.0 && uniform01() < config_.loss_probability) {
    ++lost_;
    return false;
  }
  if (count_ == kCapacity) {  // the oldest message in flight is overwritten: newest wins
    head_ = (head_ + 1) % kCapacity;
    --count_;
  }
  queue_[(head_ + count_) % kCapacity] = InFlight{now_s + config_.latency_s, action};
  ++count_;
  return true;
}

const TeamAction* InterRoverLink::receive(double now_s) noexcept {
  while (count_ > 0 && queue_[head_].deliver_at_s <= now_s + 1e-12) {
    delivered_ = queue_[head_].action;
    has_delivered_ = true;
    head_ = (head_ + 1) % kCapacity;
    --count_;
  }
  return has_delivered_ ? &delivered_ : nullptr;
}

void InterRoverLink::clear() noexcept {
  head_ = 0;
  count_ = 0;
  has_delivered_ = false;
}

}  // namespace rcc::executive
