// Validating RccConfig (see rcc_config.h).
#include "rcc/config/rcc_config.h"

#include <cmath>

namespace rcc::config {

void RccConfig::validate() const {
  core::validate_fields(*this, "");
  validate_rules();
}

void RccConfig::validate_rules() const {
  timing.physics_steps_per_ft_sample();
  // --fast: the world may run `lead` ahead of the supervisor's acknowledged time, and the
  // sim-time watchdog fires `watchdog` after it; a lead beyond the watchdog would stop every
  // motion before the supervisor could answer (executive/lockstep.h).
  if (executive.lockstep_lead_s > executive.watchdog_timeout_s) {
    throw core::ConfigError("executive.lockstep_lead_s = " + core::format_value(executive.lockstep_lead_s) +
                            " exceeds executive.watchdog_timeout_s = " +
                            core::format_value(executive.watchdog_timeout_s) +
                            "; accepted: lockstep_lead_s <= watchdog_timeout_s");
  }
  // The follower holds an action sent at most one tick plus the latency ago: a silence timeout
  // below that would stop every follower in every motion.
  const double period_s = 1.0 / timing.action_rate_hz;
  if (link.silence_timeout_s <= link.latency_s + period_s) {
    throw core::ConfigError("link.silence_timeout_s = " + core::format_value(link.silence_timeout_s) +
                            " s is not above link.latency_s + one action period = " +
                            core::format_value(link.latency_s + period_s) +
                            " s; accepted: larger (the follower would stop in every motion)");
  }
  // Each rover's silence check compares its partner's send time with its own clock: the clock
  // offset adds to the apparent silence in one direction (the follower's check when its clock is
  // ahead, the leader's when it is behind), so it must leave the timeout room for a tick and the
  // latency.
  if (std::abs(link.clock_offset_s) + link.latency_s + period_s >= link.silence_timeout_s) {
    throw core::ConfigError("link.clock_offset_s = " + core::format_value(link.clock_offset_s) +
                            " s: |offset| + link.latency_s + one action period = " +
                            core::format_value(std::abs(link.clock_offset_s) + link.latency_s + period_s) +
                            " s reaches link.silence_timeout_s = " + core::format_value(link.silence_timeout_s) +
                            " s; accepted: below it (a rover would stop on a silence that is only its clock)");
  }
}

}  // namespace rcc::config
