// The simulated radio between the two rovers: the only thing they share is what crosses it.
//
// One direction, leader to follower: the leader's TeamAction (its action and the sync instant).
// Each message is delivered latency_s after it was sent, or lost with loss_probability, drawn
// from a generator seeded from the run's one seed. The follower sees the newest delivered
// message. Fixed capacity, no allocation after construction: RT safe.
#pragma once

#include <array>
#include <cstdint>

#include "rcc/core/team_config.h"
#include "rcc/executive/motion.h"

namespace rcc::executive {

class InterRoverLink {
 public:
  InterRoverLink(const core::LinkConfig& config, uint64_t seed);

  /// Sends `action` at simulated time now_s. Returns false if this message is lost.
  bool send(const TeamAction& action, double now_s) noexcept;
  /// Counts a message lost to an injected fault (link_outage, link_loss): sent, never delivered.
  void lose() noexcept {
    ++sent_;
    ++lost_;
  }
  /// The newest message delivered by now_s, or nullptr if none has arrived yet.
  const TeamAction* receive(double now_s) noexcept;
  /// Forgets everything in flight and delivered (between motions).
  void clear() noexcept;

  int64_t sent() const noexcept { return sent_; }
  int64_t lost() const noexcept { return lost_; }

 private:
  struct InFlight {
    double deliver_at_s;
    TeamAction action;
  };
  static constexpr int kCapacity = 64;

  double uniform01() noexcept;

  core::LinkConfig config_;
  uint64_t rng_state_;
  std::array<InFlight, kCapacity> queue_{};
  int head_ = 0;   // oldest in flight
  int count_ = 0;
  TeamAction delivered_{};
  bool has_delivered_ = false;
  int64_t sent_ = 0;
  int64_t lost_ = 0;
};

}  // namespace rcc::executive
