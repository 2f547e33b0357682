// Message authentication of commands and supervisor heartbeats (HMAC-SHA256, OpenSSL).
//
// Contract:
//   - A key is 32 random bytes, stored as 64 hex digits (and an optional newline) in a file that
//     only its owner may read or write (mode 0600 or stricter; `rcc keygen` creates it). load_key
//     refuses, with a message naming the file and the fix, a missing file, a file readable or
//     writable by group or others, one owned by another user (root's excepted), one in a
//     directory group or others can write (as ssh does: they could replace it), and content that
//     is not exactly 64 hex digits.
//   - Carriage: the authenticated LCM types (every RCC type but supervisor_state_t) end with
//     `byte mac[32]`, so
//     the mac is the last 32 bytes of the encoding and covers every byte before it (the type
//     fingerprint included, so a heartbeat's mac never authenticates a command). The messages stay
//     decodable by anyone; only the key holder can make a mac the executive accepts.
//   - verify_trailing_mac: true only when `size` > 32 and the last 32 bytes equal
//     HMAC-SHA256(key, first size-32 bytes) (constant-time comparison). It never throws.
//   - default_key_path: $RCC_KEY_FILE if set, else $XDG_CONFIG_HOME/rcc/rcc.key, else
//     ~/.config/rcc/rcc.key (the same rule as python/rcc_supervisor/auth.py).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>

namespace rcc::executive {

inline constexpr std::size_t kMacBytes = 32;
using MacKey = std::array<uint8_t, 32>;
using Mac = std::array<uint8_t, kMacBytes>;

/// The key file path when neither --key-file nor executive.key_file names one.
std::string default_key_path();

/// Reads a key file; throws std::runtime_error naming the file and what is wrong with it.
MacKey load_key(const std::string& path);

/// HMAC-SHA256 of `size` bytes at `data`.
Mac hmac_sha256(const MacKey& key, const uint8_t* data, std::size_t size);

/// True when the last 32 bytes of the buffer are the HMAC of the bytes before them.
bool verify_trailing_mac(const MacKey& key, const uint8_t* data, std::size_t size) noexcept;

/// True when the last 32 bytes are all zero (a message sent without a key).
bool trailing_mac_is_zero(const uint8_t* data, std::size_t size) noexcept;

}  // namespace rcc::executive
