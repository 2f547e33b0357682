// The safety monitor each rover runs on every F/T sample (§3.2.2): "If either rover detects a
// sustained force or torque larger than a maximum threshold, a failure is detected and the rover
// stops driving." Thresholds 4.0 N·m on |T_Z| and 44.6 N on |F_Y| (safety.max_torque_z_nm,
// safety.max_force_y_n).
//
// Contract, per sample (the raw samples, not the averaged ones):
//  - |T_Z| > max_torque_z_nm counts one over-limit sample for the torque axis, |F_Y| >
//    max_force_y_n one for the force axis; a sample at or under a limit resets that axis' count.
//    Exactly at the threshold does not count (strictly greater). The two axes count separately;
//    the sign may change between samples (|·| is what is sustained).
//  - An axis reaching safety.sustain_samples consecutive over-limit samples latches a stop. A
//    shorter excursion (a contact spike) does not.
//  - A sample with any non-finite component (force or torque) latches a stop at once.
//  - safety.stuck_samples consecutive samples bit-identical in all six components (a frozen
//    sensor: a live one is noisy) latch a stop (kStuck); 0 disables the check.
//  - missing(): a F/T period without a sample; safety.stale_samples in a row latch a stop
//    (kStale). A sample resets the count.
//  - trip_link_silent(): the rover heard nothing from its partner for too long (kLinkSilent).
//  - trip_partner_stopped(): the partner said over the link that it stopped on a failure
//    (kPartnerStopped): "stop both rovers upon failure" (§3.2.2).
//  - The first stop's reason is kept (axis, value, threshold, samples); later samples change
//    nothing until reset().
//  - allow_relief(now): for a relief move after a stop (a wrist left beyond its limit, which no
//    stopped rover relaxes), each axis' threshold becomes max(limit, |now| + kReliefMargin),
//    at most kReliefCap × the limit: the move may bring the wrist back under its limit, not
//    twist it further. end_relief() restores the limits; reset() keeps the allowance.
//
// check(), tripped(), reason() and reset() are RT safe: no allocation, no exceptions.
#pragma once

#include <string>

#include "rcc/core/control_config.h"
#include "rcc/core/wrench.h"

namespace rcc::core {

enum class SafetyAxis {
  kNone,        // not tripped
  kTorqueZ,     // |T_Z| sustained over max_torque_z_nm
  kForceY,      // |F_Y| sustained over max_force_y_n
  kNonFinite,   // a NaN or Inf component
  kStuck,       // stuck_samples identical samples: a frozen sensor
  kStale,       // stale_samples periods without a sample: a dead sensor or its bus
  kLinkSilent,  // the link from the partner silent past link.silence_timeout_s
  kPartnerStopped,  // the partner stopped on a failure and said so over the link
};

/// Why the monitor latched.
struct SafetyStop {
  SafetyAxis axis = SafetyAxis::kNone;
  /// The value of the sample that latched (N·m or N, signed); for kNonFinite the first
  /// non-finite component.
  double value = 0.0;
  /// The threshold exceeded (N·m or N); 0 for kNonFinite.
  double threshold = 0.0;
  /// Consecutive over-limit samples when it latched (sustain_samples; 1 for kNonFinite).
  int samples = 0;
  /// Component that tripped: "torque_nm.z", "force_n.y", or for kNonFinite e.g. "force_n.x";
  /// for kLinkSilent the partner's role ("leader", "follower"), for kPartnerStopped its name.
  const char* component = "";
  /// Index of the latching sample since construction or reset (0-based).
  long sample_index = -1;
};

/// "safety stop: |torque_nm.z| = 4.5 > 4 for 10 samples". Not RT safe (allocates).
std::string describe(const SafetyStop& stop);
const char* to_string(SafetyAxis axis) noexcept;

/// A relief move's allowance over the wrist's value at its start (ours): the F/T noise of a few
/// samples (0.05 N·m, 0.5 N at 1 σ: docs/world.md) and the small twist its first samples add.
inline constexpr double kReliefMarginTorqueNm = 0.3;
inline constexpr double kReliefMarginForceN = 3.0;
/// The allowance never exceeds this multiple of the limits (ours).
inline constexpr double kReliefCap = 1.25;

class SafetyMonitor {
 public:
  /// Validates `config` (as [safety]); throws ConfigError naming the key. Not RT safe.
  explicit SafetyMonitor(const SafetyConfig& config);

  /// Checks one raw F/T sample; returns true if the monitor is (now or already) tripped. RT safe.
  bool check(const Wrench& sample) noexcept;
  /// One F/T period without a sample; returns true if the monitor is (now or already) tripped.
  bool missing() noexcept;
  /// Latches a link-silence stop: `silent_s` since the partner's (`partner_role`, a string
  /// literal) last message, `timeout_s` allowed.
  void trip_link_silent(double silent_s, double timeout_s, const char* partner_role = "leader") noexcept;
  /// Latches a stop because the partner (`partner`, a string literal) stopped on a failure.
  void trip_partner_stopped(const char* partner) noexcept;
  bool tripped() const noexcept { return stop_.axis != SafetyAxis::kNone; }
  /// The latched reason (axis kNone while not tripped).
  const SafetyStop& reason() const noexcept { return stop_; }
  /// Current consecutive over-limit counts (for status messages).
  int torque_count() const noexcept { return torque_count_; }
  int force_count() const noexcept { return force_count_; }
  /// Clears the latch and the counts: the only way out of a stop. RT safe.
  void reset() noexcept;
  /// A relief move's thresholds from the wrist `now` (see the header). RT safe.
  void allow_relief(const Wrench& now) noexcept;
  void end_relief() noexcept;
  double torque_threshold_nm() const noexcept { return torque_limit_nm_; }
  double force_threshold_n() const noexcept { return force_limit_n_; }

  const SafetyConfig& config() const noexcept { return config_; }

 private:
  void latch(SafetyAxis axis, double value, double threshold, int samples,
             const char* component) noexcept;

  SafetyConfig config_;
  double torque_limit_nm_;  // the thresholds in force: config_'s, or a relief move's
  double force_limit_n_;
  int torque_count_ = 0;
  int force_count_ = 0;
  long samples_seen_ = 0;
  int same_count_ = 0;
  int missing_count_ = 0;
  bool has_last_ = false;
  Wrench last_;
  SafetyStop stop_;
};

}  // namespace rcc::core
