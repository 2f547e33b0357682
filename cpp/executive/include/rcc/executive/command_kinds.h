// The command kinds of command_t, described once (the table is in command_kinds.cc). One row per
// kind gives:
//   - its name, as acks, results and the latch's reason print it ("drive", "reset_world");
//   - the fields it uses (CommandFields): every other field must be zero, false or empty;
//   - the motion it becomes (MotionKind::kNone: not a motion of the control loop);
//   - whether a latched stop refuses it (it moves hardware: REASON_LATCHED) and whether a held
//     beam refuses it (REASON_HOLDING_BEAM: unequal crabs or turns would shear it);
//   - who answers it: the I/O thread at once (PING, STOP, RESET_LATCH, HELLO) or the control thread as
//     a job, and with which handler (executive_node.h);
//   - its own admission rules, the ranges of its fields (command_rules.h), checked after the
//     rules every kind shares (command_check.h).
// A new kind is one row here and its handler (and its rules, when it has fields).
//
// Pure lookups over static data: no allocation except kind_name's string.
#pragma once

#include <cstdint>
#include <string>

#include "rcc/command_t.hpp"
#include "rcc/executive/command_verdict.h"
#include "rcc/executive/motion.h"

namespace rcc::executive {

/// The command_t fields a kind uses, in groups (one bit each).
enum CommandFields : uint32_t {
  kNoFields = 0,
  kRoverField = 1u << 0,      // rover ("" = both)
  kTeamDistance = 1u << 1,    // distance_m
  kTeamAngle = 1u << 2,       // angle_rad
  kSpeed = 1u << 3,           // speed_mps
  kOwnDistances = 1u << 4,    // srr_distance_m, srr2k_distance_m
  kOwnAngles = 1u << 5,       // srr_angle_rad, srr2k_angle_rad
  kArmTarget = 1u << 6,       // arm_reach_m, arm_height_m
  kLeaderField = 1u << 7,     // leader
  kMotionOptions = 1u << 8,   // velocity_control, leader_delay_s (> 0; <= 0 means the default), formation_law
  kObserveOptions = 1u << 9,  // observe_repeats, observe_images, observe_target
  kWorldReset = 1u << 10,     // world_seed, formation_error_x_m, formation_error_y_m, set_start
  kStartPose = 1u << 11,      // start_x_m, start_y_m, start_yaw_rad, start_grasped (with set_start)
  kFaultFields = 1u << 12,    // fault, fault_start_s, fault_duration_s, fault_magnitude
  kReliefOption = 1u << 13,   // relief
  kSessionNonce = 1u << 14,   // session_nonce_high, session_nonce_low
};

/// What a latched safety stop does to a kind.
enum class Latch : uint8_t { kAllowed, kRefused };
/// What a beam held by either gripper does to a kind.
enum class HeldBeam : uint8_t { kAllowed, kRefused };

/// Who answers a kind, and how (executive_node.h).
enum class Handler : uint8_t {
  // On the I/O thread, at once.
  kIoPing,        // the ack is the answer (no result, no session claimed)
  kIoStop,        // the running job stops; its result at once
  kIoResetLatch,  // the safety latch clears; its result at once
  kIoHello,       // the session's key (session_keys.h); the ack is the answer, as a ping's
  // Jobs of the control thread, one at a time; each has one result.
  kJobMotion,             // ControlLoop::run, for the kinds with a MotionKind
  kJobGripOrRelease,
  kJobObserve,
  kJobInjectFault,
  kJobSetRoles,
  kJobResetWorld,
  kJobCaptureReferences,
};

/// A kind's own admission rules (command_rules.h): accept, or why not.
using KindRules = CommandVerdict (*)(const rcc::command_t& command);

struct KindSpec {
  int8_t kind;          // command_t::KIND_*
  const char* name;
  uint32_t fields;      // CommandFields
  MotionKind motion;
  Latch latch;
  HeldBeam held_beam;
  Handler handler;
  KindRules rules;      // nullptr: no rules of its own

  bool uses(CommandFields group) const { return (fields & group) != 0; }
};

/// The row of `kind`; nullptr for a kind that is not one (its ack: REASON_UNKNOWN_KIND).
const KindSpec* find_kind(int8_t kind) noexcept;

/// How many kinds there are: they are 0 .. kind_count() - 1.
int kind_count() noexcept;

/// Name of a command kind for messages ("drive", "crab", ...; "unknown(42)").
std::string kind_name(int8_t kind);

/// The kinds that move the rovers, their arms or grippers: a latched safety stop refuses them.
bool moves_hardware(int8_t kind);

/// KIND_INDEPENDENT_CRAB and _TURN: refused while a gripper holds a beam (unequal crabs or turns
/// would shear it; REASON_HOLDING_BEAM).
bool needs_free_grippers(int8_t kind);

/// The kinds that take the motion options (velocity_control, leader_delay_s): those that move
/// hardware, and observe (an observation is a job too).
bool is_motion_kind(int8_t kind);

/// KIND_INDEPENDENT_DRIVE, _CRAB and _TURN: each rover moves its own distance (srr_distance_m,
/// srr2k_distance_m) or turns its own angle (srr_angle_rad, srr2k_angle_rad).
bool is_independent_kind(int8_t kind);

/// The first field `command`'s kind does not use that is not zero, false or empty; "" when none
/// (and for an unknown kind).
std::string unused_field_set(const rcc::command_t& command);

}  // namespace rcc::executive
