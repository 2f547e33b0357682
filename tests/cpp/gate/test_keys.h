// Keys for the gate's tests: one distinct, recognisable key per first byte.
#pragma once

#include <cstddef>
#include <cstdint>

#include "rcc/gate/packet_gate.h"

namespace rcc::gate::test_keys {

/// The key whose bytes run first, first + 1, first + 2, ... (mod 256).
inline executive::MacKey key_of(uint8_t first) {
  executive::MacKey key{};
  for (std::size_t i = 0; i < key.size(); ++i) key[i] = static_cast<uint8_t>(first + i);
  return key;
}

}  // namespace rcc::gate::test_keys
