// What the executive node's files share (executive_node.cc, executive_admission.cc,
// control_jobs.cc): the outcome's reason text and the holding mask with both grippers closed.
#pragma once

#include <cstdio>
#include <string>

#include "rcc/core/plant.h"
#include "rcc/executive/motion.h"

namespace rcc::executive {

inline void set_reason(MotionOutcome& outcome, const std::string& text) {
  std::snprintf(outcome.reason, sizeof outcome.reason, "%s", text.c_str());
}

inline constexpr int kBothRovers = (1 << core::kRoverCount) - 1;  // both grippers closed

}  // namespace rcc::executive
