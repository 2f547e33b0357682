// One rover's real-time stack, as it would run on that rover's own computer (§3.2.2):
//
//   every F/T sample:  safety monitor (sustained |T_Z| > 4.0 N·m or |F_Y| > 44.6 N stops this
//                      rover at once, on its own) and the averager (20 samples per tick);
//   every action tick: the motion executor. The leader executes its action's speed profile; the
//                      follower executes the same action and, on drives and crabs with velocity
//                      control, sets its speed by the PI law (Eq. 4-7) from its own averaged
//                      wrench; without velocity control it runs the profile open loop. Under
//                      the steering law (core/formation_steering.h) the follower also steers
//                      against the off-axis errors of drives, crabs and team turns, from its
//                      own wrench and the leader's E_D that the link brings with the action.
//
// A stack reads only its own wrench and odometry and what the inter-rover link delivered (the
// leader's action and the sync instant); it never sees the other rover's sensors.
//
// Speed profile (both roles): a trapezoid with accel_mps2 toward V_B and down to zero at the
// target, on the rover's own odometry progress. The leader starts leader_delay_s after the sync
// instant; the follower starts as soon as the action arrives (follower first). Under the
// steering law a drive's or crab's leader also waits until it hears the follower's wheels roll
// (the follower's notice): it starts at max(sync + leader_delay_s, heard rolling). A follower
// whose wheels still steer to the motion's direction (up to ~2 s from a crab to a drive) cannot
// take up the beam, and a leader that started on the clock alone would drag it against them. The leader's
// motion ends when it reaches its target; the follower stops when the leader says so (over the
// link) — or when its own monitor trips. In a team turn under the steering law the follower runs
// the leader's commanded speed (sent with the action, one tick late) in place of its own profile,
// so that the two odometries' disagreement (each rover's wheels slip on their own) never ends
// the follower's arc before the leader's: the follower's wrist keeps its place on the arc. Under
// the steering law the leader also slows while its own wrist is loaded (core/leader_pace.h). A rover whose monitor trips tells its partner over the
// link, and the partner stops too (on_partner; the beam stops it when the radio is down). Turns
// use the formation's believed geometry: both rovers yaw at the same rate about the beam's
// midpoint.
//
// RT safe after construction: no allocation, no exceptions, no I/O.
#pragma once

#include <array>

#include <cstdint>

#include "rcc/config/rcc_config.h"
#include "rcc/core/crab_heading_hold.h"
#include "rcc/core/follower_velocity.h"
#include "rcc/core/formation_settle.h"
#include "rcc/core/formation_steering.h"
#include "rcc/core/ft_averager.h"
#include "rcc/core/plant.h"
#include "rcc/core/safety_monitor.h"
#include "rcc/executive/believed_geometry.h"
#include "rcc/executive/motion.h"
#include "rcc/executive/telemetry.h"

namespace rcc::executive {

/// Where a rover's chassis centre sits relative to the team centre (the beam's midpoint), in
/// the rover frame, from the believed geometry (believed_geometry.h): x = -arm reach, y = the
/// grasp point's lateral position minus the gripper's lateral offset.
struct FormationPlace {
  double x_m = 0.0;
  double y_m = 0.0;
  core::FollowerSide side = core::FollowerSide::kRight;  // which side of the team this rover is on
};

FormationPlace formation_place(const BelievedGeometry& geometry, core::RoverId rover);

/// The larger of the two rovers' distances to the team centre: a team turn at yaw rate w moves
/// the outer rover at w times this.
double team_turn_radius_m(const BelievedGeometry& geometry);

class RoverStack {
 public:
  /// Not RT safe (validates, allocates).
  RoverStack(core::RoverId id, const config::RccConfig& config, const BelievedGeometry& geometry);

  core::RoverId id() const noexcept { return id_; }
  Role role() const noexcept { return role_; }
  void set_role(Role role) noexcept { role_ = role; }

  /// F/T rate. Returns true on the sample that trips the monitor (the caller stops the rover's
  /// wheels at once). Averages every sample; tick_ready() tells when a tick's mean is complete.
  bool on_ft_sample(const core::Wrench& sample) noexcept;
  bool tick_ready() const noexcept { return tick_ready_; }
  /// An F/T period without a sample (dropout): returns true on the period that trips the
  /// monitor (stale sensor).
  bool on_ft_missing() noexcept;
  const core::Wrench& mean() const noexcept { return averager_.mean(); }

  /// Captures the formation reference (T_Z0, F_Y0) from the last tick's mean.
  bool capture_reference() noexcept;
  const core::FormationReference& reference() const noexcept { return follower_.reference(); }

  /// Starts a motion: the leader from the request it was given, the follower when its action
  /// arrives (see on_action_tick). `odometry` is this rover's at the start.
  /// relief: a relief move (the stop thresholds from the wrench now: core::SafetyMonitor).
  void begin(int64_t motion_id, const core::WheelOdometry& odometry, bool relief = false) noexcept;

  /// One action tick at simulated time now_s: returns the body velocity to command.
  /// `action` is, for the leader, its own action; for the follower, the newest one delivered by
  /// the link (nullptr before the first arrives).
  core::BodyVelocityCommand on_action_tick(double now_s, const core::WheelOdometry& odometry,
                                           const TeamAction* action,
                                           RoverStatusRecord* status) noexcept;

  /// What the link brought from the partner (named `partner`, a string literal), each action
  /// tick before on_action_tick: latches a stop when the partner says it stopped on a failure
  /// in this motion, and, for the leader, when the follower's newest notice was sent longer than
  /// link.silence_timeout_s before now_s (`partner_sent_s`: the motion's start before the first
  /// notice; the follower's own silence check is in on_action_tick). Returns true when this call
  /// tripped the monitor (the caller stops the rover's wheels at once).
  bool on_partner(bool partner_stopped, const char* partner, double partner_sent_s, double now_s) noexcept;

  /// This rover has finished the motion (target reached, told to stop, or tripped).
  bool finished() const noexcept { return finished_; }
  /// The wheels have begun to roll in this motion (they reached its steer angles).
  bool rolling() const noexcept { return rolling_; }
  bool tripped() const noexcept { return safety_.tripped(); }
  const core::SafetyStop& trip() const noexcept { return safety_.reason(); }
  /// The leader has begun to decelerate (end of the statistics window), and when.
  bool decelerating() const noexcept { return decel_started_; }
  double decel_start_s() const noexcept { return decel_start_s_; }
  /// When this rover started moving in this motion (negative before).
  double start_time_s() const noexcept { return started_at_s_; }
  double progress() const noexcept { return progress_; }
  /// This rover's odometry when the motion began.
  const core::WheelOdometry& start_odometry() const noexcept { return start_odometry_; }
  /// The speed this rover commanded on its last tick along its motion (m/s; rad/s for a turn).
  double commanded_speed() const noexcept { return commanded_speed_; }
  /// Clears a latched safety stop (only between motions, on a new command).
  void reset_safety() noexcept { safety_.reset(); }
  void end_motion() noexcept;
  /// A rebuilt world: the averager's tick in progress, the safety latch and the tick count
  /// restart (the role and the formation reference are kept).
  void new_world() noexcept;
  int64_t ticks() const noexcept { return tick_; }

 private:
  /// What one tick decided: the command, and what the rover status reports of it.
  struct TickPlan {
    core::BodyVelocityCommand command;
    RoverMode mode = RoverMode::kIdle;
    double base_speed = 0.0;  // V_B of the motion (rad/s for turns)
    core::PiStep pi;          // the follower's PI step, when it ran
  };
  /// A tick of the motion `action` describes: progress, the stops (tripped, finished, the
  /// leader done, an arm at its targets), the wait for the start, or move().
  TickPlan follow(double now_s, const core::WheelOdometry& odometry, const TeamAction& action) noexcept;
  /// Moving: the speed from the PI law (a closed-loop follower) or the profile, and its command.
  core::BodyVelocityCommand move(double now_s, const TeamAction& action, double remaining,
                                 TickPlan& plan) noexcept;
  /// The closed-loop follower's speed: the first step from rest while the wheels steer, then
  /// Eq. 4-7 on the tick's averaged wrench.
  /// The leader's speed fraction for its own wrist's load (core/leader_pace.h); 1 but under the
  /// steering law's drives and team turns with velocity control.
  double leader_pace(const MotionRequest& r) const noexcept;
  /// When the leader of a drive or crab starts (simulated s; +inf while it waits for the follower).
  static double leader_start_s(const TeamAction& action) noexcept;
  /// A steered drive's speed law runs on the along-track error of both wrists, E_A, in place
  /// of the follower's own E_D (formation_steering.h), once the link has brought E_D,L.
  bool along_track_law(const MotionRequest& r, double leader_drive_error_nm) const noexcept;
  double follower_speed(const TeamAction& action, core::PiStep& pi) noexcept;
  /// `speed` along the motion's axis, signed by `direction`; a team turn about the team centre.
  core::BodyVelocityCommand body_command(const MotionRequest& r, double direction,
                                         double speed) const noexcept;
  /// The follower's steering corrections added to `command` (formation_steering.h), when the
  /// motion asks for the steering law.
  void steer(const TeamAction& action, core::BodyVelocityCommand& command) noexcept;
  // Both rovers of a steered crab: hold the crab's starting gyro heading (crab_heading_hold.h).
  void hold_crab_heading(const TeamAction& action, const core::WheelOdometry& odometry,
                         core::BodyVelocityCommand& command) noexcept;
  /// After a steering-law team turn whose leader is done: the follower's settle against the
  /// along-arc and spacing errors (formation_settle.h) into plan; false once settled, timed out or not asked.
  bool settle(double now_s, const TeamAction& action, TickPlan& plan) noexcept;
  void fill_status(const TickPlan& plan, RoverStatusRecord& status) const noexcept;
  double progress_along(const TeamAction& action, const core::WheelOdometry& odometry) const noexcept;
  double target_of(const TeamAction& action) const noexcept;
  double profile_speed(double remaining, double max_speed, double accel) noexcept;
  RoverMode mode_of(const TeamAction& action) const noexcept;

  core::RoverId id_;
  Role role_ = Role::kLeader;
  core::MotionConfig motion_config_;
  double action_period_s_;
  double silence_timeout_s_;  // link.silence_timeout_s
  FormationPlace place_;
  double turn_radius_max_m_;  // team_turn_radius_m()

  core::FtAverager averager_;
  core::SafetyMonitor safety_;
  core::FollowerVelocityController follower_;
  core::FormationSteering steering_;
  core::FormationSettle settle_;
  core::LeaderPaceConfig pace_;
  core::CrabHeadingHold crab_heading_;
  bool both_wrists_along_ = true;
  std::array<double, 2> first_step_mps_;  // ΔV_MAX of the drive and crab laws, m/s
  bool tick_ready_ = false;

  // Per motion.
  int64_t motion_id_ = 0;
  int64_t tick_ = 0;
  bool active_ = false;
  bool moving_ = false;
  bool finished_ = true;
  bool decel_started_ = false;
  double decel_start_s_ = 0.0;
  double started_at_s_ = -1.0;
  core::WheelOdometry start_odometry_;
  double progress_ = 0.0;
  double last_progress_ = 0.0;
  bool rolling_ = false;          // the wheels have begun to roll in this motion
  double profile_speed_ = 0.0;   // the trapezoid's current speed (open loop)
  double commanded_speed_ = 0.0;
  double settle_start_s_ = -1.0;  // when the follower's settle began (-1: not yet)
};

}  // namespace rcc::executive
