// Run-time fault injection (simulation only): the faults, their configuration ([faults]) and the
// schedule the executive consults. Pure logic: std only, no ODE, OpenCV or LCM.
//
// A fault acts over the simulated-time window [start_s, start_s + duration_s) of the world's
// clock (restarted by a reset_world); duration_s = 0 means "off" in the config. Each fault has at
// most one magnitude, whose unit its config key names (force_y_n, traction_scale, ...). The
// executive applies them where the real signal would be corrupted:
//
//   ft_stuck            the rover's F/T sample is frozen at its value when the fault began
//   ft_spike_force_y    force_n.y + force_y_n on every sample of the window (a short burst; one
//                       sample when the window is one F/T period)
//   ft_spike_torque_z   torque_nm.z + torque_z_nm, likewise
//   ft_nan              force_n.y = NaN
//   ft_drift_force_y    force_n.y + force_y_rate_n_per_s · (t - start_s)   (bias drift)
//   ft_drift_torque_z   torque_nm.z + torque_z_rate_nm_per_s · (t - start_s)
//   ft_dropout          no sample at all reaches the rover's stack
//   link_outage         every inter-rover message of the window is lost (both directions)
//   link_loss           each tick's messages (both directions) are lost with loss_probability
//                       (seeded draws): a loss burst
//   wheel_slip          the rover's wheel-sand friction is scaled by traction_scale (sim hook)
//   vision_glare        a saturated disc of radius_px at the centre of both images
//   camera_yaw          the rover's camera is mounted yaw_error_rad off what its calibration says
//   camera_baseline     ... with a stereo baseline off by baseline_error (fraction)
//   executive_abort     the executive calls abort() at start_s (as on a crash)
//
// Determinism: the schedule depends only on simulated time and its seed (the world's), so a
// seeded --fast run with the same faults is bit-for-bit repeatable. apply_ft(), link_drops(),
// abort_due() and the vision queries are RT safe (no allocation, no exceptions).
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <string_view>

#include "rcc/core/params.h"
#include "rcc/core/wrench.h"

namespace rcc::core {

enum class FaultKind : int8_t {
  kFtStuck,
  kFtSpikeForceY,
  kFtSpikeTorqueZ,
  kFtNan,
  kFtDriftForceY,
  kFtDriftTorqueZ,
  kFtDropout,
  kLinkOutage,
  kLinkLoss,
  kWheelSlip,
  kVisionGlare,
  kCameraYaw,
  kCameraBaseline,
  kExecutiveAbort,
};
inline constexpr int kFaultKinds = 14;

/// The static description of a fault kind.
struct FaultInfo {
  FaultKind kind;
  const char* name;           // "ft_stuck": the config section and the command's fault name
  bool per_rover;             // needs a rover ("srr" or "srr2k")
  const char* magnitude_key;  // "" when the fault has no magnitude
  const char* unit;           // of the magnitude ("N", "N·m/s", "" dimensionless)
  double min_magnitude;
  double max_magnitude;
  double default_magnitude;
};

const FaultInfo& fault_info(FaultKind kind) noexcept;
/// nullptr when `name` is not a fault.
const FaultInfo* find_fault(std::string_view name) noexcept;
/// "ft_stuck, ft_spike_force_y, ...": every fault name, for messages.
std::string fault_names();

/// One scheduled fault. rover: 0 = SRR, 1 = SRR2K, -1 for faults that are not per rover.
struct FaultSpec {
  FaultKind kind = FaultKind::kFtStuck;
  int rover = -1;
  double start_s = 0.0;
  double duration_s = 0.0;
  double magnitude = 0.0;

  bool covers(double time_s) const noexcept {
    return time_s >= start_s && time_s < start_s + duration_s;
  }
};

/// Checks a fault as a command states it; "" and *out filled when valid, else the reason naming
/// the field and what is accepted. `now_s`: the world's clock (a window must not start before it).
std::string check_fault(std::string_view name, std::string_view rover, double start_s,
                        double duration_s, double magnitude, double now_s, FaultSpec* out);

/// "ft_spike_force_y on srr from 2 s for 0.1 s, force_y_n = 100". Not RT safe.
std::string describe(const FaultSpec& spec);

/// [faults.<name>]: one fault's configuration.
struct FaultEntry {
  FaultKind kind = FaultKind::kFtStuck;
  std::string rover = "srr";
  double start_s = 0.0;
  double duration_s = 0.0;  // 0 = off
  double magnitude = 0.0;

  template <class V>
  void visit(V& v) {
    const FaultInfo& info = fault_info(kind);
    if (info.per_rover) v.text("rover", rover, {"srr", "srr2k"});
    v.real("start_s", start_s, {0.0, 1.0e6}, "s");
    v.real("duration_s", duration_s, {0.0, 1.0e6}, "s");
    if (info.magnitude_key[0] != '\0') {
      v.real(info.magnitude_key, magnitude, {info.min_magnitude, info.max_magnitude}, info.unit);
    }
  }
};

/// [faults]: every fault, off by default (simulation only).
struct FaultsConfig {
  std::array<FaultEntry, kFaultKinds> entries = defaults();

  static std::array<FaultEntry, kFaultKinds> defaults();

  template <class V>
  void visit(V& v) {
    for (FaultEntry& entry : entries) v.section(fault_info(entry.kind).name, entry);
  }
};

/// The faults of a run: those of the config, then those commanded.
class FaultSchedule {
 public:
  static constexpr int kCapacity = 32;

  /// The config's faults (duration_s > 0); `seed` seeds the loss-burst draws.
  FaultSchedule(const FaultsConfig& config, uint64_t seed);

  /// Adds a commanded fault; false when the schedule is full.
  bool add(const FaultSpec& spec) noexcept;
  /// A rebuilt world (its clock restarts): the commanded faults go, the config's stay; the draws
  /// are re-seeded.
  void new_world(uint64_t seed) noexcept;
  int size() const noexcept { return count_; }
  const FaultSpec& at(int i) const noexcept { return specs_[static_cast<std::size_t>(i)]; }

  /// F/T faults on one sample of `rover` at now_s; false when the sample is dropped (dropout).
  bool apply_ft(int rover, double now_s, Wrench& sample) noexcept;
  /// True when the leader's message sent at now_s is lost (outage, or a loss-burst draw).
  bool link_drops(double now_s) noexcept;
  /// True from the first executive_abort's start_s on.
  bool abort_due(double now_s) const noexcept;
  /// Vision faults of `rover` at now_s (0 when none).
  double glare_radius_px(int rover, double now_s) const noexcept;
  double camera_yaw_error_rad(int rover, double now_s) const noexcept;
  double camera_baseline_error(int rover, double now_s) const noexcept;

 private:
  double uniform01() noexcept;
  double sum_of(FaultKind kind, int rover, double now_s) const noexcept;

  std::array<FaultSpec, kCapacity> specs_{};
  int count_ = 0;
  int config_count_ = 0;
  uint64_t rng_state_ = 0;
  // ft_stuck: the frozen sample per rover, while a stuck window holds.
  std::array<bool, 2> holding_{};
  std::array<Wrench, 2> held_{};
};

}  // namespace rcc::core
