// The document the config tests load: the one rcc-executive reads, a simulated run's (RccConfig
// and [world], whose wrist takes part in a cross-field rule), named in rcc::config as the tests
// use it.
#pragma once

#include "rcc/apps/sim_run_config.h"

namespace rcc::config {
using apps::SimRunConfig;
using apps::apply_override;
using apps::apply_toml;
using apps::load_config;
using apps::to_toml;
}  // namespace rcc::config
