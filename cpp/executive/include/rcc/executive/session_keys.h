// Per-session keys: HKDF-SHA256 (RFC 5869) of the long-term key with nonces from both sides.
//
// Contract:
//   - hkdf_sha256(salt, ikm, info, length): RFC 5869 extract-then-expand with HMAC-SHA256
//     (OpenSSL's EVP_PKEY_HKDF); length 1..8160 bytes, else std::invalid_argument. An empty salt
//     is HashLen zero bytes (the RFC's rule).
//   - derive_session_key(long_term, session_id, supervisor_nonce, executive_nonce) =
//     hkdf_sha256(salt = supervisor_nonce || executive_nonce, ikm = long_term,
//                 info = "rcc session key v1" || session_id as 8 big-endian bytes, 32 bytes);
//     python/rcc_supervisor/session_key.py derives the same bytes.
//   - SessionKeys: the session keys this executive has answered a KIND_HELLO for, by session id
//     (I/O thread only). open() derives and keeps a key for a session's first hello (with a new
//     random executive nonce); the same hello again (the same supervisor nonce: a re-sent hello)
//     returns the kept entry unchanged; a hello with another nonce for a session that has a key is
//     refused (nullptr): a key is never replaced, so a replayed hello cannot put back an old one.
//     At most kMaxSessions are kept; the oldest that is not `keep` (the owner) makes room.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <unordered_map>
#include <vector>

#include "rcc/executive/message_auth.h"

namespace rcc::executive {

inline constexpr std::size_t kNonceBytes = 16;
using Nonce = std::array<uint8_t, kNonceBytes>;

std::vector<uint8_t> hkdf_sha256(const std::vector<uint8_t>& salt, const std::vector<uint8_t>& ikm,
                                 const std::vector<uint8_t>& info, std::size_t length);

MacKey derive_session_key(const MacKey& long_term, int64_t session_id, const Nonce& supervisor_nonce,
                          const Nonce& executive_nonce);

/// 16 bytes from OpenSSL's RAND_bytes; throws std::runtime_error if it fails.
Nonce random_nonce();

/// A nonce as the messages carry it: bytes 0-7 and 8-15 as two big-endian int64 (and back).
Nonce nonce_from_halves(int64_t high, int64_t low);
void nonce_to_halves(const Nonce& nonce, int64_t& high, int64_t& low);

struct SessionKey {
  Nonce supervisor_nonce{};
  Nonce executive_nonce{};
  MacKey key{};
};

class SessionKeys {
 public:
  static constexpr std::size_t kMaxSessions = 64;

  /// The session's key entry after its hello (see the contract), or nullptr when refused.
  const SessionKey* open(const MacKey& long_term, int64_t session_id, const Nonce& supervisor_nonce,
                         int64_t keep);
  /// The session's key, or nullptr when no hello of it was answered.
  const SessionKey* find(int64_t session_id) const;
  std::size_t size() const { return keys_.size(); }

 private:
  void make_room(int64_t keep);
  std::unordered_map<int64_t, SessionKey> keys_;
  std::deque<int64_t> order_;  // session ids, oldest first
};

}  // namespace rcc::executive
