// The safety monitor (see safety_monitor.h).
#include "rcc/core/safety_monitor.h"

#include <algorithm>

#include <cmath>

#include "rcc/core/params.h"

namespace rcc::core {
namespace {

const SafetyConfig& validated(const SafetyConfig& config) {
  validate_fields(config, "safety");
  return config;
}

constexpr const char* kComponents[6] = {"force_n.x",  "force_n.y",  "force_n.z",
                                        "torque_nm.x", "torque_nm.y", "torque_nm.z"};

}  // namespace

const char* to_string(SafetyAxis axis) noexcept {
  switch (axis) {
    case SafetyAxis::kNone: return "none";
    case SafetyAxis::kTorqueZ: return "torque_z";
    case SafetyAxis::kForceY: return "force_y";
    case SafetyAxis::kNonFinite: return "non_finite";
    case SafetyAxis::kStuck: return "stuck";
    case SafetyAxis::kStale: return "stale";
    case SafetyAxis::kLinkSilent: return "link_silent";
    case SafetyAxis::kPartnerStopped: return "partner_stopped";
  }
  return "unknown";
}

std::string describe(const SafetyStop& stop) {
  switch (stop.axis) {
    case SafetyAxis::kNone: return "no safety stop";
    case SafetyAxis::kNonFinite:
      return std::string("safety stop: ") + stop.component + " = " + format_value(stop.value) +
             " is not finite (sample " + std::to_string(stop.sample_index) + ")";
    case SafetyAxis::kStuck:
      return "safety stop: F/T sensor stuck: " + std::to_string(stop.samples) +
             " identical samples (force_n.y = " + format_value(stop.value) + ", sample " +
             std::to_string(stop.sample_index) + ")";
    case SafetyAxis::kStale:
      return "safety stop: F/T sensor stale: no sample for " + std::to_string(stop.samples) +
             " periods (sample " + std::to_string(stop.sample_index) + ")";
    case SafetyAxis::kLinkSilent:
      return std::string("safety stop: link to the ") + stop.component + " silent for " +
             format_value(stop.value) + " s > link.silence_timeout_s = " + format_value(stop.threshold) + " s";
    case SafetyAxis::kPartnerStopped:
      return std::string("safety stop: ") + stop.component + " stopped on a failure and said so over the link";
    default:
      return std::string("safety stop: |") + stop.component + "| = " +
             format_value(std::abs(stop.value)) + " > " + format_value(stop.threshold) + " for " +
             std::to_string(stop.samples) + " samples (sample " +
             std::to_string(stop.sample_index) + ")";
  }
}

SafetyMonitor::SafetyMonitor(const SafetyConfig& config)
    : config_(validated(config)),
      torque_limit_nm_(config_.max_torque_z_nm),
      force_limit_n_(config_.max_force_y_n) {}

void SafetyMonitor::allow_relief(const Wrench& now) noexcept {
  const double t = std::abs(now.torque_nm.z()) + kReliefMarginTorqueNm;
  const double f = std::abs(now.force_n.y()) + kReliefMarginForceN;
  torque_limit_nm_ = std::isfinite(t) ? std::clamp(t, config_.max_torque_z_nm, kReliefCap * config_.max_torque_z_nm)
                                      : config_.max_torque_z_nm;
  force_limit_n_ = std::isfinite(f) ? std::clamp(f, config_.max_force_y_n, kReliefCap * config_.max_force_y_n)
                                    : config_.max_force_y_n;
}

void SafetyMonitor::end_relief() noexcept {
  torque_limit_nm_ = config_.max_torque_z_nm;
  force_limit_n_ = config_.max_force_y_n;
}

void SafetyMonitor::latch(SafetyAxis axis, double value, double threshold, int samples,
                          const char* component) noexcept {
  stop_ = SafetyStop{axis, value, threshold, samples, component, samples_seen_};
}

bool SafetyMonitor::check(const Wrench& sample) noexcept {
  if (tripped()) return true;
  const double components[6] = {sample.force_n.x(),   sample.force_n.y(),   sample.force_n.z(),
                                sample.torque_nm.x(), sample.torque_nm.y(), sample.torque_nm.z()};
  for (int i = 0; i < 6; ++i) {
    if (!std::isfinite(components[i])) {
      latch(SafetyAxis::kNonFinite, components[i], 0.0, 1, kComponents[i]);
      ++samples_seen_;
      return true;
    }
  }
  missing_count_ = 0;
  same_count_ = has_last_ && sample.force_n == last_.force_n && sample.torque_nm == last_.torque_nm
                    ? same_count_ + 1
                    : 1;
  last_ = sample;
  has_last_ = true;
  if (config_.stuck_samples > 0 && same_count_ >= config_.stuck_samples) {
    latch(SafetyAxis::kStuck, sample.force_n.y(), 0.0, same_count_, kComponents[1]);
    ++samples_seen_;
    return true;
  }
  const double t_z = sample.torque_nm.z();
  const double f_y = sample.force_n.y();
  torque_count_ = std::abs(t_z) > torque_limit_nm_ ? torque_count_ + 1 : 0;
  force_count_ = std::abs(f_y) > force_limit_n_ ? force_count_ + 1 : 0;
  if (torque_count_ >= config_.sustain_samples) {
    latch(SafetyAxis::kTorqueZ, t_z, torque_limit_nm_, torque_count_, kComponents[5]);
  } else if (force_count_ >= config_.sustain_samples) {
    latch(SafetyAxis::kForceY, f_y, force_limit_n_, force_count_, kComponents[1]);
  }
  ++samples_seen_;
  return tripped();
}

bool SafetyMonitor::missing() noexcept {
  if (tripped()) return true;
  ++missing_count_;
  if (missing_count_ >= config_.stale_samples) {
    latch(SafetyAxis::kStale, 0.0, 0.0, missing_count_, "");
  }
  ++samples_seen_;
  return tripped();
}

void SafetyMonitor::trip_link_silent(double silent_s, double timeout_s, const char* partner_role) noexcept {
  if (!tripped()) latch(SafetyAxis::kLinkSilent, silent_s, timeout_s, 0, partner_role);
}

void SafetyMonitor::trip_partner_stopped(const char* partner) noexcept {
  if (!tripped()) latch(SafetyAxis::kPartnerStopped, 0.0, 0.0, 0, partner);
}

void SafetyMonitor::reset() noexcept {
  same_count_ = 0;
  missing_count_ = 0;
  has_last_ = false;
  torque_count_ = 0;
  force_count_ = 0;
  samples_seen_ = 0;
  stop_ = SafetyStop{};
}

}  // namespace rcc::core
