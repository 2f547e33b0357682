// One rover's stack: the leader's speed profile, the start delay, the follower stopping with its
// leader, the turn about the team centre and the safety stop. Odometry is integrated here from
// the commanded velocity (an ideal plant), so the stack's own logic is what is tested.
#include "rcc/executive/rover_stack.h"

#include <cmath>
#include <limits>
#include <utility>

#include <gtest/gtest.h>

#include "rcc/apps/simulated_plant.h"

namespace rcc::executive {
namespace {

constexpr double kTick = 0.1;

class RoverStackTest : public ::testing::Test {
 protected:
  void SetUp() override {
    config = config::RccConfig{};
    action.motion_id = 1;
    action.request.kind = MotionKind::kDrive;
    action.request.distance_m = 0.10;
    action.request.base_speed_mps = 0.02;
    action.request.leader_delay_s = 2.0;
    action.sync_time_s = 0.0;
  }

  /// A team turn of angle_rad under the steering law, the leader done: what the follower's
  /// settle sees once the turn has reached its angle.
  TeamAction steered_turn_done(double angle_rad) {
    action.request.kind = MotionKind::kTurn;
    action.request.angle_rad = angle_rad;
    action.request.velocity_control = true;
    action.request.formation_law = core::FormationLaw::kSteering;
    TeamAction done = action;
    done.leader_done = true;
    return done;
  }

  /// One tick: the stack's command moves the ideal odometry for one tick.
  core::BodyVelocityCommand tick(RoverStack& dut, const TeamAction* seen) {
    const core::BodyVelocityCommand command = dut.on_action_tick(now, odometry, seen, &status);
    odometry.x_m += command.vx_mps * kTick;
    odometry.y_m += command.vy_mps * kTick;
    odometry.yaw_rad += command.yaw_rate_radps * kTick;
    now += kTick;
    return command;
  }

  config::RccConfig config;
  BelievedGeometry geometry = apps::believed_geometry(sim::WorldConfig{});  // the world's nominal
  TeamAction action;
  core::WheelOdometry odometry;
  RoverStatusRecord status{};
  double now = 0.0;
};

TEST_F(RoverStackTest, LeaderWaitsItsDelayThenRampsCruisesAndStopsAtTheTarget) {
  RoverStack dut(core::RoverId::kSrr, config, geometry);
  dut.set_role(Role::kLeader);
  dut.begin(1, odometry);
  double last_speed = 0.0;
  bool saw_decel = false;
  for (int i = 0; i < 200 && !dut.finished(); ++i) {
    const core::BodyVelocityCommand command = tick(dut, &action);
    if (now <= 2.0 + 1e-9) {
      EXPECT_EQ(command.vx_mps, 0.0) << "moved before the leader delay at " << now;
    }
    EXPECT_LE(command.vx_mps, 0.02 + 1e-12) << "never above V_B";
    EXPECT_LE(command.vx_mps - last_speed, config.motion.accel_mps2 * kTick + 1e-12) << "ramp";
    saw_decel = saw_decel || dut.decelerating();
    last_speed = command.vx_mps;
  }
  EXPECT_TRUE(dut.finished());
  EXPECT_TRUE(saw_decel) << "the statistics window needs the start of the deceleration";
  EXPECT_NEAR(odometry.x_m, 0.10, 1e-3);
}

/// The first instant a fresh leader (SRR) commands a speed, ticking `action` from 0 up to 10 s;
/// -1 if never. `mode` gets its last status's mode.
double leader_start(const config::RccConfig& config, const BelievedGeometry& geometry, const TeamAction& action,
                    RoverMode* mode = nullptr) {
  RoverStack dut(core::RoverId::kSrr, config, geometry);
  dut.set_role(Role::kLeader);
  core::WheelOdometry odometry;
  RoverStatusRecord status{};
  dut.begin(1, odometry);
  double start = -1.0;
  for (int i = 0; i < 100 && start < 0.0; ++i) {
    if (dut.on_action_tick(kTick * i, odometry, &action, &status).vx_mps > 0.0) start = kTick * i;
  }
  if (mode != nullptr) *mode = status.mode;
  return start;
}

TEST_F(RoverStackTest, UnderThePapersLawTheLeaderStartsOnTheClockWhateverTheFollowerDoes) {
  action.request.velocity_control = true;
  action.request.formation_law = core::FormationLaw::kPaper;
  EXPECT_NEAR(leader_start(config, geometry, action), 2.0, 1e-9) << "sync + leader delay";
}

TEST_F(RoverStackTest, ASteeredLeaderStartsNoEarlierThanTheFollowersWheelsRoll) {
  action.request.velocity_control = true;
  action.request.formation_law = core::FormationLaw::kSteering;
  RoverMode mode = RoverMode::kIdle;
  EXPECT_EQ(leader_start(config, geometry, action, &mode), -1.0)
      << "a follower never heard rolling: the leader does not drag the beam against its wheels";
  EXPECT_EQ(mode, RoverMode::kWaitingStart);
  for (const auto& [rolling_s, start_s] : {std::pair{3.0, 3.0}, std::pair{0.5, 2.0}}) {
    action.follower_rolling_s = rolling_s;  // when the follower's notice said its wheels roll
    EXPECT_NEAR(leader_start(config, geometry, action), start_s, 1e-9)
        << "max(sync + leader delay, rolling) for a follower rolling at " << rolling_s << " s";
  }
}

/// The leader's cruise speed over a 1 m drive with its wrist twisted by torque_z_nm (N·m) after
/// the references' capture, under `law`.
/// One action tick's F/T samples with the wrist twisted by torque_z_nm (N·m), ±0.1 mN·m apart: a
/// sensor that is not stuck.
void feed_twist(RoverStack& dut, const config::RccConfig& config, double torque_z_nm) {
  core::Wrench w;
  for (int i = 0; i < config.timing.ft_samples_per_action; ++i) {
    w.torque_nm.z() = torque_z_nm + (i % 2 == 0 ? 1e-4 : -1e-4);
    dut.on_ft_sample(w);
  }
}

/// A 1 m steered motion of `action` on an ideal plant for `ticks` action ticks, the rover's wrist
/// untwisted when the references are captured and for the first `untwisted_ticks`, then twisted
/// by torque_z_nm (N·m); returns the rover's last commanded speed |(v_x, v_y)| (m/s).
double twisted_motion_mps(const config::RccConfig& config, const BelievedGeometry& geometry, core::RoverId id,
                          Role role, TeamAction action, double torque_z_nm, int ticks, int untwisted_ticks) {
  RoverStack dut(id, config, geometry);
  dut.set_role(role);
  const auto feed = [&](double tz) { feed_twist(dut, config, tz); };
  feed(0.0);
  if (!dut.capture_reference()) return -1.0;
  core::WheelOdometry odometry;
  RoverStatusRecord status{};
  dut.begin(1, odometry);
  double speed = 0.0;
  for (int i = 0; i < ticks; ++i) {
    feed(i < untwisted_ticks ? 0.0 : torque_z_nm);
    action.sent_s = 0.1 * i;
    const core::BodyVelocityCommand command = dut.on_action_tick(0.1 * i, odometry, &action, &status);
    speed = std::hypot(command.vx_mps, command.vy_mps);
    odometry.x_m += command.vx_mps * 0.1;
    odometry.y_m += command.vy_mps * 0.1;
  }
  return speed;
}

TeamAction steered_metre(MotionKind kind, core::FormationLaw law) {
  TeamAction action;
  action.motion_id = 1;
  action.request.kind = kind;
  action.request.distance_m = 1.0;
  action.request.base_speed_mps = 0.024;
  action.request.velocity_control = true;
  action.request.formation_law = law;
  action.follower_rolling_s = 0.0;
  return action;
}

/// The leader's (SRR's) cruise speed after 5 s (the ramp over) with its wrist twisted by torque_z_nm.
double leader_cruise_mps(const config::RccConfig& config, const BelievedGeometry& geometry, core::FormationLaw law,
                         double torque_z_nm, MotionKind kind = MotionKind::kDrive) {
  return twisted_motion_mps(config, geometry, core::RoverId::kSrr, Role::kLeader, steered_metre(kind, law),
                            torque_z_nm, 50, 0);
}

TEST_F(RoverStackTest, ASteeredLeaderSlowsWhileItsOwnWristIsLoadedThePapersDoesNot) {
  const auto law = core::FormationLaw::kSteering;
  EXPECT_NEAR(leader_cruise_mps(config, geometry, law, 0.1), 0.024, 1e-12) << "below the start: V_B";
  // 0.875 N·m: half-way over the span, half speed; 2 N·m: the floor.
  EXPECT_NEAR(leader_cruise_mps(config, geometry, law, 0.875), 0.012, 1e-9);
  EXPECT_NEAR(leader_cruise_mps(config, geometry, law, -0.875), 0.012, 1e-9) << "either sign";
  EXPECT_NEAR(leader_cruise_mps(config, geometry, law, 2.0), 0.2 * 0.024, 1e-9);
  EXPECT_NEAR(leader_cruise_mps(config, geometry, core::FormationLaw::kPaper, 2.0), 0.024, 1e-12)
      << "the paper's leader runs its profile whatever its wrist";
  EXPECT_NEAR(leader_cruise_mps(config, geometry, law, 2.0, MotionKind::kCrab), 0.024, 1e-12)
      << "a crab's leader is not paced";
}

/// The follower's (SRR2K's) speed after 3 s of a 1 m steered drive, rolling first, then its own
/// wrist twisted by own_nm and the leader's E_D, over the link, leader_nm.
double steered_follower_mps(const config::RccConfig& config, const BelievedGeometry& geometry, double own_nm,
                            double leader_nm) {
  TeamAction action = steered_metre(MotionKind::kDrive, core::FormationLaw::kSteering);
  action.leader_drive_error_nm = leader_nm;
  return twisted_motion_mps(config, geometry, core::RoverId::kSrr2k, Role::kFollower, action, own_nm, 30, 10);
}

TEST_F(RoverStackTest, ASteeredDrivesSpeedLawReadsTheAlongErrorOfBothWristsNotTheHeadingTwist) {
  config.control.steering.spacing.kp = 0.0;  // the crab channel off: vx is the speed law's alone
  config.control.steering.spacing.ki = 0.0;
  config.control.steering.heading.kp = 0.0;
  const double untwisted = steered_follower_mps(config, geometry, 0.0, 0.0);
  // Heading only: the two wrists twisted against each other, E_A = 0: the speed is left alone.
  EXPECT_NEAR(steered_follower_mps(config, geometry, 0.3, -0.3), untwisted, 1e-12);
  // Along only: both twisted alike (the follower ahead on the right): it slows.
  EXPECT_LT(steered_follower_mps(config, geometry, 0.3, 0.3), untwisted - 1e-3);
  // Its own wrist alone (the paper's reading) would have slowed it for the heading twist too.
  config.control.steering.drive_along_both_wrists = false;
  EXPECT_LT(steered_follower_mps(config, geometry, 0.3, -0.3), untwisted - 1e-3);
}

TEST_F(RoverStackTest, NegativeDistanceDrivesBackward) {
  action.request.distance_m = -0.05;
  action.request.leader_delay_s = 0.0;
  RoverStack dut(core::RoverId::kSrr, config, geometry);
  dut.set_role(Role::kLeader);
  dut.begin(1, odometry);
  for (int i = 0; i < 200 && !dut.finished(); ++i) tick(dut, &action);
  EXPECT_NEAR(odometry.x_m, -0.05, 1e-3);
}

TEST_F(RoverStackTest, FollowerStartsOnItsActionAndStopsWhenTheLeaderIsDone) {
  action.request.velocity_control = false;
  RoverStack dut(core::RoverId::kSrr2k, config, geometry);
  dut.set_role(Role::kFollower);
  dut.begin(1, odometry);
  EXPECT_EQ(tick(dut, nullptr).vx_mps, 0.0) << "nothing arrived over the link yet";
  EXPECT_GT(tick(dut, &action).vx_mps, 0.0) << "the follower starts first, without the delay";
  for (int i = 0; i < 5; ++i) tick(dut, &action);
  TeamAction done = action;
  done.leader_done = true;
  EXPECT_EQ(tick(dut, &done).vx_mps, 0.0);
  EXPECT_TRUE(dut.finished());
}

TEST_F(RoverStackTest, FollowerIgnoresTheActionOfAnotherMotion) {
  RoverStack dut(core::RoverId::kSrr2k, config, geometry);
  dut.set_role(Role::kFollower);
  dut.begin(2, odometry);
  EXPECT_EQ(tick(dut, &action).vx_mps, 0.0) << "motion 1's action must not move motion 2";
}

TEST_F(RoverStackTest, TurnMovesEachChassisOnACircleAboutTheBeamMidpoint) {
  action.request.kind = MotionKind::kTurn;
  action.request.angle_rad = 0.1;
  RoverStack left(core::RoverId::kSrr, config, geometry);
  left.set_role(Role::kLeader);
  left.begin(1, odometry);
  const core::BodyVelocityCommand command = tick(left, &action);
  const FormationPlace place = formation_place(geometry, core::RoverId::kSrr);
  ASSERT_GT(command.yaw_rate_radps, 0.0);
  // v = w z x (p - c): SRR sits on the left (+y) and behind the beam (-x) of the centre.
  EXPECT_NEAR(command.vx_mps, -command.yaw_rate_radps * place.y_m, 1e-12);
  EXPECT_NEAR(command.vy_mps, command.yaw_rate_radps * place.x_m, 1e-12);
  EXPECT_LT(command.vx_mps, 0.0) << "the left rover backs up in a counter-clockwise turn";
  EXPECT_GT(place.y_m, 0.0);
  EXPECT_LT(place.x_m, 0.0);
}

TEST_F(RoverStackTest, SteeredTurnFollowerRunsTheLeadersSpeedPastItsOwnTargetUntilTheLeaderIsDone) {
  action.request.kind = MotionKind::kTurn;
  action.request.angle_rad = 0.02;
  action.request.velocity_control = true;
  action.request.formation_law = core::FormationLaw::kSteering;
  RoverStack dut(core::RoverId::kSrr2k, config, geometry);
  dut.set_role(Role::kFollower);
  dut.begin(1, odometry);
  action.leader_speed = std::numeric_limits<double>::quiet_NaN();
  action.sent_s = now;
  EXPECT_EQ(tick(dut, &action).yaw_rate_radps, 0.0) << "no leader speed over the link yet: stand";
  // The leader, behind on its own odometry, still turns at a slow 0.004 rad/s after the
  // follower's odometry has passed the 0.02 rad target: the follower keeps turning with it.
  action.leader_speed = 0.004;
  for (int i = 0; i < 100; ++i) {
    action.sent_s = now;
    const core::BodyVelocityCommand command = tick(dut, &action);
    ASSERT_NEAR(command.yaw_rate_radps, 0.004, 1e-9) << "tick " << i << ": the leader's speed, not a profile";
    ASSERT_FALSE(dut.finished());
  }
  EXPECT_GT(odometry.yaw_rad, 0.02 + 0.01) << "past its own target, still following the leader";
  TeamAction done = action;
  done.leader_done = true;
  EXPECT_EQ(tick(dut, &done).yaw_rate_radps, 0.0);
  EXPECT_TRUE(dut.finished());
}

TEST_F(RoverStackTest, AfterASteeredTurnTheFollowerBacksOffItsLeadUntilBothWristsAreQuiet) {
  config.control.steering.settle.duration_max_s = 5.0;
  TeamAction done = steered_turn_done(M_PI / 2.0);
  RoverStack dut(core::RoverId::kSrr2k, config, geometry);  // on the right of the leader
  dut.set_role(Role::kFollower);
  const auto feed = [&](double torque_z_nm) { feed_twist(dut, config, torque_z_nm); };
  feed(0.0);
  ASSERT_TRUE(dut.capture_reference());
  dut.begin(1, odometry);
  // Ahead on the arc, on the right: both wrists twist T_Z > 0 (E_A = 0.3 N·m).
  feed(0.3);
  done.leader_drive_error_nm = 0.3;
  done.sent_s = now;
  const core::BodyVelocityCommand back = tick(dut, &done);
  EXPECT_LT(back.vx_mps, 0.0) << "a follower ahead backs";
  EXPECT_NEAR(back.vx_mps, -0.006, 1e-9) << "K·E_A = 0.02 · 0.3";
  EXPECT_FALSE(dut.finished());
  feed(0.0);
  done.leader_drive_error_nm = 0.0;
  for (int i = 0; i < config.control.steering.settle.hold_ticks - 1; ++i) {
    done.sent_s = now;
    tick(dut, &done);
    ASSERT_FALSE(dut.finished()) << "tick " << i << " inside the deadband, not yet hold_ticks";
  }
  done.sent_s = now;
  EXPECT_EQ(tick(dut, &done).vx_mps, 0.0);
  EXPECT_TRUE(dut.finished()) << "hold_ticks inside the deadband: settled";
}

TEST_F(RoverStackTest, ASettleEndsAfterItsLongestDurationEvenWithTheWristStillTwisted) {
  config.control.steering.settle.duration_max_s = 1.0;
  TeamAction done = steered_turn_done(-M_PI);
  RoverStack dut(core::RoverId::kSrr2k, config, geometry);
  dut.set_role(Role::kFollower);
  dut.begin(1, odometry);
  done.leader_drive_error_nm = 0.5;  // never settles: E_A = 0.25 with the follower's own at 0
  int ticks = 0;
  for (; ticks < 50 && !dut.finished(); ++ticks) {
    done.sent_s = now;
    tick(dut, &done);
  }
  EXPECT_GE(ticks, 10);
  EXPECT_LE(ticks, 12) << "1 s of 10 Hz ticks, then the turn ends";
}

TEST_F(RoverStackTest, ATurnBelowTheSettlesAngleEndsWithTheLeaderEvenWithTheWristTwisted) {
  TeamAction done = steered_turn_done(0.2);  // 11.5°, under the default 30°
  RoverStack dut(core::RoverId::kSrr2k, config, geometry);
  dut.set_role(Role::kFollower);
  dut.begin(1, odometry);
  done.leader_drive_error_nm = 0.5;
  done.sent_s = now;
  EXPECT_EQ(tick(dut, &done).vx_mps, 0.0);
  EXPECT_TRUE(dut.finished()) << "no settle: the turn ends with its leader";
}

TEST_F(RoverStackTest, PaperTurnFollowerEndsOnItsOwnProfile) {
  action.request.kind = MotionKind::kTurn;
  action.request.angle_rad = 0.02;
  action.request.velocity_control = true;
  action.request.formation_law = core::FormationLaw::kPaper;
  action.leader_speed = 0.004;
  RoverStack dut(core::RoverId::kSrr2k, config, geometry);
  dut.set_role(Role::kFollower);
  dut.begin(1, odometry);
  for (int i = 0; i < 3000 && !dut.finished(); ++i) {
    action.sent_s = now;
    tick(dut, &action);
  }
  EXPECT_TRUE(dut.finished()) << "the paper's open-loop turn ends at its own target";
  EXPECT_NEAR(odometry.yaw_rad, 0.02, 2e-3);
}

// Independent crabs and turns: each rover to its own signed target, whatever its role, and the
// follower does not stop when the leader is done (nothing ties free rovers).
class IndependentMotionTest : public RoverStackTest {
 protected:
  /// Runs `rover` in `role` from rest at the origin to the end of the motion (the leader reported
  /// done from the start).
  void run(core::RoverId rover, Role role) {
    action.request.leader_delay_s = 0.0;
    action.request.velocity_control = false;
    action.leader_done = true;
    odometry = {};
    now = 0.0;
    RoverStack dut(rover, config, geometry);
    dut.set_role(role);
    dut.begin(1, odometry);
    for (int i = 0; i < 3000 && !dut.finished(); ++i) {
      action.sent_s = now;  // the leader's copy arrives every tick (no link silence)
      tick(dut, &action);
    }
    EXPECT_TRUE(dut.finished());
  }
};

TEST_F(IndependentMotionTest, EachRoverCrabsItsOwnSignedDistanceAlongItsOwnY) {
  action.request.kind = MotionKind::kIndependentCrab;
  action.request.own_distance_m = {0.03, -0.02};  // srr left, srr2k right
  run(core::RoverId::kSrr, Role::kLeader);
  EXPECT_NEAR(odometry.y_m, 0.03, 1e-3);
  EXPECT_EQ(odometry.x_m, 0.0);
  EXPECT_EQ(odometry.yaw_rad, 0.0);
  run(core::RoverId::kSrr2k, Role::kFollower);
  EXPECT_NEAR(odometry.y_m, -0.02, 1e-3) << "the follower goes on after the leader is done";
  EXPECT_EQ(status.mode, RoverMode::kIndependentCrab) << "rover_status_t.MODE_INDEPENDENT_CRAB";
}

TEST_F(IndependentMotionTest, EachRoverTurnsItsOwnSignedAngleAboutItsOwnCentre) {
  action.request.kind = MotionKind::kIndependentTurn;
  action.request.own_angle_rad = {-0.02, 0.03};  // srr clockwise, srr2k counter-clockwise
  run(core::RoverId::kSrr, Role::kLeader);
  EXPECT_NEAR(odometry.yaw_rad, -0.02, 1e-3);
  EXPECT_EQ(odometry.x_m, 0.0) << "a point turn: the centre stays";
  EXPECT_EQ(odometry.y_m, 0.0);
  run(core::RoverId::kSrr2k, Role::kFollower);
  EXPECT_NEAR(odometry.yaw_rad, 0.03, 1e-3);
  EXPECT_EQ(status.mode, RoverMode::kIndependentTurn) << "rover_status_t.MODE_INDEPENDENT_TURN";
}

TEST_F(RoverStackTest, SustainedTorqueTripsTheRoverAndStopsIt) {
  RoverStack dut(core::RoverId::kSrr2k, config, geometry);
  dut.set_role(Role::kFollower);
  dut.begin(1, odometry);
  core::Wrench over;
  over.torque_nm.z() = config.safety.max_torque_z_nm + 0.5;
  bool tripped = false;
  for (int i = 0; i < config.safety.sustain_samples; ++i) tripped = dut.on_ft_sample(over) || tripped;
  EXPECT_TRUE(tripped);
  EXPECT_TRUE(dut.tripped());
  const core::BodyVelocityCommand command = tick(dut, &action);
  EXPECT_EQ(command.vx_mps, 0.0);
  EXPECT_EQ(status.mode, RoverMode::kStopped);
  EXPECT_TRUE(status.tripped);
}

}  // namespace
}  // namespace rcc::executive

namespace rcc::executive {
namespace {

TEST_F(RoverStackTest, APartnersStopToldOverTheLinkStopsThisRoverAndLatches) {
  action.request.velocity_control = false;
  action.request.leader_delay_s = 0.0;
  RoverStack dut(core::RoverId::kSrr2k, config, geometry);
  dut.set_role(Role::kFollower);
  dut.begin(1, odometry);
  for (int i = 0; i < 10; ++i) tick(dut, &action);
  EXPECT_GT(tick(dut, &action).vx_mps, 0.0) << "driving before the news";
  EXPECT_FALSE(dut.on_partner(false, "srr", now, now));
  EXPECT_TRUE(dut.on_partner(true, "srr", now, now));
  EXPECT_EQ(dut.trip().axis, core::SafetyAxis::kPartnerStopped);
  EXPECT_EQ(core::describe(dut.trip()), "safety stop: srr stopped on a failure and said so over the link");
  EXPECT_EQ(tick(dut, &action).vx_mps, 0.0);
  EXPECT_TRUE(dut.finished());
  EXPECT_FALSE(dut.on_partner(true, "srr", now, now)) << "already stopped: nothing new";
}

TEST_F(RoverStackTest, TheLeaderStopsWhenTheFollowerFallsSilentAndOnlyTheLeaderChecks) {
  const double timeout = config.link.silence_timeout_s;
  RoverStack leader(core::RoverId::kSrr, config, geometry);
  leader.set_role(Role::kLeader);
  leader.begin(1, odometry);
  EXPECT_FALSE(leader.on_partner(false, "srr2k", 0.0, timeout)) << "exactly the timeout: not yet";
  EXPECT_TRUE(leader.on_partner(false, "srr2k", 0.0, timeout + 0.1));
  EXPECT_EQ(leader.trip().axis, core::SafetyAxis::kLinkSilent);
  EXPECT_NE(core::describe(leader.trip()).find("link to the follower silent"), std::string::npos)
      << core::describe(leader.trip());

  RoverStack follower(core::RoverId::kSrr2k, config, geometry);
  follower.set_role(Role::kFollower);
  follower.begin(1, odometry);
  EXPECT_FALSE(follower.on_partner(false, "srr", 0.0, 10.0 * timeout))
      << "the follower's silence check is on the leader's actions (on_action_tick)";
}

}  // namespace
}  // namespace rcc::executive
