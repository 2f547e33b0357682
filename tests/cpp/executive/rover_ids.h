// The two rovers' ids by their short names, for the executive's tests.
#pragma once

#include "rcc/core/plant.h"

namespace rcc::executive::testing {

inline constexpr auto kSrr = core::RoverId::kSrr;
inline constexpr auto kSrr2k = core::RoverId::kSrr2k;

}  // namespace rcc::executive::testing
