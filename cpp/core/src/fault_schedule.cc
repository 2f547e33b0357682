// Run-time fault injection (see fault_schedule.h).
#include "rcc/core/fault_schedule.h"

#include <cmath>
#include <limits>

namespace rcc::core {
namespace {

// Magnitude ranges: wide enough to provoke every outcome, never non-finite.
constexpr FaultInfo kFaults[kFaultKinds] = {
    {FaultKind::kFtStuck, "ft_stuck", true, "", "", 0.0, 0.0, 0.0},
    {FaultKind::kFtSpikeForceY, "ft_spike_force_y", true, "force_y_n", "N", -1000.0, 1000.0, 100.0},
    {FaultKind::kFtSpikeTorqueZ, "ft_spike_torque_z", true, "torque_z_nm", "N·m", -100.0, 100.0, 10.0},
    {FaultKind::kFtNan, "ft_nan", true, "", "", 0.0, 0.0, 0.0},
    {FaultKind::kFtDriftForceY, "ft_drift_force_y", true, "force_y_rate_n_per_s", "N/s", -100.0, 100.0, 5.0},
    {FaultKind::kFtDriftTorqueZ, "ft_drift_torque_z", true, "torque_z_rate_nm_per_s", "N·m/s", -10.0, 10.0, 0.5},
    {FaultKind::kFtDropout, "ft_dropout", true, "", "", 0.0, 0.0, 0.0},
    {FaultKind::kLinkOutage, "link_outage", false, "", "", 0.0, 0.0, 0.0},
    {FaultKind::kLinkLoss, "link_loss", false, "loss_probability", "", 0.0, 1.0, 0.5},
    {FaultKind::kWheelSlip, "wheel_slip", true, "traction_scale", "", 0.0, 1.0, 0.1},
    {FaultKind::kVisionGlare, "vision_glare", true, "radius_px", "px", 1.0, 2000.0, 250.0},
    {FaultKind::kCameraYaw, "camera_yaw", true, "yaw_error_rad", "rad", -0.5, 0.5, 0.02},
    {FaultKind::kCameraBaseline, "camera_baseline", true, "baseline_error", "", -0.5, 0.5, 0.02},
    {FaultKind::kExecutiveAbort, "executive_abort", false, "", "", 0.0, 0.0, 0.0},
};

constexpr double kMaxTimeS = 1.0e6;

uint64_t splitmix64(uint64_t& state) noexcept {
  uint64_t z = (state += 0x9E3779B97F4A7C15ULL);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

uint64_t seed_state(uint64_t seed) noexcept { return seed ^ 0x4641554C545F5243ULL; /* "FAULT_RC" */ }

}  // namespace

const FaultInfo& fault_info(FaultKind kind) noexcept {
  return kFaults[static_cast<int>(kind)];
}

const FaultInfo* find_fault(std::string_view name) noexcept {
  for (const FaultInfo& info : kFaults) {
    if (name == info.name) return &info;
  }
  return nullptr;
}

std::string fault_names() {
  std::string out;
  for (const FaultInfo& info : kFaults) out += (out.empty() ? "" : ", ") + std::string(info.name);
  return out;
}

std::string check_fault(std::string_view name, std::string_view rover, double start_s,
                        double duration_s, double magnitude, double now_s, FaultSpec* out) {
  const FaultInfo* info = find_fault(name);
  if (info == nullptr) {
    return "fault = \"" + std::string(name.substr(0, 64)) + "\" is not a fault; accepted: " +
           fault_names();
  }
  const std::string what = std::string(info->name) + ": ";
  int rover_index = -1;
  if (info->per_rover) {
    if (rover == "srr") {
      rover_index = 0;
    } else if (rover == "srr2k") {
      rover_index = 1;
    } else {
      return what + "rover = \"" + std::string(rover.substr(0, 64)) +
             "\" is not a rover; accepted: \"srr\", \"srr2k\"";
    }
  } else if (!rover.empty()) {
    return what + "rover is set, but this fault is not per rover; accepted: \"\"";
  }
  for (const auto& [field, value] : {std::pair<const char*, double>{"fault_start_s", start_s},
                                     {"fault_duration_s", duration_s},
                                     {"fault_magnitude", magnitude}}) {
    if (!std::isfinite(value)) return what + field + " = " + format_value(value) + " is not a finite number";
  }
  // 1 µs of slack: messages carry the world's time in whole µs (utime).
  if (start_s < now_s - 1.0e-6 || start_s > kMaxTimeS) {
    // The clock to the µs the messages carry (a sum of 5 ms steps is not exactly 0.1 s).
    return what + "fault_start_s = " + format_value(start_s) +
           " s is out of range; accepted: [" + format_value(std::round(now_s * 1e6) / 1e6) +
           " (the world's clock now), 1e6] s";
  }
  const bool abort = info->kind == FaultKind::kExecutiveAbort;
  if (abort ? duration_s != 0.0 : (duration_s <= 0.0 || duration_s > kMaxTimeS)) {
    return what + "fault_duration_s = " + format_value(duration_s) + " s is out of range; accepted: " +
           (abort ? "0 (the abort is an instant)" : "(0, 1e6] s");
  }
  if (info->magnitude_key[0] == '\0') {
    if (magnitude != 0.0) return what + "fault_magnitude is set, but this fault has none; accepted: 0";
  } else if (magnitude < info->min_magnitude || magnitude > info->max_magnitude) {
    return what + "fault_magnitude (" + info->magnitude_key + ") = " + format_value(magnitude) +
           " is out of range; accepted: " + describe(RealRange{info->min_magnitude, info->max_magnitude}) +
           (info->unit[0] != '\0' ? std::string(" ") + info->unit : std::string());
  }
  if (out != nullptr) *out = FaultSpec{info->kind, rover_index, start_s, abort ? 0.0 : duration_s, magnitude};
  return "";
}

std::string describe(const FaultSpec& spec) {
  const FaultInfo& info = fault_info(spec.kind);
  std::string text = info.name;
  if (spec.rover >= 0) text += spec.rover == 0 ? " on srr" : " on srr2k";
  text += " from " + format_value(spec.start_s) + " s";
  if (spec.kind != FaultKind::kExecutiveAbort) text += " for " + format_value(spec.duration_s) + " s";
  if (info.magnitude_key[0] != '\0') {
    text += std::string(", ") + info.magnitude_key + " = " + format_value(spec.magnitude);
  }
  return text;
}

std::array<FaultEntry, kFaultKinds> FaultsConfig::defaults() {
  std::array<FaultEntry, kFaultKinds> out{};
  for (int i = 0; i < kFaultKinds; ++i) {
    out[static_cast<std::size_t>(i)].kind = kFaults[i].kind;
    out[static_cast<std::size_t>(i)].magnitude = kFaults[i].default_magnitude;
  }
  return out;
}

FaultSchedule::FaultSchedule(const FaultsConfig& config, uint64_t seed) : rng_state_(seed_state(seed)) {
  for (const FaultEntry& entry : config.entries) {
    const FaultInfo& info = fault_info(entry.kind);
    if (entry.duration_s <= 0.0 || count_ >= kCapacity) continue;
    FaultSpec spec;
    spec.kind = entry.kind;
    spec.rover = info.per_rover ? (entry.rover == "srr2k" ? 1 : 0) : -1;
    spec.start_s = entry.start_s;
    spec.duration_s = entry.kind == FaultKind::kExecutiveAbort ? 0.0 : entry.duration_s;
    spec.magnitude = info.magnitude_key[0] != '\0' ? entry.magnitude : 0.0;
    specs_[static_cast<std::size_t>(count_++)] = spec;
  }
  config_count_ = count_;
}

bool FaultSchedule::add(const FaultSpec& spec) noexcept {
  if (count_ >= kCapacity) return false;
  specs_[static_cast<std::size_t>(count_++)] = spec;
  return true;
}

void FaultSchedule::new_world(uint64_t seed) noexcept {
  count_ = config_count_;
  rng_state_ = seed_state(seed);
  holding_ = {};
}

double FaultSchedule::uniform01() noexcept {
  return static_cast<double>(splitmix64(rng_state_) >> 11) * 0x1.0p-53;
}

bool FaultSchedule::apply_ft(int rover, double now_s, Wrench& sample) noexcept {
  const auto r = static_cast<std::size_t>(rover);
  bool stuck = false;
  bool present = true;
  for (int i = 0; i < count_; ++i) {
    const FaultSpec& s = specs_[static_cast<std::size_t>(i)];
    if (s.rover != rover || !s.covers(now_s)) continue;
    const double elapsed_s = now_s - s.start_s;
    switch (s.kind) {
      case FaultKind::kFtStuck: stuck = true; break;
      case FaultKind::kFtSpikeForceY: sample.force_n.y() += s.magnitude; break;
      case FaultKind::kFtSpikeTorqueZ: sample.torque_nm.z() += s.magnitude; break;
      case FaultKind::kFtNan: sample.force_n.y() = std::numeric_limits<double>::quiet_NaN(); break;
      case FaultKind::kFtDriftForceY: sample.force_n.y() += s.magnitude * elapsed_s; break;
      case FaultKind::kFtDriftTorqueZ: sample.torque_nm.z() += s.magnitude * elapsed_s; break;
      case FaultKind::kFtDropout: present = false; break;
      default: break;
    }
  }
  if (stuck) {
    if (!holding_[r]) {
      holding_[r] = true;
      held_[r] = sample;  // the value when the fault began
    }
    sample = held_[r];
  } else {
    holding_[r] = false;
  }
  return present;
}

bool FaultSchedule::link_drops(double now_s) noexcept {
  bool lost = false;
  for (int i = 0; i < count_; ++i) {
    const FaultSpec& s = specs_[static_cast<std::size_t>(i)];
    if (!s.covers(now_s)) continue;
    if (s.kind == FaultKind::kLinkOutage) lost = true;
    // One draw per message and burst, whatever the outcome: the stream stays in step.
    if (s.kind == FaultKind::kLinkLoss && uniform01() < s.magnitude) lost = true;
  }
  return lost;
}

bool FaultSchedule::abort_due(double now_s) const noexcept {
  for (int i = 0; i < count_; ++i) {
    const FaultSpec& s = specs_[static_cast<std::size_t>(i)];
    if (s.kind == FaultKind::kExecutiveAbort && now_s >= s.start_s) return true;
  }
  return false;
}

double FaultSchedule::sum_of(FaultKind kind, int rover, double now_s) const noexcept {
  double total = 0.0;
  for (int i = 0; i < count_; ++i) {
    const FaultSpec& s = specs_[static_cast<std::size_t>(i)];
    if (s.kind == kind && s.rover == rover && s.covers(now_s)) total += s.magnitude;
  }
  return total;
}

double FaultSchedule::glare_radius_px(int rover, double now_s) const noexcept {
  double radius = 0.0;
  for (int i = 0; i < count_; ++i) {
    const FaultSpec& s = specs_[static_cast<std::size_t>(i)];
    if (s.kind == FaultKind::kVisionGlare && s.rover == rover && s.covers(now_s)) {
      radius = std::max(radius, s.magnitude);
    }
  }
  return radius;
}

double FaultSchedule::camera_yaw_error_rad(int rover, double now_s) const noexcept {
  return sum_of(FaultKind::kCameraYaw, rover, now_s);
}

double FaultSchedule::camera_baseline_error(int rover, double now_s) const noexcept {
  return sum_of(FaultKind::kCameraBaseline, rover, now_s);
}

}  // namespace rcc::core
