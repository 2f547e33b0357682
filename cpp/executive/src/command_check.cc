// Admission of commands (see command_check.h).
#include "rcc/executive/command_check.h"

#include <cmath>
#include <utility>

namespace rcc::executive {
namespace {

using Ack = rcc::command_ack_t;
using Cmd = rcc::command_t;

CommandVerdict nonpositive_seq(const Cmd& c) {
  return CommandVerdict::reject(Ack::REASON_OUT_OF_RANGE,
                                "seq = " + std::to_string(c.seq) + " is out of range; accepted: > 0");
}

CommandVerdict unknown_kind(const Cmd& c) {
  return CommandVerdict::reject(Ack::REASON_UNKNOWN_KIND,
                                "kind = " + std::to_string(static_cast<int>(c.kind)) +
                                    " is not a known command kind; accepted: 0.." +
                                    std::to_string(kind_count() - 1) + " (command_t.KIND_*)");
}

/// Every numeric field, used by the kind or not.
CommandVerdict check_finite(const Cmd& c) {
  const std::pair<const char*, double> numeric[] = {
      {"distance_m", c.distance_m},         {"angle_rad", c.angle_rad},
      {"speed_mps", c.speed_mps},           {"srr_distance_m", c.srr_distance_m},
      {"srr2k_distance_m", c.srr2k_distance_m}, {"srr_angle_rad", c.srr_angle_rad},
      {"srr2k_angle_rad", c.srr2k_angle_rad},   {"arm_reach_m", c.arm_reach_m},
      {"arm_height_m", c.arm_height_m},     {"leader_delay_s", c.leader_delay_s},
      {"formation_error_x_m", c.formation_error_x_m},
      {"formation_error_y_m", c.formation_error_y_m},
      {"start_x_m", c.start_x_m},           {"start_y_m", c.start_y_m},
      {"start_yaw_rad", c.start_yaw_rad},     {"fault_start_s", c.fault_start_s},
      {"fault_duration_s", c.fault_duration_s}, {"fault_magnitude", c.fault_magnitude}};
  for (const auto& [field, value] : numeric) {
    if (!std::isfinite(value)) {
      return CommandVerdict::reject(Ack::REASON_NON_FINITE, std::string(field) + " = " +
                                                                reason_number(value) +
                                                                " is not a finite number");
    }
  }
  return CommandVerdict::accept();
}

/// The executive's own state: the world's clock, the latch, the grippers.
CommandVerdict check_executive_state(const Cmd& c, const AdmissionState& state) {
  if (c.kind == Cmd::KIND_INJECT_FAULT) {  // against the world's clock
    const CommandVerdict window = check_fault_command(c, state.world_now_s);
    if (!window.accepted) return window;
  }
  if (state.latched != nullptr && moves_hardware(c.kind)) {
    return CommandVerdict::reject(
        Ack::REASON_LATCHED,
        kind_name(c.kind) + " refused: a stop is latched (" + *state.latched +
            "); accepted now: reset_latch (then a new motion), stop, ping, observe, reset_world");
  }
  if (needs_free_grippers(c.kind) && state.holding_mask != 0) {
    return CommandVerdict::reject(
        Ack::REASON_HOLDING_BEAM,
        kind_name(c.kind) + " refused: " + holders(state.holding_mask) +
            " a beam, which unequal crabs or turns would shear; release first, or move the team "
            "(crab, turn)");
  }
  return CommandVerdict::accept();
}

}  // namespace

CommandVerdict check_content(const Cmd& c) {
  const KindSpec* spec = find_kind(c.kind);
  if (spec == nullptr) return unknown_kind(c);
  if (CommandVerdict finite = check_finite(c); !finite.accepted) return finite;
  if (c.formation_law < Cmd::FORMATION_DEFAULT || c.formation_law > Cmd::FORMATION_STEERING) {
    return CommandVerdict::reject(
        Ack::REASON_OUT_OF_RANGE,
        "formation_law = " + std::to_string(static_cast<int>(c.formation_law)) +
            " is out of range; accepted: 0 (control.formation), 1 (paper), 2 (steering)");
  }
  if (const std::string field = unused_field_set(c); !field.empty()) {
    return CommandVerdict::reject(Ack::REASON_OUT_OF_RANGE,
                                  field + " is set, but a " + kind_name(c.kind) +
                                      " does not use it; accepted: 0, false or \"\" (unset)");
  }
  return spec->rules != nullptr ? spec->rules(c) : CommandVerdict::accept();
}

CommandVerdict SessionTracker::check(const Cmd& c, double wall_now_s) const {
  if (c.session_id == 0) {
    return CommandVerdict::reject(Ack::REASON_WRONG_SESSION,
                                  "session_id = 0 is reserved; accepted: any non-zero id");
  }
  if (c.seq <= 0) return nonpositive_seq(c);
  const bool owner_alive =
      owner_ != 0 && owner_last_seen_s_ >= 0.0 && wall_now_s - owner_last_seen_s_ < session_timeout_s_;
  if (owner_ != 0 && c.session_id != owner_) {
    if (owner_alive) {
      return CommandVerdict::reject(
          Ack::REASON_WRONG_SESSION,
          "session_id = " + std::to_string(c.session_id) + " is not the owner: session " +
              std::to_string(owner_) + " owns the executive and was seen " +
              reason_number(wall_now_s - owner_last_seen_s_) + " s ago (it may be taken over after " +
              reason_number(session_timeout_s_) + " s of silence)");
    }
    return CommandVerdict::accept();  // a new session takes over; its seq starts afresh
  }
  if (c.session_id == owner_) {
    if (c.seq == last_seq_) {
      return CommandVerdict::reject(Ack::REASON_DUPLICATE_SEQ,
                                    "seq = " + std::to_string(c.seq) +
                                        " duplicates the last accepted command of this session; "
                                        "accepted: > " + std::to_string(last_seq_));
    }
    if (c.seq < last_seq_) {
      return CommandVerdict::reject(Ack::REASON_STALE_SEQ,
                                    "seq = " + std::to_string(c.seq) +
                                        " is stale; accepted: > " + std::to_string(last_seq_));
    }
  }
  return CommandVerdict::accept();
}

void SessionTracker::record_accepted(const Cmd& c, double wall_now_s) {
  owner_ = c.session_id;
  last_seq_ = c.seq;
  owner_last_seen_s_ = wall_now_s;
}

void SessionTracker::heartbeat(int64_t session_id, double wall_now_s) {
  if (session_id != 0 && session_id == owner_) owner_last_seen_s_ = wall_now_s;
}

bool is_foreign_stop(const Cmd& c, const SessionTracker& sessions) {
  return c.kind == Cmd::KIND_STOP && c.session_id != 0 && c.session_id != sessions.owner();
}

CommandVerdict admit(const Cmd& c, const SessionTracker& sessions, bool busy, double wall_now_s) {
  CommandVerdict verdict = check_content(c);
  if (!verdict.accepted || c.kind == Cmd::KIND_PING || c.kind == Cmd::KIND_HELLO) return verdict;
  if (is_foreign_stop(c, sessions)) {  // anyone may stop the rovers
    return c.seq > 0 ? verdict : nonpositive_seq(c);
  }
  verdict = sessions.check(c, wall_now_s);
  if (!verdict.accepted) return verdict;
  if (busy && c.kind != Cmd::KIND_STOP) {
    return CommandVerdict::reject(Ack::REASON_BUSY,
                                  kind_name(c.kind) +
                                      " refused: a job is executing; accepted now: stop, ping");
  }
  return verdict;
}

CommandVerdict admit(const Cmd& c, const AdmissionState& state) {
  // An unauthenticated (open) STOP claims nothing, whatever session it names.
  const CommandVerdict verdict = state.authenticated
                                     ? admit(c, state.sessions, state.busy, state.wall_now_s)
                                     : check_content(c);
  return verdict.accepted ? check_executive_state(c, state) : verdict;
}

std::string holders(int holding_mask) {
  constexpr int kBothRovers = (1 << core::kRoverCount) - 1;
  std::string names;
  for (int r = 0; r < core::kRoverCount; ++r) {
    if ((holding_mask & (1 << r)) == 0) continue;
    names += (names.empty() ? "" : " and ") + std::string(core::rover_name(static_cast<core::RoverId>(r)));
  }
  return names + (holding_mask == kBothRovers ? " hold" : " holds");
}

}  // namespace rcc::executive
