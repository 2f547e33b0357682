// Safety limits above the reference values need an explicit operator decision.
//
// Contract: unsafe_limits(config) lists, one line each ("safety.max_torque_z_nm = 100 N·m is
// above 4 N·m (paper §3.2.2)"), every limit that makes the executive stop later or less readily
// than the reference values: the paper's wrench thresholds (§3.2.2: 4 N·m, 44.6 N), our sustain
// window (10 samples), watchdog (0.3 s) and --fast liveness timeout (5 s). rcc-executive refuses
// to start with any of them unless --allow-unsafe-limits is given, and then prints each as a
// warning (stderr, in the executive's log). Lower (stricter) values need nothing.
#pragma once

#include <string>
#include <vector>

#include "rcc/config/rcc_config.h"

namespace rcc::executive {

std::vector<std::string> unsafe_limits(const config::RccConfig& config);

}  // namespace rcc::executive
