// Decoding an LCM message from untrusted bytes.
//
// Contract: decode_whole(message, data, size) is true only when the bytes decode as the type
// (fingerprint included) and the decode consumed every byte (trailing bytes would not be covered
// by the trailing mac). It never throws: lcm-gen's C++ decoder throws std::length_error on a
// string whose length field is 0 (found by tests/fuzz/fuzz_command_admission), and
// std::bad_alloc is possible on a huge array length; both count as "does not decode".
#pragma once

#include <cstdint>

namespace rcc::executive {

template <class Message>
bool decode_whole(Message& message, const void* data, uint32_t size) noexcept {
  try {
    const int used = message.decode(data, 0, static_cast<int>(size));
    return used >= 0 && static_cast<uint32_t>(used) == size;
  } catch (...) {
    return false;
  }
}

}  // namespace rcc::executive
