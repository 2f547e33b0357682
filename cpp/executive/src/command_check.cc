// Admission of commands (see command_check.h).
#include "rcc/executive/command_check.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "rcc/core/fault_schedule.h"

namespace rcc::executive {
namespace {

using Ack = rcc::command_ack_t;
using Cmd = rcc::command_t;

std::string number(double value) {
  if (std::isnan(value)) return "nan";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  std::ostringstream out;
  out.precision(10);
  out << value;
  return out.str();
}

bool known_rover(const std::string& name) { return name == "srr" || name == "srr2k"; }

/// The independent kinds that take each rover's own distance (srr/srr2k_distance_m).
bool takes_own_distances(int8_t kind) {
  return kind == Cmd::KIND_INDEPENDENT_DRIVE || kind == Cmd::KIND_INDEPENDENT_CRAB;
}

CommandVerdict out_of_range(const char* field, double value, const std::string& accepted) {
  return CommandVerdict::reject(Ack::REASON_OUT_OF_RANGE, std::string(field) + " = " +
                                                              number(value) +
                                                              " is out of range; accepted: " +
                                                              accepted);
}

/// An independent kind's two per-rover values: each within ±max, the larger at least min.
/// `unit` names them in the accepted ranges ("m", "rad"); `range` is the ±max range's text.
CommandVerdict own_pair(const char* srr_field, double srr, const char* srr2k_field, double srr2k,
                        double min, double max, const char* unit, const char* range) {
  if (std::max(std::abs(srr), std::abs(srr2k)) < min) {
    return out_of_range(srr_field, srr,
                        std::string("the larger of |") + srr_field + "|, |" + srr2k_field +
                            "| >= " + number(min) + " " + unit);
  }
  if (std::abs(srr) > max) return out_of_range(srr_field, srr, range);
  if (std::abs(srr2k) > max) return out_of_range(srr2k_field, srr2k, range);
  return CommandVerdict::accept();
}

CommandVerdict nonpositive_seq(const Cmd& c) {
  return CommandVerdict::reject(Ack::REASON_OUT_OF_RANGE,
                                "seq = " + std::to_string(c.seq) + " is out of range; accepted: > 0");
}

/// The first field `kind` does not use that is not zero/false/empty; "" when none.
std::string unused_field_set(const Cmd& c) {
  const auto k = c.kind;
  const bool drive_crab = k == Cmd::KIND_DRIVE || k == Cmd::KIND_CRAB;
  const bool own = is_independent_kind(k);
  const bool moves = drive_crab || k == Cmd::KIND_TURN || own;
  const bool fault = k == Cmd::KIND_INJECT_FAULT;
  const bool per_rover = k == Cmd::KIND_ARM || k == Cmd::KIND_GRIP || k == Cmd::KIND_RELEASE ||
                         k == Cmd::KIND_OBSERVE || fault;
  const bool reset = k == Cmd::KIND_RESET_WORLD;
  const struct {
    bool used;
    bool set;
    const char* text;
  } fields[] = {
      {per_rover, !c.rover.empty(), "rover"},
      {drive_crab, c.distance_m != 0.0, "distance_m"},
      {k == Cmd::KIND_TURN, c.angle_rad != 0.0, "angle_rad"},
      {moves, c.speed_mps != 0.0, "speed_mps"},
      {takes_own_distances(k), c.srr_distance_m != 0.0, "srr_distance_m"},
      {takes_own_distances(k), c.srr2k_distance_m != 0.0, "srr2k_distance_m"},
      {k == Cmd::KIND_INDEPENDENT_TURN, c.srr_angle_rad != 0.0, "srr_angle_rad"},
      {k == Cmd::KIND_INDEPENDENT_TURN, c.srr2k_angle_rad != 0.0, "srr2k_angle_rad"},
      {k == Cmd::KIND_ARM, c.arm_reach_m != 0.0, "arm_reach_m"},
      {k == Cmd::KIND_ARM, c.arm_height_m != 0.0, "arm_height_m"},
      {k == Cmd::KIND_SET_ROLES, !c.leader.empty(), "leader"},
      {is_motion_kind(k), c.velocity_control != 0, "velocity_control"},
      {is_motion_kind(k), c.leader_delay_s > 0.0, "leader_delay_s"},
      {k == Cmd::KIND_OBSERVE, c.observe_repeats != 0, "observe_repeats"},
      {k == Cmd::KIND_OBSERVE, c.observe_images != 0, "observe_images"},
      {k == Cmd::KIND_OBSERVE, c.observe_target != 0, "observe_target"},
      {reset, c.world_seed != 0, "world_seed"},
      {reset, c.formation_error_x_m != 0.0, "formation_error_x_m"},
      {reset, c.formation_error_y_m != 0.0, "formation_error_y_m"},
      {reset, c.set_start != 0, "set_start"},
      {reset && c.set_start != 0, c.start_x_m != 0.0, "start_x_m"},
      {reset && c.set_start != 0, c.start_y_m != 0.0, "start_y_m"},
      {reset && c.set_start != 0, c.start_yaw_rad != 0.0, "start_yaw_rad"},
      {reset && c.set_start != 0, c.start_grasped != 0, "start_grasped"},
      {fault, !c.fault.empty(), "fault"},
      {fault, c.fault_start_s != 0.0, "fault_start_s"},
      {fault, c.fault_duration_s != 0.0, "fault_duration_s"},
      {fault, c.fault_magnitude != 0.0, "fault_magnitude"},
  };
  for (const auto& f : fields) {
    if (!f.used && f.set) return f.text;
  }
  return "";
}

}  // namespace

bool moves_hardware(int8_t kind) {
  switch (kind) {
    case Cmd::KIND_DRIVE:
    case Cmd::KIND_CRAB:
    case Cmd::KIND_TURN:
    case Cmd::KIND_INDEPENDENT_DRIVE:
    case Cmd::KIND_INDEPENDENT_CRAB:
    case Cmd::KIND_INDEPENDENT_TURN:
    case Cmd::KIND_ARM:
    case Cmd::KIND_GRIP:
    case Cmd::KIND_RELEASE:
      return true;
    default:
      return false;
  }
}

bool needs_free_grippers(int8_t kind) {
  return kind == Cmd::KIND_INDEPENDENT_CRAB || kind == Cmd::KIND_INDEPENDENT_TURN;
}

bool is_independent_kind(int8_t kind) {
  return takes_own_distances(kind) || kind == Cmd::KIND_INDEPENDENT_TURN;
}

bool is_motion_kind(int8_t kind) {
  return moves_hardware(kind) || kind == Cmd::KIND_OBSERVE;  // an observation is a job too
}

std::string kind_name(int8_t kind) {
  switch (kind) {
    case Cmd::KIND_PING: return "ping";
    case Cmd::KIND_DRIVE: return "drive";
    case Cmd::KIND_CRAB: return "crab";
    case Cmd::KIND_TURN: return "turn";
    case Cmd::KIND_INDEPENDENT_DRIVE: return "independent_drive";
    case Cmd::KIND_INDEPENDENT_CRAB: return "independent_crab";
    case Cmd::KIND_INDEPENDENT_TURN: return "independent_turn";
    case Cmd::KIND_ARM: return "arm";
    case Cmd::KIND_GRIP: return "grip";
    case Cmd::KIND_RELEASE: return "release";
    case Cmd::KIND_OBSERVE: return "observe";
    case Cmd::KIND_STOP: return "stop";
    case Cmd::KIND_SET_ROLES: return "set_roles";
    case Cmd::KIND_RESET_WORLD: return "reset_world";
    case Cmd::KIND_CAPTURE_REFERENCES: return "capture_references";
    case Cmd::KIND_RESET_LATCH: return "reset_latch";
    case Cmd::KIND_INJECT_FAULT: return "inject_fault";
    default: return "unknown(" + std::to_string(static_cast<int>(kind)) + ")";
  }
}

CommandVerdict check_fault_command(const Cmd& c, double world_now_s) {
  if (core::find_fault(c.fault) == nullptr) {
    return CommandVerdict::reject(Ack::REASON_UNKNOWN_FAULT,
                                  "fault = \"" + c.fault.substr(0, 64) +
                                      "\" is not a fault; accepted: " + core::fault_names());
  }
  const std::string why = core::check_fault(c.fault, c.rover, c.fault_start_s, c.fault_duration_s,
                                            c.fault_magnitude, world_now_s, nullptr);
  if (!why.empty()) {
    const bool bad_rover = core::find_fault(c.fault)->per_rover && !known_rover(c.rover);
    return CommandVerdict::reject(bad_rover ? Ack::REASON_UNKNOWN_ROVER : Ack::REASON_OUT_OF_RANGE, why);
  }
  return CommandVerdict::accept();
}

CommandVerdict check_content(const Cmd& c) {
  if (c.kind < Cmd::KIND_PING || c.kind > Cmd::KIND_INDEPENDENT_TURN) {
    return CommandVerdict::reject(Ack::REASON_UNKNOWN_KIND,
                                  "kind = " + std::to_string(static_cast<int>(c.kind)) +
                                      " is not a known command kind; accepted: 0..16 "
                                      "(command_t.KIND_*)");
  }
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
                                                                number(value) +
                                                                " is not a finite number");
    }
  }
  if (const std::string field = unused_field_set(c); !field.empty()) {
    return CommandVerdict::reject(Ack::REASON_OUT_OF_RANGE,
                                  field + " is set, but a " + kind_name(c.kind) +
                                      " does not use it; accepted: 0, false or \"\" (unset)");
  }
  using L = CommandLimits;
  const bool moves = c.kind == Cmd::KIND_DRIVE || c.kind == Cmd::KIND_CRAB ||
                     c.kind == Cmd::KIND_TURN || is_independent_kind(c.kind);
  if ((c.kind == Cmd::KIND_DRIVE || c.kind == Cmd::KIND_CRAB) &&
      std::abs(c.distance_m) > L::kMaxDistanceM) {
    return out_of_range("distance_m", c.distance_m, "[-20, 20] m");
  }
  if ((c.kind == Cmd::KIND_DRIVE || c.kind == Cmd::KIND_CRAB) &&
      std::abs(c.distance_m) < L::kMinDistanceM) {
    return out_of_range("distance_m", c.distance_m,
                        "|distance_m| >= 0.001 m (less is not worth moving)");
  }
  if (c.kind == Cmd::KIND_TURN && std::abs(c.angle_rad) > L::kMaxAngleRad) {
    return out_of_range("angle_rad", c.angle_rad, "[-pi, pi] rad");
  }
  if (c.kind == Cmd::KIND_TURN && std::abs(c.angle_rad) < L::kMinAngleRad) {
    return out_of_range("angle_rad", c.angle_rad, "|angle_rad| >= 0.001 rad (less is not worth turning)");
  }
  if (takes_own_distances(c.kind)) {
    const CommandVerdict own = own_pair("srr_distance_m", c.srr_distance_m, "srr2k_distance_m",
                                        c.srr2k_distance_m, L::kMinDistanceM, L::kMaxDistanceM, "m",
                                        "[-20, 20] m");
    if (!own.accepted) return own;
  }
  if (c.kind == Cmd::KIND_INDEPENDENT_TURN) {
    const CommandVerdict own = own_pair("srr_angle_rad", c.srr_angle_rad, "srr2k_angle_rad",
                                        c.srr2k_angle_rad, L::kMinAngleRad, L::kMaxAngleRad, "rad",
                                        "[-pi, pi] rad");
    if (!own.accepted) return own;
  }
  if (moves) {
    if (c.speed_mps < 0.0 || c.speed_mps > L::kMaxSpeedMps ||
        (c.speed_mps != 0.0 && c.speed_mps < L::kMinSpeedMps)) {
      return out_of_range("speed_mps", c.speed_mps,
                          "0 (the config default) or [0.002, 0.5] m/s (slower never ends)");
    }
    if (c.leader_delay_s > L::kMaxLeaderDelayS) {
      return out_of_range("leader_delay_s", c.leader_delay_s,
                          "<= 60 s (negative = config default)");
    }
  }
  if (c.kind == Cmd::KIND_ARM) {
    if (c.arm_reach_m < 0.0 || c.arm_reach_m > L::kMaxArmReachM) {
      return out_of_range("arm_reach_m", c.arm_reach_m, "[0, 1.5] m");
    }
    if (std::abs(c.arm_height_m) > L::kMaxArmHeightM) {
      return out_of_range("arm_height_m", c.arm_height_m, "[-1, 1] m");
    }
  }
  if (c.kind == Cmd::KIND_OBSERVE &&
      (c.observe_repeats < 0 || c.observe_repeats > L::kMaxObserveRepeats)) {
    return out_of_range("observe_repeats", c.observe_repeats, "[0, 100] (0 = config default)");
  }
  if (c.kind == Cmd::KIND_OBSERVE &&
      (c.observe_images < Cmd::IMAGES_NONE || c.observe_images > Cmd::IMAGES_FULL)) {
    return out_of_range("observe_images", c.observe_images, "0, 1 or 2 (command_t.IMAGES_*)");
  }
  if (c.kind == Cmd::KIND_OBSERVE &&
      (c.observe_target < Cmd::TARGET_STRUCTURE || c.observe_target > Cmd::TARGET_STORAGE)) {
    return out_of_range("observe_target", c.observe_target, "0 or 1 (command_t.TARGET_*)");
  }
  if (c.kind == Cmd::KIND_RESET_WORLD) {
    if (c.world_seed < 0) return out_of_range("world_seed", c.world_seed, ">= 0");
    if (std::abs(c.formation_error_x_m) > L::kMaxFormationErrorM) {
      return out_of_range("formation_error_x_m", c.formation_error_x_m, "[-0.1, 0.1] m");
    }
    if (std::abs(c.formation_error_y_m) > L::kMaxFormationErrorM) {
      return out_of_range("formation_error_y_m", c.formation_error_y_m, "[-0.1, 0.1] m");
    }
    if (c.set_start && std::abs(c.start_x_m) > L::kMaxStartCoordinateM) {
      return out_of_range("start_x_m", c.start_x_m, "[-6, 6] m (inside the sand pit)");
    }
    if (c.set_start && std::abs(c.start_y_m) > L::kMaxStartCoordinateM) {
      return out_of_range("start_y_m", c.start_y_m, "[-6, 6] m (inside the sand pit)");
    }
    if (c.set_start && std::abs(c.start_yaw_rad) > L::kMaxAngleRad) {
      return out_of_range("start_yaw_rad", c.start_yaw_rad, "[-pi, pi] rad");
    }
  }
  if (c.kind == Cmd::KIND_INJECT_FAULT) return check_fault_command(c, 0.0);
  const bool per_rover = c.kind == Cmd::KIND_ARM || c.kind == Cmd::KIND_GRIP ||
                         c.kind == Cmd::KIND_RELEASE || c.kind == Cmd::KIND_OBSERVE;
  if (per_rover && !c.rover.empty() && !known_rover(c.rover)) {
    return CommandVerdict::reject(Ack::REASON_UNKNOWN_ROVER,
                                  "rover = \"" + c.rover +
                                      "\" is not a rover; accepted: \"srr\", \"srr2k\" or \"\" "
                                      "(both)");
  }
  if (c.kind == Cmd::KIND_SET_ROLES && !known_rover(c.leader)) {
    return CommandVerdict::reject(Ack::REASON_UNKNOWN_ROVER,
                                  "leader = \"" + c.leader +
                                      "\" is not a rover; accepted: \"srr\", \"srr2k\"");
  }
  return CommandVerdict::accept();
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
              number(wall_now_s - owner_last_seen_s_) + " s ago (it may be taken over after " +
              number(session_timeout_s_) + " s of silence)");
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
  if (!verdict.accepted || c.kind == Cmd::KIND_PING) return verdict;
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

}  // namespace rcc::executive
