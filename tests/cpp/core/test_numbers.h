// The numbers the core's tests share: the tolerance of a hand-computed value, the non-finite
// inputs every law must refuse, and the paper's base speed V_B of 2 cm/s (§3.2).
#pragma once

#include <limits>

namespace rcc::core::test_numbers {

inline constexpr double kTol = 1e-12;
inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
inline constexpr double kInfinity = std::numeric_limits<double>::infinity();
inline constexpr double kVb = 0.02;  // m/s

}  // namespace rcc::core::test_numbers
