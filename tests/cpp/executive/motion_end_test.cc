// The end-of-motion judgement, case by case and in its order of precedence.
#include "rcc/executive/motion_end.h"

#include <string>

#include <gtest/gtest.h>

namespace rcc::executive {
namespace {

MotionEndInputs running(bool lockstepped) {
  MotionEndInputs in;
  in.lockstepped = lockstepped;
  in.now_s = 5.0;
  in.deadline_s = 10.0;
  in.liveness_timeout_s = 5.0;
  in.watchdog_timeout_s = 0.3;
  return in;
}

TEST(MotionEndTest, NothingHoldsAndTheMotionGoesOn) {
  for (const bool lockstepped : {true, false}) {
    const MotionEnd end = judge_motion_end(running(lockstepped));
    EXPECT_FALSE(end.ended);
    EXPECT_EQ(end.failure, MotionFailure::kNone);
    EXPECT_STREQ(end.reason, "");
  }
}

TEST(MotionEndTest, ShutdownFailsTheMotion) {
  MotionEndInputs in = running(true);
  in.shutdown = true;
  const MotionEnd end = judge_motion_end(in);
  EXPECT_TRUE(end.ended);
  EXPECT_EQ(end.status, MotionStatus::kFailed);
  EXPECT_EQ(end.failure, MotionFailure::kShutdown);
  EXPECT_STREQ(end.reason, "the executive is shutting down");
}

TEST(MotionEndTest, AStopCommandStopsIt) {
  MotionEndInputs in = running(false);
  in.stop_command = true;
  const MotionEnd end = judge_motion_end(in);
  EXPECT_TRUE(end.ended);
  EXPECT_EQ(end.status, MotionStatus::kStopped);
  EXPECT_EQ(end.failure, MotionFailure::kStopCommand);
  EXPECT_STREQ(end.reason, "stopped by a stop command");
}

TEST(MotionEndTest, FastASupervisorDeclaredDeadIsAWatchdogStop) {
  MotionEndInputs in = running(true);
  in.supervisor_dead = true;
  const MotionEnd end = judge_motion_end(in);
  EXPECT_TRUE(end.ended);
  EXPECT_EQ(end.failure, MotionFailure::kWatchdog);
  EXPECT_STREQ(end.reason,
               "supervisor declared dead: no heartbeat for 5.0 s of wall time while the world "
               "waited for it (--fast lockstep): motion stopped");
}

TEST(MotionEndTest, FastTheSimTimeWatchdogStopsIt) {
  MotionEndInputs in = running(true);
  in.lockstep_expired = true;
  const MotionEnd end = judge_motion_end(in);
  EXPECT_EQ(end.failure, MotionFailure::kWatchdog);
  EXPECT_STREQ(end.reason,
               "supervisor acknowledged nothing for more than 0.30 s of simulated time: motion stopped");
}

TEST(MotionEndTest, RealtimeASilentHeartbeatStopsIt) {
  MotionEndInputs in = running(false);
  in.heartbeat_silent = true;
  const MotionEnd end = judge_motion_end(in);
  EXPECT_EQ(end.status, MotionStatus::kFailed);
  EXPECT_EQ(end.failure, MotionFailure::kWatchdog);
  EXPECT_STREQ(end.reason, "supervisor heartbeat silent for more than 0.30 s: motion stopped");
}

TEST(MotionEndTest, EachWatchdogActsInItsOwnModeOnly) {
  MotionEndInputs fast = running(true);
  fast.heartbeat_silent = true;  // the wall-clock watchdog is not --fast's
  EXPECT_FALSE(judge_motion_end(fast).ended);
  MotionEndInputs realtime = running(false);
  realtime.supervisor_dead = true;
  realtime.lockstep_expired = true;
  EXPECT_FALSE(judge_motion_end(realtime).ended);
}

TEST(MotionEndTest, BothRoversDoneEndsItWithoutAFailure) {
  MotionEndInputs in = running(true);
  in.both_done = true;
  in.now_s = 20.0;  // past the deadline too: done comes first
  const MotionEnd end = judge_motion_end(in);
  EXPECT_TRUE(end.ended);
  EXPECT_EQ(end.status, MotionStatus::kDone);
  EXPECT_EQ(end.failure, MotionFailure::kNone);
  EXPECT_STREQ(end.reason, "");
}

TEST(MotionEndTest, PastTheDeadlineItTimesOut) {
  MotionEndInputs in = running(false);
  in.now_s = 10.0;
  EXPECT_FALSE(judge_motion_end(in).ended) << "at the deadline itself it goes on";
  in.now_s = 10.001;
  const MotionEnd end = judge_motion_end(in);
  EXPECT_EQ(end.failure, MotionFailure::kTimeout);
  EXPECT_STREQ(end.reason, "motion timed out");
}

TEST(MotionEndTest, TheFirstCauseInOrderWins) {
  MotionEndInputs in = running(true);
  in.shutdown = in.stop_command = in.supervisor_dead = in.lockstep_expired = in.both_done = true;
  in.now_s = 20.0;
  EXPECT_EQ(judge_motion_end(in).failure, MotionFailure::kShutdown);
  in.shutdown = false;
  EXPECT_EQ(judge_motion_end(in).failure, MotionFailure::kStopCommand);
  in.stop_command = false;
  EXPECT_NE(std::string(judge_motion_end(in).reason).find("declared dead"), std::string::npos);
  in.supervisor_dead = false;
  EXPECT_NE(std::string(judge_motion_end(in).reason).find("acknowledged nothing"), std::string::npos);
  in.lockstep_expired = false;
  EXPECT_EQ(judge_motion_end(in).failure, MotionFailure::kNone);
  in.both_done = false;
  EXPECT_EQ(judge_motion_end(in).failure, MotionFailure::kTimeout);
}

}  // namespace
}  // namespace rcc::executive
