// Motion primitives of the team and their outcomes (§3.2.2): what the supervisor asks for, what
// the leader shares with the follower, and what the executive reports when the motion ends.
// SI units; distances along the rover frame (x forward for drive, y left for crab), angles
// counter-clockwise about z up.
#pragma once

#include <array>
#include <cstdint>

#include <limits>

#include "rcc/core/formation_steering.h"
#include "rcc/core/plant.h"

namespace rcc::executive {

enum class MotionKind : int8_t {
  kNone = 0,
  kDrive,             // team drive in formation by distance_m
  kCrab,              // team crab by distance_m (wheels at 90 deg)
  kTurn,              // team Ackermann turn by angle_rad about the beam's midpoint
  kIndependentDrive,  // each rover drives its own distance (turns under 1 deg, Eq. 1)
  kArm,               // arm(s) to lift/extension targets
  kIndependentCrab,   // each rover crabs its own distance (no beam held: nothing ties them)
  kIndependentTurn,   // each rover turns its own angle about its own centre (no beam held)
};

/// Each rover moves its own distance (own_distance_m) or turns its own angle (own_angle_rad),
/// not the team's.
inline bool is_independent(MotionKind kind) {
  return kind == MotionKind::kIndependentDrive || kind == MotionKind::kIndependentCrab ||
         kind == MotionKind::kIndependentTurn;
}

/// The other rover of the team.
inline core::RoverId partner_of(core::RoverId id) {
  return id == core::RoverId::kSrr ? core::RoverId::kSrr2k : core::RoverId::kSrr;
}

/// Which rovers a per-rover command addresses.
struct RoverMask {
  bool srr = true;
  bool srr2k = true;
  bool has(core::RoverId id) const { return id == core::RoverId::kSrr ? srr : srr2k; }
};

/// A motion as the supervisor requests it (after command admission).
struct MotionRequest {
  MotionKind kind = MotionKind::kNone;
  double distance_m = 0.0;
  double angle_rad = 0.0;
  double base_speed_mps = 0.0;   // V_B; resolved from the config when the command says 0
  bool velocity_control = true;  // the follower runs the PI law (false: the paper's baselines)
  /// With velocity_control: the paper's speed law alone, or with the formation steering
  /// (resolved from control.formation when the command leaves it to the config).
  core::FormationLaw formation_law = core::FormationLaw::kPaper;
  double leader_delay_s = 2.0;   // resolved from the config when the command says < 0
  bool relief = false;           // a relief move: the stop thresholds from the wrench at its start
  std::array<double, core::kRoverCount> own_distance_m{};  // independent drives and crabs
  std::array<double, core::kRoverCount> own_angle_rad{};   // independent turns
  core::ArmCommand arm;          // arm moves
  RoverMask rovers;              // arm moves
};

/// What the leader shares over the inter-rover link: its action and the synchronisation
/// instant. Both rovers execute the same motion with their own odometry (the paper: "motions
/// determined by the leader ... are always identical"); only the follower corrects its speed.
struct TeamAction {
  int64_t motion_id = 0;
  MotionRequest request;
  double sync_time_s = 0.0;  // the follower starts here, the leader leader_delay_s later
  bool leader_done = false;  // the leader reached its target: the follower stops
  bool leader_stopped = false;  // the leader stopped on a failure: the follower stops too
  double sent_s = 0.0;       // simulated time the leader sent this copy (link silence check)
  /// The leader's E_D (Eq. 5, N·m) of its last averaged wrench, for the follower's heading
  /// steering (formation_steering.h); NaN when it has none.
  double leader_drive_error_nm = std::numeric_limits<double>::quiet_NaN();
  /// The leader's commanded speed of its last tick (m/s; rad/s for a turn), >= 0: a follower in
  /// a steered team turn runs it instead of its own profile (rover_stack.h). NaN when it has none.
  double leader_speed = std::numeric_limits<double>::quiet_NaN();
  /// Simulated time the leader first heard the follower's wheels roll in this motion (the
  /// follower's notice); NaN until then. A steered drive's or crab's leader starts no earlier.
  double follower_rolling_s = std::numeric_limits<double>::quiet_NaN();
};

/// Wrench statistics of one rover over the motion's steady window (Tables I and II).
struct WrenchStats {
  int64_t samples = 0;   // action ticks (averaged wrenches) in the window
  double torque_z_mean_nm = 0.0;
  double torque_z_std_nm = 0.0;
  double force_y_mean_n = 0.0;
  double force_y_std_n = 0.0;
  /// Eq. 5's E_D = T_Z − T_Z0 − T_FY over the same ticks (N·m): what the drive law holds at zero;
  /// T_Z − T_Z0 differs from it by T_FY = l·F_Y.
  double drive_error_mean_nm = 0.0;
  double drive_error_std_nm = 0.0;
  int64_t raw_samples = 0;  // raw F/T samples in the window
  double torque_z_raw_std_nm = 0.0;  // σ over the raw samples (before the 20-sample average)
  double force_y_raw_std_n = 0.0;
  double window_start_s = 0.0;
  double window_end_s = 0.0;
  /// The largest |T_Z| and |F_Y| of the averaged wrench over every tick of the motion (not only
  /// the window; not relative to the reference): what the law and the safety monitor read.
  double peak_torque_z_nm = 0.0;
  double peak_force_y_n = 0.0;
};

enum class MotionStatus : int8_t { kDone = 0, kFailed = 1, kStopped = 2 };

enum class MotionFailure : int16_t {
  kNone = 0,
  kSafetyStop = 1,
  kWatchdog = 2,
  kStopCommand = 3,
  kNotVisible = 4,
  kPlantFault = 5,
  kShutdown = 6,
  kTimeout = 7,
  kNoBeam = 8,
};

struct MotionOutcome {
  MotionStatus status = MotionStatus::kDone;
  MotionFailure failure = MotionFailure::kNone;
  char reason[192] = {};           // human-readable, fixed size (filled on the control thread)
  int first_tripped_rover = -1;    // core::RoverId as int, -1 if none
  double first_trip_time_s = 0.0;
  std::array<int64_t, core::kRoverCount> trip_tick{{-1, -1}};  // action tick of each rover's trip
  std::array<double, core::kRoverCount> achieved_m{};  // along the motion axis, odometry
  double achieved_angle_rad = 0.0;
  std::array<double, core::kRoverCount> gyro_yaw_change_rad{};  // each rover's gyro heading change
  double start_time_s = 0.0;
  double end_time_s = 0.0;
  std::array<WrenchStats, core::kRoverCount> stats{};
};

/// The outcome of one job of the control thread (a motion, an observation, ...), for its result.
struct JobResult {
  int64_t session_id = 0;
  int64_t seq = 0;
  int8_t kind = 0;         // command_t::KIND_*
  MotionOutcome outcome;
  double wall_duration_s = 0.0;
  int64_t steps = 0;       // physics steps the job took
};

}  // namespace rcc::executive
