// The end-of-motion judgement, made at every action tick of a running motion: the first cause
// that holds, in this order, ends it.
//
//   1. shutdown            failed   kShutdown      "the executive is shutting down"
//   2. a stop command      stopped  kStopCommand   "stopped by a stop command"
//   3. --fast, supervisor declared dead by the liveness timeout   failed kWatchdog
//   4. --fast, the sim-time watchdog expired (lockstep.h)         failed kWatchdog
//   5. --realtime, the supervisor's heartbeat silent past the watchdog   failed kWatchdog
//   6. both rovers done    ends, status unchanged (done, or the safety stop the caller records)
//   7. past the deadline   failed   kTimeout       "motion timed out"
//
// Nothing holds: the motion goes on. The watchdog reasons name the timeout (liveness_timeout_s
// with one decimal, watchdog_timeout_s with two). Pure: no clock, no I/O, no allocation.
#pragma once

#include "rcc/executive/motion.h"

namespace rcc::executive {

/// What the judgement reads, sampled once at the tick.
struct MotionEndInputs {
  bool shutdown = false;           // SIGINT/SIGTERM
  bool stop_command = false;       // a STOP was accepted
  bool lockstepped = false;        // --fast (no pacer): causes 3 and 4 apply, else cause 5
  bool supervisor_dead = false;    // --fast: the liveness timeout declared the supervisor dead
  bool lockstep_expired = false;   // --fast: Lockstep::expired()
  bool heartbeat_silent = false;   // --realtime: no supervisor heartbeat for watchdog_timeout_s
  bool both_done = false;          // both rovers have finished the motion
  double now_s = 0.0;              // simulated time of the tick
  double deadline_s = 0.0;         // the motion's timeout (control_loop.h)
  double liveness_timeout_s = 0.0; // for cause 3's reason
  double watchdog_timeout_s = 0.0; // for causes 4 and 5's reasons
};

/// The judgement: `ended` with, when it failed or was stopped, its status, failure and reason.
struct MotionEnd {
  bool ended = false;
  MotionStatus status = MotionStatus::kDone;
  MotionFailure failure = MotionFailure::kNone;  // kNone: ended because both rovers are done
  char reason[sizeof(MotionOutcome::reason)] = {};
};

MotionEnd judge_motion_end(const MotionEndInputs& in) noexcept;

}  // namespace rcc::executive
