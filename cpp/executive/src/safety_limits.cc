// Safety limits above the reference values (see safety_limits.h).
#include "rcc/executive/safety_limits.h"

#include <sstream>

namespace rcc::executive {
namespace {

struct Reference {
  const char* key;
  double value;
  double reference;
  const char* unit;
  const char* source;
};

std::string describe(const Reference& r) {
  std::ostringstream out;
  out << r.key << " = " << r.value << " " << r.unit << " is above " << r.reference << " " << r.unit
      << " (" << r.source << ")";
  return out.str();
}

}  // namespace

std::vector<std::string> unsafe_limits(const config::RccConfig& config) {
  const Reference limits[] = {
      {"safety.max_torque_z_nm", config.safety.max_torque_z_nm, 4.0, "N·m", "paper §3.2.2"},
      {"safety.max_force_y_n", config.safety.max_force_y_n, 44.6, "N", "paper §3.2.2"},
      {"safety.sustain_samples", static_cast<double>(config.safety.sustain_samples), 10.0, "samples",
       "the reference sustain window, 50 ms at 200 Hz"},
      {"executive.watchdog_timeout_s", config.executive.watchdog_timeout_s, 0.3, "s",
       "the reference watchdog"},
      {"executive.liveness_timeout_s", config.executive.liveness_timeout_s, 5.0, "s",
       "the reference --fast liveness timeout"},
  };
  std::vector<std::string> found;
  for (const Reference& r : limits) {
    if (r.value > r.reference) found.push_back(describe(r));
  }
  return found;
}

}  // namespace rcc::executive
