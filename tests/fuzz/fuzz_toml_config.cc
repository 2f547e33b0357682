// libFuzzer target: the configuration loader (cpp/config, on the document rcc-executive reads:
// rcc/apps/sim_run_config.h) on arbitrary text, as a TOML document (--config FILE) and as a
// --set override. Contract checked: no crash, no sanitizer report; a bad input throws
// ConfigError (nothing else) and leaves the configuration unchanged (it applies whole documents
// only; checked on every 16th input); an accepted one serialises.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "rcc/apps/sim_run_config.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  static const std::string before = rcc::apps::to_toml(rcc::apps::SimRunConfig{});
  static unsigned count = 0;
  const bool compare = (++count % 16) == 0;  // the unchanged-config check on every 16th input (speed)
  for (const bool as_override : {false, true}) {
    rcc::apps::SimRunConfig config;
    try {
      if (as_override) {
        rcc::apps::apply_override(config, text);
      } else {
        rcc::apps::apply_toml(config, text, "fuzz");
      }
      (void)rcc::apps::to_toml(config);
    } catch (const rcc::core::ConfigError&) {
      if (compare && rcc::apps::to_toml(config) != before) std::abort();  // a failed input changed the config
    }
  }
  return 0;
}
