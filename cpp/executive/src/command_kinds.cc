// The command kinds, described once (see command_kinds.h).
#include "rcc/executive/command_kinds.h"

#include <iterator>

#include "rcc/executive/command_rules.h"

namespace rcc::executive {
namespace {

using Cmd = rcc::command_t;

constexpr uint32_t kMoves = kSpeed | kMotionOptions;  // a chassis motion's speed and options

// One row per kind, in command_t's order of KIND_* values:
//   {kind, name, fields it uses, the motion it becomes,
//    latched stop, held beam, handler, its own rules}
constexpr KindSpec kKinds[] = {
    {Cmd::KIND_PING, "ping", kNoFields, MotionKind::kNone,
     Latch::kAllowed, HeldBeam::kAllowed, Handler::kIoPing, nullptr},
    {Cmd::KIND_DRIVE, "drive", kTeamDistance | kMoves, MotionKind::kDrive,
     Latch::kRefused, HeldBeam::kAllowed, Handler::kJobMotion, team_distance_rules},
    {Cmd::KIND_CRAB, "crab", kTeamDistance | kMoves, MotionKind::kCrab,
     Latch::kRefused, HeldBeam::kAllowed, Handler::kJobMotion, team_distance_rules},
    {Cmd::KIND_TURN, "turn", kTeamAngle | kMoves, MotionKind::kTurn,
     Latch::kRefused, HeldBeam::kAllowed, Handler::kJobMotion, team_angle_rules},
    {Cmd::KIND_INDEPENDENT_DRIVE, "independent_drive", kOwnDistances | kMoves | kReliefOption, MotionKind::kIndependentDrive,
     Latch::kRefused, HeldBeam::kAllowed, Handler::kJobMotion, own_distance_rules},
    {Cmd::KIND_ARM, "arm", kRoverField | kArmTarget | kMotionOptions, MotionKind::kArm,
     Latch::kRefused, HeldBeam::kAllowed, Handler::kJobMotion, arm_rules},
    {Cmd::KIND_GRIP, "grip", kRoverField | kMotionOptions, MotionKind::kNone,
     Latch::kRefused, HeldBeam::kAllowed, Handler::kJobGripOrRelease, rover_rules},
    {Cmd::KIND_RELEASE, "release", kRoverField | kMotionOptions, MotionKind::kNone,
     Latch::kRefused, HeldBeam::kAllowed, Handler::kJobGripOrRelease, rover_rules},
    {Cmd::KIND_OBSERVE, "observe", kRoverField | kObserveOptions | kMotionOptions, MotionKind::kNone,
     Latch::kAllowed, HeldBeam::kAllowed, Handler::kJobObserve, observe_rules},
    {Cmd::KIND_STOP, "stop", kNoFields, MotionKind::kNone,
     Latch::kAllowed, HeldBeam::kAllowed, Handler::kIoStop, nullptr},
    {Cmd::KIND_SET_ROLES, "set_roles", kLeaderField, MotionKind::kNone,
     Latch::kAllowed, HeldBeam::kAllowed, Handler::kJobSetRoles, set_roles_rules},
    {Cmd::KIND_RESET_WORLD, "reset_world", kWorldReset | kStartPose, MotionKind::kNone,
     Latch::kAllowed, HeldBeam::kAllowed, Handler::kJobResetWorld, reset_world_rules},
    {Cmd::KIND_CAPTURE_REFERENCES, "capture_references", kNoFields, MotionKind::kNone,
     Latch::kAllowed, HeldBeam::kAllowed, Handler::kJobCaptureReferences, nullptr},
    {Cmd::KIND_RESET_LATCH, "reset_latch", kNoFields, MotionKind::kNone,
     Latch::kAllowed, HeldBeam::kAllowed, Handler::kIoResetLatch, nullptr},
    {Cmd::KIND_INJECT_FAULT, "inject_fault", kRoverField | kFaultFields, MotionKind::kNone,
     Latch::kAllowed, HeldBeam::kAllowed, Handler::kJobInjectFault, inject_fault_rules},
    {Cmd::KIND_INDEPENDENT_CRAB, "independent_crab", kOwnDistances | kMoves, MotionKind::kIndependentCrab,
     Latch::kRefused, HeldBeam::kRefused, Handler::kJobMotion, own_distance_rules},
    {Cmd::KIND_INDEPENDENT_TURN, "independent_turn", kOwnAngles | kMoves, MotionKind::kIndependentTurn,
     Latch::kRefused, HeldBeam::kRefused, Handler::kJobMotion, own_angle_rules},
    {Cmd::KIND_HELLO, "hello", kSessionNonce, MotionKind::kNone,
     Latch::kAllowed, HeldBeam::kAllowed, Handler::kIoHello, hello_rules},
};

/// One field of command_t: its group, whether it is set, and its name.
struct FieldUse {
  CommandFields group;
  bool set;
  const char* name;
};

constexpr bool rows_in_kind_order() {
  for (std::size_t i = 0; i < std::size(kKinds); ++i) {
    if (kKinds[i].kind != static_cast<int8_t>(i)) return false;
  }
  return true;
}
static_assert(rows_in_kind_order(), "kKinds[k] must be the row of KIND_* value k");

}  // namespace

const KindSpec* find_kind(int8_t kind) noexcept {
  if (kind < 0 || static_cast<std::size_t>(kind) >= std::size(kKinds)) return nullptr;
  return &kKinds[static_cast<std::size_t>(kind)];
}

int kind_count() noexcept { return static_cast<int>(std::size(kKinds)); }

std::string kind_name(int8_t kind) {
  const KindSpec* spec = find_kind(kind);
  return spec != nullptr ? spec->name : "unknown(" + std::to_string(static_cast<int>(kind)) + ")";
}

bool moves_hardware(int8_t kind) {
  const KindSpec* spec = find_kind(kind);
  return spec != nullptr && spec->latch == Latch::kRefused;
}

bool needs_free_grippers(int8_t kind) {
  const KindSpec* spec = find_kind(kind);
  return spec != nullptr && spec->held_beam == HeldBeam::kRefused;
}

bool is_motion_kind(int8_t kind) {
  const KindSpec* spec = find_kind(kind);
  return spec != nullptr && spec->uses(kMotionOptions);
}

bool is_independent_kind(int8_t kind) {
  const KindSpec* spec = find_kind(kind);
  return spec != nullptr && (spec->uses(kOwnDistances) || spec->uses(kOwnAngles));
}

std::string unused_field_set(const Cmd& c) {
  const KindSpec* spec = find_kind(c.kind);
  if (spec == nullptr) return "";
  // In command_t's order; the start pose counts as used only with set_start.
  const FieldUse fields[] = {
      {kRoverField, !c.rover.empty(), "rover"},
      {kTeamDistance, c.distance_m != 0.0, "distance_m"},
      {kTeamAngle, c.angle_rad != 0.0, "angle_rad"},
      {kSpeed, c.speed_mps != 0.0, "speed_mps"},
      {kOwnDistances, c.srr_distance_m != 0.0, "srr_distance_m"},
      {kOwnDistances, c.srr2k_distance_m != 0.0, "srr2k_distance_m"},
      {kOwnAngles, c.srr_angle_rad != 0.0, "srr_angle_rad"},
      {kOwnAngles, c.srr2k_angle_rad != 0.0, "srr2k_angle_rad"},
      {kArmTarget, c.arm_reach_m != 0.0, "arm_reach_m"},
      {kArmTarget, c.arm_height_m != 0.0, "arm_height_m"},
      {kLeaderField, !c.leader.empty(), "leader"},
      {kMotionOptions, c.velocity_control != 0, "velocity_control"},
      {kMotionOptions, c.leader_delay_s > 0.0, "leader_delay_s"},
      {kMotionOptions, c.formation_law != 0, "formation_law"},
      {kObserveOptions, c.observe_repeats != 0, "observe_repeats"},
      {kObserveOptions, c.observe_images != 0, "observe_images"},
      {kObserveOptions, c.observe_target != 0, "observe_target"},
      {kWorldReset, c.world_seed != 0, "world_seed"},
      {kWorldReset, c.formation_error_x_m != 0.0, "formation_error_x_m"},
      {kWorldReset, c.formation_error_y_m != 0.0, "formation_error_y_m"},
      {kWorldReset, c.set_start != 0, "set_start"},
      {kStartPose, c.start_x_m != 0.0, "start_x_m"},
      {kStartPose, c.start_y_m != 0.0, "start_y_m"},
      {kStartPose, c.start_yaw_rad != 0.0, "start_yaw_rad"},
      {kStartPose, c.start_grasped != 0, "start_grasped"},
      {kFaultFields, !c.fault.empty(), "fault"},
      {kFaultFields, c.fault_start_s != 0.0, "fault_start_s"},
      {kFaultFields, c.fault_duration_s != 0.0, "fault_duration_s"},
      {kFaultFields, c.fault_magnitude != 0.0, "fault_magnitude"},
      {kReliefOption, c.relief != 0, "relief"},
      {kSessionNonce, c.session_nonce_high != 0, "session_nonce_high"},
      {kSessionNonce, c.session_nonce_low != 0, "session_nonce_low"},
  };
  for (const FieldUse& f : fields) {
    const bool used = spec->uses(f.group) && (f.group != kStartPose || c.set_start != 0);
    if (!used && f.set) return f.name;
  }
  return "";
}

}  // namespace rcc::executive
