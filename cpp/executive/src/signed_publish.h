// ExecutiveNode::publish_signed: every message the executive publishes is signed with its key.
//
// Contract: the message's wall_utime is set to the executive's wall clock now and its mac (the
// last field, so the last 32 bytes of the encoding) to HMAC-SHA256(key, every byte before it, the
// type fingerprint included), as command_t's (message_auth.h). The key is the caller's: a
// session's key for the answers to that session (key_for), the long-term key for telemetry and
// for a hello's ack. Without a key (nullptr: --insecure-no-auth) the mac stays 32 zero bytes. A
// message that does not encode is not published.
#pragma once

#include <algorithm>
#include <cstdint>
#include <iterator>
#include <vector>

#include "rcc/executive/executive_node.h"
#include "rcc/executive/message_auth.h"

namespace rcc::executive {

template <class Message>
void ExecutiveNode::publish_signed(const char* channel, Message message, const MacKey* key) {
  message.wall_utime = wall_utime_now();
  std::fill(std::begin(message.mac), std::end(message.mac), static_cast<uint8_t>(0));
  const int size = message.getEncodedSize();
  if (size <= static_cast<int>(kMacBytes)) return;
  thread_local std::vector<uint8_t> bytes;  // reused: telemetry is thousands of messages a second
  bytes.resize(static_cast<std::size_t>(size));
  if (message.encode(bytes.data(), 0, size) != size) return;
  if (key != nullptr) {
    const Mac mac = hmac_sha256(*key, bytes.data(), bytes.size() - kMacBytes);
    std::copy(mac.begin(), mac.end(), bytes.end() - static_cast<std::ptrdiff_t>(kMacBytes));
  }
  lcm_.publish(channel, bytes.data(), static_cast<unsigned int>(size));
}

}  // namespace rcc::executive
