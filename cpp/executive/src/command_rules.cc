// Each command kind's own admission rules (see command_rules.h).
#include "rcc/executive/command_rules.h"

#include <algorithm>
#include <cmath>

#include "rcc/core/fault_schedule.h"

namespace rcc::executive {
namespace {

using Ack = rcc::command_ack_t;
using Cmd = rcc::command_t;
using L = CommandLimits;

bool known_rover(const std::string& name) { return name == "srr" || name == "srr2k"; }

/// An independent kind's two per-rover values: each within ±max, the larger at least min.
/// `unit` names them in the accepted ranges ("m", "rad"); `range` is the ±max range's text.
CommandVerdict own_pair(const char* srr_field, double srr, const char* srr2k_field, double srr2k,
                        double min, double max, const char* unit, const char* range) {
  if (std::max(std::abs(srr), std::abs(srr2k)) < min) {
    return out_of_range(srr_field, srr,
                        std::string("the larger of |") + srr_field + "|, |" + srr2k_field +
                            "| >= " + reason_number(min) + " " + unit);
  }
  if (std::abs(srr) > max) return out_of_range(srr_field, srr, range);
  if (std::abs(srr2k) > max) return out_of_range(srr2k_field, srr2k, range);
  return CommandVerdict::accept();
}

/// The speed and start delay of a kind that moves the chassis.
CommandVerdict motion_speed_rules(const Cmd& c) {
  if (c.speed_mps < 0.0 || c.speed_mps > L::kMaxSpeedMps ||
      (c.speed_mps != 0.0 && c.speed_mps < L::kMinSpeedMps)) {
    return out_of_range("speed_mps", c.speed_mps,
                        "0 (the config default) or [0.002, 0.5] m/s (slower never ends)");
  }
  if (c.leader_delay_s > L::kMaxLeaderDelayS) {
    return out_of_range("leader_delay_s", c.leader_delay_s, "<= 60 s (negative = config default)");
  }
  return CommandVerdict::accept();
}

}  // namespace

CommandVerdict team_distance_rules(const Cmd& c) {
  if (std::abs(c.distance_m) > L::kMaxDistanceM) {
    return out_of_range("distance_m", c.distance_m, "[-20, 20] m");
  }
  if (std::abs(c.distance_m) < L::kMinDistanceM) {
    return out_of_range("distance_m", c.distance_m,
                        "|distance_m| >= 0.001 m (less is not worth moving)");
  }
  return motion_speed_rules(c);
}

CommandVerdict team_angle_rules(const Cmd& c) {
  if (std::abs(c.angle_rad) > L::kMaxAngleRad) {
    return out_of_range("angle_rad", c.angle_rad, "[-pi, pi] rad");
  }
  if (std::abs(c.angle_rad) < L::kMinAngleRad) {
    return out_of_range("angle_rad", c.angle_rad, "|angle_rad| >= 0.001 rad (less is not worth turning)");
  }
  return motion_speed_rules(c);
}

CommandVerdict own_distance_rules(const Cmd& c) {
  const CommandVerdict own = own_pair("srr_distance_m", c.srr_distance_m, "srr2k_distance_m",
                                      c.srr2k_distance_m, L::kMinDistanceM, L::kMaxDistanceM, "m",
                                      "[-20, 20] m");
  return own.accepted ? motion_speed_rules(c) : own;
}

CommandVerdict own_angle_rules(const Cmd& c) {
  const CommandVerdict own = own_pair("srr_angle_rad", c.srr_angle_rad, "srr2k_angle_rad",
                                      c.srr2k_angle_rad, L::kMinAngleRad, L::kMaxAngleRad, "rad",
                                      "[-pi, pi] rad");
  return own.accepted ? motion_speed_rules(c) : own;
}

CommandVerdict arm_rules(const Cmd& c) {
  if (c.arm_reach_m < 0.0 || c.arm_reach_m > L::kMaxArmReachM) {
    return out_of_range("arm_reach_m", c.arm_reach_m, "[0, 1.5] m");
  }
  if (std::abs(c.arm_height_m) > L::kMaxArmHeightM) {
    return out_of_range("arm_height_m", c.arm_height_m, "[-1, 1] m");
  }
  return rover_rules(c);
}

CommandVerdict rover_rules(const Cmd& c) {
  if (!c.rover.empty() && !known_rover(c.rover)) {
    return CommandVerdict::reject(Ack::REASON_UNKNOWN_ROVER,
                                  "rover = \"" + c.rover +
                                      "\" is not a rover; accepted: \"srr\", \"srr2k\" or \"\" "
                                      "(both)");
  }
  return CommandVerdict::accept();
}

CommandVerdict observe_rules(const Cmd& c) {
  if (c.observe_repeats < 0 || c.observe_repeats > L::kMaxObserveRepeats) {
    return out_of_range("observe_repeats", c.observe_repeats, "[0, 100] (0 = config default)");
  }
  if (c.observe_images < Cmd::IMAGES_NONE || c.observe_images > Cmd::IMAGES_FULL) {
    return out_of_range("observe_images", c.observe_images, "0, 1 or 2 (command_t.IMAGES_*)");
  }
  if (c.observe_target < Cmd::TARGET_STRUCTURE || c.observe_target > Cmd::TARGET_STORAGE) {
    return out_of_range("observe_target", c.observe_target, "0 or 1 (command_t.TARGET_*)");
  }
  return rover_rules(c);
}

CommandVerdict reset_world_rules(const Cmd& c) {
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
  return CommandVerdict::accept();
}

CommandVerdict inject_fault_rules(const Cmd& c) { return check_fault_command(c, 0.0); }

CommandVerdict set_roles_rules(const Cmd& c) {
  if (!known_rover(c.leader)) {
    return CommandVerdict::reject(Ack::REASON_UNKNOWN_ROVER,
                                  "leader = \"" + c.leader +
                                      "\" is not a rover; accepted: \"srr\", \"srr2k\"");
  }
  return CommandVerdict::accept();
}

CommandVerdict hello_rules(const Cmd& c) {
  if (c.session_id == 0) {
    return CommandVerdict::reject(Ack::REASON_WRONG_SESSION,
                                  "hello of session_id = 0; accepted: a non-zero session id");
  }
  if (c.session_nonce_high == 0 && c.session_nonce_low == 0) {
    return CommandVerdict::reject(
        Ack::REASON_OUT_OF_RANGE,
        "hello with session_nonce_high and session_nonce_low both 0; accepted: 16 random bytes");
  }
  return CommandVerdict::accept();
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

}  // namespace rcc::executive
