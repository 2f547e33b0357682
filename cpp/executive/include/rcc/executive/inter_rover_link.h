// The simulated radio between the two rovers: the only thing they share is what crosses it.
//
// Two directions, each a RadioChannel of its own message:
//   leader to follower: the leader's TeamAction every tick (its action, the sync instant, whether
//                       it finished or stopped on a failure);
//   follower to leader: a FollowerNotice every tick (whether the follower stopped on a failure,
//                       whether its wheels roll).
// Either rover that stops on a failure tells the other, which stops too (the controllers
// "stop both rovers upon failure", §3.2.2); the beam stops the other when the radio is down.
// Each message is delivered latency_s after it was sent, or lost with loss_probability, drawn
// from a generator seeded from the run's one seed (each direction its own stream). The receiver
// sees the newest delivered message. Fixed capacity, no allocation after construction: RT safe.
#pragma once

#include <array>
#include <cstdint>

#include "rcc/core/team_config.h"
#include "rcc/executive/motion.h"

namespace rcc::executive {

/// What the follower tells its leader every tick.
struct FollowerNotice {
  int64_t motion_id = 0;
  bool stopped = false;  // the follower's safety monitor latched in this motion
  double sent_s = 0.0;   // simulated time the follower sent it (the leader's silence check)
  bool rolling = false;  // the follower's wheels roll in this motion (rover_stack.h)
};

/// The loss draws of one direction (splitmix64: fully specified, the same on every platform).
class LossGenerator {
 public:
  LossGenerator(uint64_t seed, uint64_t salt) noexcept : state_(seed ^ salt) {}
  double uniform01() noexcept;

 private:
  uint64_t state_;
};

template <class Message>
class RadioChannel {
 public:
  /// `salt` separates the directions' loss streams drawn from the same seed.
  RadioChannel(const core::LinkConfig& config, uint64_t seed, uint64_t salt)
      : config_(config), losses_(seed, salt) {}

  /// Sends `message` at simulated time now_s. Returns false if this message is lost.
  bool send(const Message& message, double now_s) noexcept {
    ++sent_;
    if (config_.loss_probability > 0.0 && losses_.uniform01() < config_.loss_probability) {
      ++lost_;
      return false;
    }
    if (count_ == kCapacity) {  // the oldest message in flight is overwritten: newest wins
      head_ = (head_ + 1) % kCapacity;
      --count_;
    }
    queue_[static_cast<std::size_t>((head_ + count_) % kCapacity)] = InFlight{now_s + config_.latency_s, message};
    ++count_;
    return true;
  }
  /// Counts a message lost to an injected fault (link_outage, link_loss): sent, never delivered.
  void lose() noexcept {
    ++sent_;
    ++lost_;
  }
  /// The newest message delivered by now_s, or nullptr if none has arrived yet.
  const Message* receive(double now_s) noexcept {
    while (count_ > 0 && queue_[static_cast<std::size_t>(head_)].deliver_at_s <= now_s + 1e-12) {
      delivered_ = queue_[static_cast<std::size_t>(head_)].message;
      has_delivered_ = true;
      head_ = (head_ + 1) % kCapacity;
      --count_;
    }
    return has_delivered_ ? &delivered_ : nullptr;
  }
  /// Forgets everything in flight and delivered (between motions).
  void clear() noexcept {
    head_ = 0;
    count_ = 0;
    has_delivered_ = false;
  }

  int64_t sent() const noexcept { return sent_; }
  int64_t lost() const noexcept { return lost_; }

 private:
  struct InFlight {
    double deliver_at_s;
    Message message;
  };
  static constexpr int kCapacity = 64;

  core::LinkConfig config_;
  LossGenerator losses_;
  std::array<InFlight, kCapacity> queue_{};
  int head_ = 0;  // oldest in flight
  int count_ = 0;
  Message delivered_{};
  bool has_delivered_ = false;
  int64_t sent_ = 0;
  int64_t lost_ = 0;
};

/// Leader to follower ("LINK_RCC": the salt the one-direction link always used, so the leader's
/// losses are drawn as before).
inline constexpr uint64_t kLeaderToFollowerSalt = 0x4C494E4B5F524343ULL;
inline constexpr uint64_t kFollowerToLeaderSalt = 0x4E4F544943455F46ULL;  // "NOTICE_F"

class InterRoverLink : public RadioChannel<TeamAction> {
 public:
  InterRoverLink(const core::LinkConfig& config, uint64_t seed)
      : RadioChannel<TeamAction>(config, seed, kLeaderToFollowerSalt) {}
};

class FollowerNoticeLink : public RadioChannel<FollowerNotice> {
 public:
  FollowerNoticeLink(const core::LinkConfig& config, uint64_t seed)
      : RadioChannel<FollowerNotice>(config, seed, kFollowerToLeaderSalt) {}
};

}  // namespace rcc::executive
