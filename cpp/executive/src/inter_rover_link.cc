// The simulated inter-rover radio's loss draws (see inter_rover_link.h).
#include "rcc/executive/inter_rover_link.h"

namespace rcc::executive {

double LossGenerator::uniform01() noexcept {
  // splitmix64
  uint64_t z = (state_ += 0x9E3779B97F4A7C15ULL);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  z ^= z >> 31;
  return static_cast<double>(z >> 11) * 0x1.0p-53;
}

}  // namespace rcc::executive
