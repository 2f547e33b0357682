// Admission of commands: the executive's contract for bad input, in one place.
//
// Every command_t is checked before it has any effect. A command is rejected — and changes
// nothing, not even the session's sequence number — when, in this order,
//   - its kind is unknown (command_kinds.h);
//   - any numeric field is NaN or ±Inf (all are checked, used by the kind or not);
//   - a field the kind does not use is not zero, false or empty (a rover name on a drive is a
//     mistake, not something to ignore). The motion options velocity_control and leader_delay_s
//     (<= 0 where unused) may be set on any motion kind;
//   - a field the kind uses breaks the kind's own rules (command_rules.h: ranges, too small to
//     mean a motion, a rover or leader name that is not "srr" or "srr2k");
//   - its session is 0, or another session owns the executive and is still alive;
//   - its seq is not above the last accepted seq of its session (equal: duplicate, below: stale);
//   - a job is executing and the command is neither STOP nor PING (busy);
// and then, on the executive (admit with an AdmissionState):
//   - an inject_fault whose window starts before the world's clock;
//   - a kind that moves hardware while a safety or watchdog stop is latched (REASON_LATCHED,
//     naming the stop);
//   - an independent crab or turn while a gripper holds a beam (REASON_HOLDING_BEAM).
// PING and HELLO are answered for any session and never claim the executive or consume a
// sequence number.
// STOP from a session other than the owner (an operator's console, a second supervisor) is
// accepted too — anyone may stop the rovers — and likewise claims nothing; an unauthenticated
// STOP (executive.open_stop) is checked for its content only.
//
// Pure logic over the generated message type; time is passed in (wall-clock seconds).
#pragma once

#include <cstdint>
#include <string>

#include "rcc/command_ack_t.hpp"
#include "rcc/command_t.hpp"
#include "rcc/executive/command_kinds.h"
#include "rcc/executive/command_rules.h"
#include "rcc/executive/command_verdict.h"

namespace rcc::executive {

/// Checks the content of a command alone: kind, finiteness, unused fields, the kind's rules.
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

/// Content, then session and seq, then busy.
CommandVerdict admit(const rcc::command_t& command, const SessionTracker& sessions, bool busy,
                     double wall_now_s);

/// What the executive's I/O thread knows when it admits a command.
struct AdmissionState {
  const SessionTracker& sessions;
  bool busy = false;                   // a job is executing
  double wall_now_s = 0.0;             // steady clock
  bool authenticated = true;           // false only for an open STOP (executive.open_stop)
  double world_now_s = 0.0;            // the world's clock (inject_fault windows)
  const std::string* latched = nullptr;  // the latched stop's reason; nullptr: nothing latched
  int holding_mask = 0;                // grippers holding a beam (bit 1 << RoverId)
};

/// The whole admission decision of the executive (see the contract above).
CommandVerdict admit(const rcc::command_t& command, const AdmissionState& state);

/// "srr holds", "srr2k holds", "srr and srr2k hold" for a holding mask that is not 0.
std::string holders(int holding_mask);

}  // namespace rcc::executive
