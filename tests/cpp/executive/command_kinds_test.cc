// The table of command kinds and what derives from it; the executive's own admission rules (the
// world's clock for faults, the safety latch, a held beam) with their exact texts.
#include "rcc/executive/command_check.h"

#include <string>

#include <gtest/gtest.h>

namespace rcc::executive {
namespace {

using Ack = rcc::command_ack_t;
using Cmd = rcc::command_t;

Cmd command_of_kind(int8_t kind, int64_t session = 7, int64_t seq = 1) {
  Cmd c{};
  c.kind = kind;
  c.session_id = session;
  c.seq = seq;
  c.leader_delay_s = -1.0;
  return c;
}

TEST(CommandKindsTest, EveryKindHasOneRowNamedAsTheAcksNameIt) {
  const char* names[] = {"ping", "drive", "crab", "turn", "independent_drive", "arm", "grip",
                         "release", "observe", "stop", "set_roles", "reset_world",
                         "capture_references", "reset_latch", "inject_fault", "independent_crab",
                         "independent_turn", "hello"};
  ASSERT_EQ(kind_count(), 18);
  for (int k = 0; k < kind_count(); ++k) {
    const KindSpec* spec = find_kind(static_cast<int8_t>(k));
    ASSERT_NE(spec, nullptr);
    EXPECT_EQ(spec->kind, k);
    EXPECT_EQ(kind_name(static_cast<int8_t>(k)), names[k]);
  }
  EXPECT_EQ(find_kind(18), nullptr);
  EXPECT_EQ(find_kind(-1), nullptr);
  EXPECT_EQ(kind_name(42), "unknown(42)");
  EXPECT_FALSE(moves_hardware(42));
}

TEST(CommandKindsTest, MotionsAreTheLoopsJobsAndTheIoThreadAnswersPingStopAndResetLatch) {
  for (int k = 0; k < kind_count(); ++k) {
    const KindSpec& spec = *find_kind(static_cast<int8_t>(k));
    EXPECT_EQ(spec.handler == Handler::kJobMotion, spec.motion != MotionKind::kNone) << spec.name;
  }
  EXPECT_EQ(find_kind(Cmd::KIND_PING)->handler, Handler::kIoPing);
  EXPECT_EQ(find_kind(Cmd::KIND_STOP)->handler, Handler::kIoStop);
  EXPECT_EQ(find_kind(Cmd::KIND_RESET_LATCH)->handler, Handler::kIoResetLatch);
  EXPECT_EQ(find_kind(Cmd::KIND_INDEPENDENT_CRAB)->motion, MotionKind::kIndependentCrab);
  EXPECT_EQ(find_kind(Cmd::KIND_ARM)->motion, MotionKind::kArm);
}

TEST(CommandKindsTest, WhatALatchAndAHeldBeamRefuse) {
  for (const int8_t kind : {Cmd::KIND_DRIVE, Cmd::KIND_CRAB, Cmd::KIND_TURN, Cmd::KIND_INDEPENDENT_DRIVE,
                            Cmd::KIND_INDEPENDENT_CRAB, Cmd::KIND_INDEPENDENT_TURN, Cmd::KIND_ARM,
                            Cmd::KIND_GRIP, Cmd::KIND_RELEASE}) {
    EXPECT_TRUE(moves_hardware(kind)) << kind_name(kind);
    EXPECT_TRUE(is_motion_kind(kind)) << kind_name(kind);
  }
  for (const int8_t kind : {Cmd::KIND_PING, Cmd::KIND_OBSERVE, Cmd::KIND_STOP, Cmd::KIND_SET_ROLES,
                            Cmd::KIND_RESET_WORLD, Cmd::KIND_CAPTURE_REFERENCES, Cmd::KIND_RESET_LATCH,
                            Cmd::KIND_INJECT_FAULT, Cmd::KIND_HELLO}) {
    EXPECT_FALSE(moves_hardware(kind)) << kind_name(kind);
  }
  EXPECT_TRUE(is_motion_kind(Cmd::KIND_OBSERVE)) << "an observation takes the motion options";
  for (int k = 0; k < kind_count(); ++k) {
    const auto kind = static_cast<int8_t>(k);
    EXPECT_EQ(needs_free_grippers(kind),
              kind == Cmd::KIND_INDEPENDENT_CRAB || kind == Cmd::KIND_INDEPENDENT_TURN)
        << kind_name(kind);
    EXPECT_EQ(is_independent_kind(kind), kind == Cmd::KIND_INDEPENDENT_DRIVE ||
                                             kind == Cmd::KIND_INDEPENDENT_CRAB ||
                                             kind == Cmd::KIND_INDEPENDENT_TURN)
        << kind_name(kind);
  }
}

TEST(CommandKindsTest, TheStartPoseIsUsedOnlyWithSetStart) {
  Cmd reset = command_of_kind(Cmd::KIND_RESET_WORLD);
  reset.start_x_m = 1.0;
  EXPECT_EQ(unused_field_set(reset), "start_x_m");
  reset.set_start = true;
  EXPECT_EQ(unused_field_set(reset), "");
  EXPECT_TRUE(check_content(reset).accepted) << check_content(reset).reason;
}

class AdmissionStateTest : public ::testing::Test {
 protected:
  AdmissionState state() const { return AdmissionState{sessions, false, 0.0, true, 0.0, nullptr, 0}; }
  SessionTracker sessions{2.0};
};

TEST_F(AdmissionStateTest, ALatchedStopRefusesWhatMovesHardwareAndNamesTheStop) {
  const std::string stop = "drive seq 3: srr tripped first: |T_Z| sustained";
  AdmissionState latched = state();
  latched.latched = &stop;
  Cmd grip = command_of_kind(Cmd::KIND_GRIP);
  const CommandVerdict verdict = admit(grip, latched);
  EXPECT_EQ(verdict.reason_code, Ack::REASON_LATCHED);
  EXPECT_EQ(verdict.reason, "grip refused: a stop is latched (" + stop +
                                "); accepted now: reset_latch (then a new motion), stop, ping, "
                                "observe, reset_world");
  EXPECT_TRUE(admit(command_of_kind(Cmd::KIND_OBSERVE), latched).accepted);
  EXPECT_TRUE(admit(command_of_kind(Cmd::KIND_RESET_LATCH), latched).accepted);
  EXPECT_TRUE(admit(grip, state()).accepted) << "nothing latched";
}

TEST_F(AdmissionStateTest, AHeldBeamRefusesIndependentCrabsAndTurns) {
  Cmd crab = command_of_kind(Cmd::KIND_INDEPENDENT_CRAB);
  crab.srr_distance_m = 0.01;
  AdmissionState holding = state();
  holding.holding_mask = 2;  // SRR2K
  CommandVerdict verdict = admit(crab, holding);
  EXPECT_EQ(verdict.reason_code, Ack::REASON_HOLDING_BEAM);
  EXPECT_EQ(verdict.reason,
            "independent_crab refused: srr2k holds a beam, which unequal crabs or turns would shear; "
            "release first, or move the team (crab, turn)");
  holding.holding_mask = 3;
  EXPECT_NE(admit(crab, holding).reason.find("srr and srr2k hold a beam"), std::string::npos);
  Cmd drive = command_of_kind(Cmd::KIND_INDEPENDENT_DRIVE);
  drive.srr_distance_m = 0.01;
  EXPECT_TRUE(admit(drive, holding).accepted) << "an independent drive may carry the beam";
  EXPECT_EQ(holders(1), "srr holds");
}

TEST_F(AdmissionStateTest, AFaultWindowMustNotStartBeforeTheWorldsClock) {
  Cmd fault = command_of_kind(Cmd::KIND_INJECT_FAULT);
  fault.fault = "ft_nan";
  fault.rover = "srr";
  fault.fault_start_s = 2.0;
  fault.fault_duration_s = 0.1;
  AdmissionState later = state();
  later.world_now_s = 3.0;
  EXPECT_TRUE(admit(fault, state()).accepted) << admit(fault, state()).reason;
  EXPECT_EQ(admit(fault, later).reason_code, Ack::REASON_OUT_OF_RANGE);
}

TEST_F(AdmissionStateTest, AnOpenStopIsCheckedForItsContentOnly) {
  AdmissionState open = state();
  open.authenticated = false;
  open.busy = true;
  EXPECT_TRUE(admit(command_of_kind(Cmd::KIND_STOP, 0, 0), open).accepted) << "no session, no seq needed";
  EXPECT_EQ(admit(command_of_kind(Cmd::KIND_STOP, 0, 0), state()).reason_code, Ack::REASON_WRONG_SESSION);
}

}  // namespace
}  // namespace rcc::executive
