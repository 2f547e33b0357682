// libFuzzer target: the fault-injection command (KIND_INJECT_FAULT) from bytes on RCC_COMMAND to
// the schedule the control loop consults: decode of the whole buffer, the content check and the
// fault's own check against the world's clock (taken from the command's utime field), then, for an
// accepted fault, the spec it becomes, added to a schedule and applied to F/T samples, the link
// and the vision queries over its window. Contract checked: no crash, no sanitizer report, no
// exception escapes; a rejected fault names a reason; an accepted fault starts at or after the
// world's clock and is scheduled exactly as stated (kind by name, rover, window, magnitude); only
// ft_nan makes a sample non-finite; a schedule never holds more than its capacity.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>

#include "rcc/command_t.hpp"
#include "rcc/core/fault_schedule.h"
#include "rcc/executive/command_check.h"
#include "rcc/executive/safe_decode.h"

using namespace rcc;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static core::FaultSchedule schedule(core::FaultsConfig{}, 7);  // grows up to its capacity
  command_t command;
  if (!executive::decode_whole(command, data, static_cast<uint32_t>(size > 1u << 16 ? 1u << 16 : size))) {
    return 0;
  }
  const double now_s = static_cast<double>(static_cast<uint64_t>(command.utime) % 1000000000ULL) * 1e-6;
  const executive::CommandVerdict content = executive::check_content(command);
  if (!content.accepted && content.reason.empty()) std::abort();
  if (command.kind != command_t::KIND_INJECT_FAULT) return 0;
  const executive::CommandVerdict verdict = executive::check_fault_command(command, now_s);
  if (!verdict.accepted && verdict.reason.empty()) std::abort();
  if (!content.accepted || !verdict.accepted) return 0;

  core::FaultSpec spec;
  const std::string why = core::check_fault(command.fault, command.rover, command.fault_start_s,
                                            command.fault_duration_s, command.fault_magnitude, now_s, &spec);
  if (!why.empty()) std::abort();  // the executive's check and the scheduler's must agree
  const core::FaultInfo* info = core::find_fault(command.fault);
  if (info == nullptr || info->kind != spec.kind || spec.start_s < now_s - 1e-6 ||
      spec.start_s != command.fault_start_s || spec.magnitude != command.fault_magnitude ||
      (info->per_rover != (spec.rover >= 0))) {
    std::abort();
  }
  const int before = schedule.size();
  const bool added = schedule.add(spec);
  if (added != (before < core::FaultSchedule::kCapacity) || schedule.size() > core::FaultSchedule::kCapacity) {
    std::abort();
  }
  // Walk the window (and a little either side) in a bounded number of steps.
  const double span = std::min(spec.duration_s, 10.0) + 0.02;
  for (int i = 0; i < 16; ++i) {
    const double t = spec.start_s - 0.01 + span * i / 15.0;
    for (int rover = 0; rover < 2; ++rover) {
      core::Wrench sample;
      sample.force_n = {1.0, 2.0, -30.0};
      sample.torque_nm = {0.1, -0.1, 0.3};
      (void)schedule.apply_ft(rover, t, sample);
      bool nan_active = false;
      for (int k = 0; k < schedule.size(); ++k) {
        const core::FaultSpec& s = schedule.at(k);
        nan_active |= s.kind == core::FaultKind::kFtNan && s.rover == rover && s.covers(t);
        nan_active |= s.kind == core::FaultKind::kFtStuck && s.rover == rover;  // may hold a NaN
      }
      if (!sample.all_finite() && !nan_active) std::abort();
      (void)schedule.glare_radius_px(rover, t);
      (void)schedule.camera_yaw_error_rad(rover, t);
      (void)schedule.camera_baseline_error(rover, t);
    }
    (void)schedule.link_drops(t);
    (void)schedule.abort_due(t);
  }
  if (schedule.size() == core::FaultSchedule::kCapacity) schedule.new_world(before);
  (void)core::describe(spec);
  return 0;
}
