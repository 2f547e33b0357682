// Command admission: content checks, busy, session ownership and sequence numbers.
#include "rcc/executive/command_check.h"

#include <cmath>
#include <limits>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace rcc::executive {
namespace {

using Ack = rcc::command_ack_t;
using Cmd = rcc::command_t;

Cmd make(int8_t kind, int64_t session = 7, int64_t seq = 1) {
  Cmd c{};
  c.kind = kind;
  c.session_id = session;
  c.seq = seq;
  c.leader_delay_s = -1.0;
  if (kind == Cmd::KIND_SET_ROLES) c.leader = "srr";
  if (kind == Cmd::KIND_DRIVE || kind == Cmd::KIND_CRAB) c.distance_m = 0.1;
  return c;
}

class CommandCheckTest : public ::testing::Test {
 protected:
  void SetUp() override { dut = SessionTracker(2.0); }
  SessionTracker dut{2.0};
};

TEST_F(CommandCheckTest, EveryNumericFieldMustBeFinite) {
  const double bad[] = {std::nan(""), std::numeric_limits<double>::infinity(),
                        -std::numeric_limits<double>::infinity()};
  double Cmd::*fields[] = {&Cmd::distance_m,       &Cmd::angle_rad,     &Cmd::speed_mps,
                           &Cmd::srr_distance_m,   &Cmd::srr2k_distance_m, &Cmd::arm_reach_m,
                           &Cmd::arm_height_m,     &Cmd::leader_delay_s,   &Cmd::srr_angle_rad,
                           &Cmd::srr2k_angle_rad};
  for (double Cmd::*field : fields) {
    for (double value : bad) {
      Cmd c = make(Cmd::KIND_STOP);  // even a kind that does not use the field
      c.*field = value;
      const CommandVerdict verdict = check_content(c);
      EXPECT_FALSE(verdict.accepted);
      EXPECT_EQ(verdict.reason_code, Ack::REASON_NON_FINITE) << verdict.reason;
    }
  }
}

TEST_F(CommandCheckTest, RangesNameTheFieldValueAndAcceptedRange) {
  Cmd c = make(Cmd::KIND_DRIVE);
  c.distance_m = 20.5;
  CommandVerdict verdict = check_content(c);
  EXPECT_EQ(verdict.reason_code, Ack::REASON_OUT_OF_RANGE);
  EXPECT_THAT(verdict.reason, ::testing::MatchesRegex("distance_m = 20.5 is out of range; accepted: \\[-20, 20\\] m"));
  c.distance_m = -20.0;  // the bound itself is accepted
  EXPECT_TRUE(check_content(c).accepted);
}

TEST_F(CommandCheckTest, UnknownKindsAndRoversAreRejected) {
  EXPECT_EQ(check_content(make(Cmd::KIND_HELLO + 1)).reason_code, Ack::REASON_UNKNOWN_KIND);
  EXPECT_TRUE(check_content(make(Cmd::KIND_RESET_LATCH)).accepted);
  EXPECT_EQ(check_content(make(-1)).reason_code, Ack::REASON_UNKNOWN_KIND);
  Cmd grip = make(Cmd::KIND_GRIP);
  grip.rover = "SRR";  // names are case-sensitive
  EXPECT_EQ(check_content(grip).reason_code, Ack::REASON_UNKNOWN_ROVER);
  grip.rover = "";
  EXPECT_TRUE(check_content(grip).accepted) << "empty rover means both";
  Cmd roles = make(Cmd::KIND_SET_ROLES);
  roles.leader = "";
  EXPECT_EQ(check_content(roles).reason_code, Ack::REASON_UNKNOWN_ROVER);
}

TEST_F(CommandCheckTest, FaultCommandsNameWhatIsWrong) {
  Cmd fault = make(Cmd::KIND_INJECT_FAULT);
  EXPECT_EQ(check_content(fault).reason_code, Ack::REASON_UNKNOWN_FAULT);  // no name
  fault.fault = "ft_spike_force_y";
  fault.rover = "srr2k";
  fault.fault_start_s = 2.0;
  fault.fault_duration_s = 0.1;
  fault.fault_magnitude = 80.0;
  EXPECT_TRUE(check_content(fault).accepted) << check_content(fault).reason;
  EXPECT_EQ(check_fault_command(fault, 3.0).reason_code, Ack::REASON_OUT_OF_RANGE);  // window in the past
  fault.rover = "both";
  EXPECT_EQ(check_content(fault).reason_code, Ack::REASON_UNKNOWN_ROVER);
  fault.rover = "srr2k";
  fault.fault_magnitude = 1.0e4;
  EXPECT_EQ(check_content(fault).reason_code, Ack::REASON_OUT_OF_RANGE);
  fault.fault_magnitude = std::numeric_limits<double>::infinity();
  EXPECT_EQ(check_content(fault).reason_code, Ack::REASON_NON_FINITE);
  fault.fault_magnitude = 80.0;
  fault.speed_mps = 0.1;  // a field a fault does not use
  EXPECT_EQ(check_content(fault).reason_code, Ack::REASON_OUT_OF_RANGE);
  Cmd drive = make(Cmd::KIND_DRIVE);
  drive.distance_m = 0.1;
  drive.fault = "ft_nan";  // and a fault field on a drive
  EXPECT_NE(check_content(drive).reason.find("fault is set"), std::string::npos);
}

TEST_F(CommandCheckTest, SequenceMustIncreaseWithinASession) {
  const Cmd first = make(Cmd::KIND_STOP, 7, 10);
  ASSERT_TRUE(admit(first, dut, false, 0.0).accepted);
  dut.record_accepted(first, 0.0);
  EXPECT_EQ(admit(make(Cmd::KIND_STOP, 7, 10), dut, false, 0.1).reason_code, Ack::REASON_DUPLICATE_SEQ);
  EXPECT_EQ(admit(make(Cmd::KIND_STOP, 7, 9), dut, false, 0.1).reason_code, Ack::REASON_STALE_SEQ);
  EXPECT_TRUE(admit(make(Cmd::KIND_STOP, 7, 12), dut, false, 0.1).accepted) << "gaps are allowed";
  EXPECT_EQ(dut.last_seq(), 10) << "checking changes nothing";
}

TEST_F(CommandCheckTest, LiveOwnerKeepsOtherSessionsOutUntilItFallsSilent) {
  const Cmd owner = make(Cmd::KIND_SET_ROLES, 7, 1);
  dut.record_accepted(owner, 0.0);
  dut.heartbeat(7, 1.5);
  EXPECT_EQ(admit(make(Cmd::KIND_SET_ROLES, 8, 1), dut, false, 3.0).reason_code,
            Ack::REASON_WRONG_SESSION);
  EXPECT_TRUE(admit(make(Cmd::KIND_SET_ROLES, 8, 1), dut, false, 3.6).accepted)
      << "2 s after the owner's last heartbeat another session may take over";
  dut.heartbeat(8, 3.7);  // heartbeats of a non-owner do not make it the owner
  EXPECT_EQ(dut.owner(), 7);
}

TEST_F(CommandCheckTest, PingNeedsNoSessionAndNeverConsumesASequenceNumber) {
  Cmd ping = make(Cmd::KIND_PING, 0, 0);
  EXPECT_TRUE(admit(ping, dut, true, 0.0).accepted);
  EXPECT_EQ(dut.owner(), 0);
}

TEST_F(CommandCheckTest, MeaninglessValuesAreRejected) {
  Cmd slow = make(Cmd::KIND_DRIVE);
  slow.speed_mps = 1e-9;  // a motion that never ends
  EXPECT_THAT(check_content(slow).reason, ::testing::HasSubstr("speed_mps = 1e-09 is out of range"));
  slow.speed_mps = 0.002;
  EXPECT_TRUE(check_content(slow).accepted);
  Cmd tiny = make(Cmd::KIND_CRAB);
  tiny.distance_m = 1e-300;
  EXPECT_THAT(check_content(tiny).reason, ::testing::HasSubstr("not worth moving"));
  Cmd turn = make(Cmd::KIND_TURN);
  turn.angle_rad = 1e-5;
  EXPECT_EQ(check_content(turn).reason_code, Ack::REASON_OUT_OF_RANGE);
  Cmd both = make(Cmd::KIND_INDEPENDENT_DRIVE);
  both.srr_distance_m = 0.0005;
  EXPECT_FALSE(check_content(both).accepted);
  both.srr2k_distance_m = 0.003;  // one rover's share may be small, not both
  EXPECT_TRUE(check_content(both).accepted) << check_content(both).reason;
}

TEST_F(CommandCheckTest, FieldsAKindDoesNotUseMustBeUnset) {
  Cmd drive = make(Cmd::KIND_DRIVE);
  drive.rover = "srr";  // was ignored
  const CommandVerdict verdict = check_content(drive);
  EXPECT_EQ(verdict.reason_code, Ack::REASON_OUT_OF_RANGE);
  EXPECT_EQ(verdict.reason, "rover is set, but a drive does not use it; accepted: 0, false or \"\" (unset)");
  Cmd roles = make(Cmd::KIND_SET_ROLES);
  roles.distance_m = 0.1;
  EXPECT_THAT(check_content(roles).reason, ::testing::HasSubstr("distance_m is set"));
  Cmd stop = make(Cmd::KIND_STOP);
  stop.world_seed = 3;
  EXPECT_THAT(check_content(stop).reason, ::testing::HasSubstr("world_seed is set"));
  Cmd arm = make(Cmd::KIND_ARM);
  arm.velocity_control = true;  // a motion option: allowed on any motion kind
  arm.arm_reach_m = 0.5;
  EXPECT_TRUE(check_content(arm).accepted) << check_content(arm).reason;
  Cmd ping = make(Cmd::KIND_PING);
  ping.leader_delay_s = -1.0;  // "the config default" marker is not a value
  EXPECT_TRUE(check_content(ping).accepted);
  ping.leader_delay_s = 2.0;
  EXPECT_FALSE(check_content(ping).accepted);
}

TEST_F(CommandCheckTest, AnIndependentCrabTakesEachRoversOwnDistanceAndNothingOfTheTeams) {
  Cmd crab = make(Cmd::KIND_INDEPENDENT_CRAB);
  EXPECT_THAT(check_content(crab).reason, ::testing::HasSubstr("the larger of |srr_distance_m|"));
  crab.srr_distance_m = 0.03;
  crab.srr2k_distance_m = -0.002;
  EXPECT_TRUE(check_content(crab).accepted) << check_content(crab).reason;
  EXPECT_EQ(kind_name(crab.kind), "independent_crab");
  EXPECT_TRUE(moves_hardware(crab.kind)) << "a latched stop must refuse it";
  crab.distance_m = 0.03;  // the team's distance: a team crab's field, not this one's
  EXPECT_EQ(check_content(crab).reason,
            "distance_m is set, but a independent_crab does not use it; accepted: 0, false or \"\" (unset)");
  crab.distance_m = 0.0;
  crab.srr2k_distance_m = 25.0;
  EXPECT_THAT(check_content(crab).reason, ::testing::HasSubstr("srr2k_distance_m = 25 is out of range"));
}

TEST_F(CommandCheckTest, AnIndependentTurnTakesEachRoversOwnAngleAndNoDistance) {
  Cmd turn = make(Cmd::KIND_INDEPENDENT_TURN);
  EXPECT_THAT(check_content(turn).reason, ::testing::HasSubstr("the larger of |srr_angle_rad|"));
  turn.srr2k_angle_rad = -0.02;
  EXPECT_TRUE(check_content(turn).accepted) << check_content(turn).reason;
  EXPECT_EQ(kind_name(turn.kind), "independent_turn");
  EXPECT_TRUE(moves_hardware(turn.kind));
  turn.srr_distance_m = 0.01;  // a distance is an independent drive's or crab's field
  EXPECT_THAT(check_content(turn).reason, ::testing::HasSubstr("srr_distance_m is set"));
  turn.srr_distance_m = 0.0;
  turn.srr_angle_rad = 4.0;
  EXPECT_THAT(check_content(turn).reason, ::testing::HasSubstr("srr_angle_rad = 4 is out of range"));
  turn.srr_angle_rad = std::nan("");
  EXPECT_EQ(check_content(turn).reason_code, Ack::REASON_NON_FINITE);
  Cmd crab = make(Cmd::KIND_INDEPENDENT_CRAB);
  crab.srr_distance_m = 0.01;
  crab.srr_angle_rad = 0.01;  // an angle is the independent turn's
  EXPECT_THAT(check_content(crab).reason, ::testing::HasSubstr("srr_angle_rad is set"));
  EXPECT_THAT(check_content(make(Cmd::KIND_HELLO + 1)).reason,
              ::testing::HasSubstr("accepted: 0..17"));  // the last kind
}

TEST_F(CommandCheckTest, AnySessionMayStopTheRoversWithoutClaimingThem) {
  dut.record_accepted(make(Cmd::KIND_DRIVE, 7, 3), 0.0);
  const Cmd stop = make(Cmd::KIND_STOP, 8, 1);
  EXPECT_TRUE(is_foreign_stop(stop, dut));
  EXPECT_TRUE(admit(stop, dut, true, 0.1).accepted) << "a live owner does not keep others from stopping";
  EXPECT_EQ(admit(make(Cmd::KIND_DRIVE, 8, 2), dut, false, 0.1).reason_code, Ack::REASON_WRONG_SESSION);
  EXPECT_EQ(admit(make(Cmd::KIND_STOP, 0, 1), dut, true, 0.1).reason_code, Ack::REASON_WRONG_SESSION);
}

TEST_F(CommandCheckTest, BusyExecutiveTakesOnlyStopAndPing) {
  EXPECT_EQ(admit(make(Cmd::KIND_DRIVE), dut, true, 0.0).reason_code, Ack::REASON_BUSY);
  EXPECT_TRUE(admit(make(Cmd::KIND_STOP), dut, true, 0.0).accepted);
}

TEST_F(CommandCheckTest, SessionZeroAndNonPositiveSeqAreRejected) {
  EXPECT_EQ(admit(make(Cmd::KIND_STOP, 0, 1), dut, false, 0.0).reason_code, Ack::REASON_WRONG_SESSION);
  EXPECT_EQ(admit(make(Cmd::KIND_STOP, 7, 0), dut, false, 0.0).reason_code, Ack::REASON_OUT_OF_RANGE);
}

}  // namespace
}  // namespace rcc::executive
