// Cross-field checks of the timing configuration.
#include <cmath>

#include "rcc/core/control_config.h"

namespace rcc::core {

int TimingConfig::physics_steps_per_ft_sample() const {
  const double ratio = ft_period_s() / physics_dt_s;
  const long steps = std::lround(ratio);
  if (steps < 1 || std::abs(ratio - static_cast<double>(steps)) > 1e-9 * ratio) {
    throw ConfigError("timing.physics_dt_s = " + format_value(physics_dt_s) +
                      " does not divide the F/T period 1/(action_rate_hz * ft_samples_per_action) = " +
                      format_value(ft_period_s()) + " s; accepted: F/T period / n for a whole n >= 1");
  }
  return static_cast<int>(steps);
}

}  // namespace rcc::core
