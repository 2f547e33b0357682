// Each command kind's own admission rules: the accepted ranges of the fields it uses, checked in
// the order listed, after the rules every kind shares (command_check.h: a known kind, finite
// numbers, unused fields unset). The first rule broken rejects the command with
// REASON_OUT_OF_RANGE (REASON_UNKNOWN_ROVER, REASON_UNKNOWN_FAULT where named), its text naming
// the field, the value and what is accepted.
//
//   drive, crab             |distance_m| <= 20 m and >= 1 mm; then the motion's speed
//   turn                    |angle_rad| <= pi and >= 1 mrad; then the motion's speed
//   independent drive, crab each |srr/srr2k_distance_m| <= 20 m, the larger >= 1 mm; speed
//   independent turn        each |srr/srr2k_angle_rad| <= pi, the larger >= 1 mrad; speed
//     the motion's speed:   speed_mps 0 (the config default) or in [2 mm/s, 0.5 m/s] (slower
//                           never ends); leader_delay_s <= 60 s (negative: the default)
//   arm                     arm_reach_m in [0, 1.5] m, |arm_height_m| <= 1 m; then the rover
//   grip, release           the rover: "srr", "srr2k" or "" (both)
//   observe                 observe_repeats in [0, 100], observe_images IMAGES_*,
//                           observe_target TARGET_*; then the rover
//   reset_world             world_seed >= 0, |formation_error_x/y_m| <= 0.1 m; with set_start
//                           |start_x/y_m| <= 6 m (the sand pit), |start_yaw_rad| <= pi
//   inject_fault            check_fault_command with the world at time 0 (the executive checks
//                           the window again against the world's clock: command_check.h)
//   set_roles               leader "srr" or "srr2k"
//
// Pure functions over the generated message type.
#pragma once

#include "rcc/command_t.hpp"
#include "rcc/executive/command_verdict.h"

namespace rcc::executive {

/// Accepted ranges of command fields (SI units).
struct CommandLimits {
  static constexpr double kMaxDistanceM = 20.0;      // |distance_m|, |srr/srr2k_distance_m|
  static constexpr double kMaxAngleRad = 3.14159265358979323846;  // |angle_rad| <= pi
  static constexpr double kMaxSpeedMps = 0.5;        // speed_mps in [0, 0.5]; 0 = default
  static constexpr double kMinSpeedMps = 0.002;      // speed_mps 0 or >= 2 mm/s (10 m in < 1.4 h)
  static constexpr double kMinDistanceM = 0.001;     // |distance_m| >= 1 mm (drive, crab; the larger
                                                     // of an independent drive's two)
  static constexpr double kMinAngleRad = 0.001;      // |angle_rad| >= 1 mrad (0.06 deg)
  static constexpr double kMaxArmReachM = 1.5;       // arm_reach_m in [0, 1.5]
  static constexpr double kMaxArmHeightM = 1.0;      // |arm_height_m| <= 1.0
  static constexpr double kMaxLeaderDelayS = 60.0;   // leader_delay_s <= 60; negative = default
  static constexpr int kMaxObserveRepeats = 100;     // observe_repeats in [0, 100]; 0 = default
  static constexpr double kMaxFormationErrorM = 0.1; // reset_world: |formation_error_*_m| <= 0.1
  static constexpr double kMaxStartCoordinateM = 6.0; // reset_world: |start_x_m|, |start_y_m| <= 6
};

CommandVerdict team_distance_rules(const rcc::command_t& c);  // drive, crab
CommandVerdict team_angle_rules(const rcc::command_t& c);     // turn
CommandVerdict own_distance_rules(const rcc::command_t& c);   // independent drive, crab
CommandVerdict own_angle_rules(const rcc::command_t& c);      // independent turn
CommandVerdict arm_rules(const rcc::command_t& c);
CommandVerdict rover_rules(const rcc::command_t& c);          // grip, release
CommandVerdict observe_rules(const rcc::command_t& c);
CommandVerdict reset_world_rules(const rcc::command_t& c);
CommandVerdict inject_fault_rules(const rcc::command_t& c);
CommandVerdict set_roles_rules(const rcc::command_t& c);
CommandVerdict hello_rules(const rcc::command_t& c);  // a non-zero session and nonce

/// KIND_INJECT_FAULT's own rules (core::check_fault): the fault's name (REASON_UNKNOWN_FAULT),
/// its rover (REASON_UNKNOWN_ROVER), a window starting at or after `world_now_s` (the world's
/// clock), its magnitude's range (REASON_OUT_OF_RANGE).
CommandVerdict check_fault_command(const rcc::command_t& c, double world_now_s);

}  // namespace rcc::executive
