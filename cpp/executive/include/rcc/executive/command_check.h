// Admission of commands: the executive's contract for bad input.
//
// Every command_t is checked before it has any effect. A command is rejected — and changes
// nothing, not even the session's sequence number — when
//   - its session is 0, or another session owns the executive and is still alive;
//   - its kind is unknown;
//   - any numeric field is NaN or ±Inf (all are checked, used by the kind or not);
//   - a field the kind uses is outside the accepted range below, or is too small to mean a
//     motion (a speed under kMinSpeedMps never ends; a distance under kMinDistanceM or a turn under
//     kMinAngleRad is not worth moving; 0 speed means the config default);
//   - a field the kind does not use is not zero, false or empty (a rover name on a drive is a
//     mistake, not something to ignore). The motion options velocity_control and leader_delay_s
//     (<= 0 where unused) may be set on any motion kind;
//   - a rover or leader name is not one of "srr", "srr2k" ("" = both, where allowed);
//   - its seq is not above the last accepted seq of its session (equal: duplicate, below: stale);
//   - a job is executing and the command is neither STOP nor PING (busy).
// PING is answered for any session and never claims the executive or consumes a sequence number.
// STOP from a session other than the owner (an operator's console, a second supervisor) is
// accepted too — anyone may stop the rovers — and likewise claims nothing.
//
// Pure logic over the generated message type; time is passed in (wall-clock seconds).
#pragma once

#include <cstdint>
#include <string>

#include "rcc/command_ack_t.hpp"
#include "rcc/command_t.hpp"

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

struct CommandVerdict {
  bool accepted = false;
  int16_t reason_code = rcc::command_ack_t::REASON_NONE;
  std::string reason;  // names the field, the value and what is accepted

  static CommandVerdict accept() { return {true, rcc::command_ack_t::REASON_NONE, ""}; }
  static CommandVerdict reject(int16_t code, std::string why) { return {false, code, std::move(why)}; }
};

/// True for the kinds that move the rovers or their arms.
bool is_motion_kind(int8_t kind);

/// KIND_INDEPENDENT_DRIVE, _CRAB and _TURN: each rover moves its own distance (srr_distance_m,
/// srr2k_distance_m) or turns its own angle (srr_angle_rad, srr2k_angle_rad).
bool is_independent_kind(int8_t kind);

/// KIND_INDEPENDENT_CRAB and _TURN: refused while a gripper holds a beam (unequal crabs or turns
/// would shear it; REASON_HOLDING_BEAM, executive_node.cc).
bool needs_free_grippers(int8_t kind);

/// The kinds a latched safety stop refuses: wheels, arms, grippers (not observe).
bool moves_hardware(int8_t kind);

/// Name of a command kind for messages ("drive", "crab", ...; "unknown(42)").
std::string kind_name(int8_t kind);

/// KIND_INJECT_FAULT's own rules (core::check_fault): the fault's name (REASON_UNKNOWN_FAULT),
/// its rover, a window starting at or after `world_now_s` (the world's clock), its magnitude's
/// range (REASON_OUT_OF_RANGE). check_content applies it with world_now_s = 0; the executive
/// again with the world's time.
CommandVerdict check_fault_command(const rcc::command_t& c, double world_now_s);

/// Checks the content of a command alone: kind, finiteness, ranges, names.
CommandVerdict check_content(const rcc::command_t& command);

/// Session ownership and sequence numbers (wall clock, seconds).
class SessionTracker {
 public:
  explicit SessionTracker(double session_timeout_s) : session_timeout_s_(session_timeout_s) {}

  /// Checks session and seq of a non-PING command without changing anything.
  CommandVerdict check(const rcc::command_t& command, double wall_now_s) const;

  /// Records an accepted command: its session owns the executive, its seq is the last one.
  void record_accepted(const rcc::command_t& command, double wall_now_s);

  /// A heartbeat from `session_id` keeps that session alive.
  void heartbeat(int64_t session_id, double wall_now_s);

  int64_t owner() const { return owner_; }
  int64_t last_seq() const { return last_seq_; }
  /// Wall time of the owner's last heartbeat or command; negative if none.
  double owner_last_seen_s() const { return owner_last_seen_s_; }

 private:
  double session_timeout_s_;
  int64_t owner_ = 0;
  int64_t last_seq_ = 0;
  double owner_last_seen_s_ = -1.0;
};

/// A STOP from a non-zero session that does not own the executive.
bool is_foreign_stop(const rcc::command_t& command, const SessionTracker& sessions);

/// The whole admission decision: content, then session and seq, then busy.
CommandVerdict admit(const rcc::command_t& command, const SessionTracker& sessions, bool busy,
                     double wall_now_s);

}  // namespace rcc::executive
