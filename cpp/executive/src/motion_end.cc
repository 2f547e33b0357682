// The end-of-motion judgement (see motion_end.h).
#include "rcc/executive/motion_end.h"

#include <cstdio>

namespace rcc::executive {
namespace {

MotionEnd failed(MotionStatus status, MotionFailure failure, const char* why) noexcept {
  MotionEnd end;
  end.ended = true;
  end.status = status;
  end.failure = failure;
  std::snprintf(end.reason, sizeof end.reason, "%s", why);
  return end;
}

MotionEnd supervisor_dead(double liveness_timeout_s) noexcept {
  char why[160];
  std::snprintf(why, sizeof why,
                "supervisor declared dead: no heartbeat for %.1f s of wall time while the world "
                "waited for it (--fast lockstep): motion stopped",
                liveness_timeout_s);
  return failed(MotionStatus::kFailed, MotionFailure::kWatchdog, why);
}

MotionEnd lockstep_expired(double watchdog_timeout_s) noexcept {
  char why[160];
  std::snprintf(why, sizeof why,
                "supervisor acknowledged nothing for more than %.2f s of simulated time: motion "
                "stopped", watchdog_timeout_s);
  return failed(MotionStatus::kFailed, MotionFailure::kWatchdog, why);
}

MotionEnd heartbeat_silent(double watchdog_timeout_s) noexcept {
  char why[128];
  std::snprintf(why, sizeof why, "supervisor heartbeat silent for more than %.2f s: motion stopped",
                watchdog_timeout_s);
  return failed(MotionStatus::kFailed, MotionFailure::kWatchdog, why);
}

}  // namespace

MotionEnd judge_motion_end(const MotionEndInputs& in) noexcept {
  if (in.shutdown) {
    return failed(MotionStatus::kFailed, MotionFailure::kShutdown, "the executive is shutting down");
  }
  if (in.stop_command) {
    return failed(MotionStatus::kStopped, MotionFailure::kStopCommand, "stopped by a stop command");
  }
  if (in.lockstepped && in.supervisor_dead) return supervisor_dead(in.liveness_timeout_s);
  if (in.lockstepped && in.lockstep_expired) return lockstep_expired(in.watchdog_timeout_s);
  if (!in.lockstepped && in.heartbeat_silent) return heartbeat_silent(in.watchdog_timeout_s);
  MotionEnd end;
  if (in.both_done) {
    end.ended = true;
  } else if (in.now_s > in.deadline_s) {
    return failed(MotionStatus::kFailed, MotionFailure::kTimeout, "motion timed out");
  }
  return end;
}

}  // namespace rcc::executive
