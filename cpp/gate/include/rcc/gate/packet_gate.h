// The supervisor's checks of a message from the executive, run in C++ before Python sees it.
//
// Contract (the checks of python/rcc_supervisor/inbox.py's Inbox.check, freshness aside):
//   - A Rule says what one channel carries: its type's 8-byte fingerprint, whether it carries
//     answers to a session's commands (`session`: acks, results, observations, images) and
//     whether answers to no session arrive on it too (`anonymous`: acks and results whose session
//     id, bytes 16-23, is all zero). A Rule without a fingerprint passes every message (a channel
//     the table does not list: a self-test's, a pattern).
//   - Keys: `long_term` (none: insecure, no mac is checked) and `session` (none before the
//     handshake, session_key.py).
//   - check(rule, keys, data, size) runs the cheapest test first and never throws:
//       kMalformed   size <= 40 (a wall_utime and a mac) or the first 8 bytes are not the fingerprint;
//       kPass        no long-term key; or the mac is the channel's key's: the session key's for a
//                    non-anonymous message on a session channel once there is a session key, the
//                    long-term key's otherwise;
//       kLongTermKey a message that needed the session key carries the long-term key's mac;
//       kForged      any other mac.
//   - reason(verdict) is the name Inbox counts it under ("malformed", "forged", "long_term_key").
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>

#include "rcc/executive/message_auth.h"

namespace rcc::gate {

inline constexpr std::size_t kFingerprintBytes = 8;
inline constexpr std::size_t kSignedTailBytes = 8 + executive::kMacBytes;  // wall_utime, mac
inline constexpr std::size_t kSessionIdOffset = 16;  // after the fingerprint and utime

using Fingerprint = std::array<uint8_t, kFingerprintBytes>;

struct Rule {
  std::optional<Fingerprint> fingerprint;  // none: every message passes
  bool session = false;
  bool anonymous = false;
};

struct Keys {
  std::optional<executive::MacKey> long_term;
  std::optional<executive::MacKey> session;
};

enum class Verdict { kPass, kMalformed, kForged, kLongTermKey };

Verdict check(const Rule& rule, const Keys& keys, const uint8_t* data, std::size_t size) noexcept;

const char* reason(Verdict verdict) noexcept;

}  // namespace rcc::gate
