// The action tick of a running motion (§3.2.2), every ft_samples_per_action F/T samples:
//
//   1. the inter-rover link exchange: the leader sends its action (stamped with the tick's time
//      and whether it has stopped on a failure), the follower its notice (whether it has
//      stopped, stamped with its own clock: link.clock_offset_s + link.clock_drift_ppm); an
//      injected link fault loses both. The leader then hears the newest notice delivered.
//   2. each stack's tick, SRR first: its odometry; what it received (the leader its own action,
//      the follower the newest delivered one); the partner's stop, or (leader) the follower's
//      silence, trips it; its motion executor runs on its own clock and commands its wheels
//      unless it has tripped; its rover status goes to telemetry (motion.telemetry), its
//      averaged wrench closes the tick's statistics, and its rest count (measured speed below
//      2 mm/s) advances or restarts.
//   3. the leader reports done (reached its target, not tripped); the first tick of its
//      deceleration is kept (the statistics window's end); each rover is done when it has
//      finished, or, once either rover has tripped, when it has been at rest for 10 ticks (the
//      other rover is never told: the beam stopped it).
//
// RT safe: no allocation, no blocking.
#pragma once

#include <cstdint>

#include "rcc/config/rcc_config.h"
#include "rcc/core/fault_schedule.h"
#include "rcc/executive/inter_rover_link.h"
#include "rcc/executive/motion_state.h"
#include "rcc/executive/team.h"
#include "rcc/executive/wrench_statistics.h"

namespace rcc::executive {

/// The inter-rover radio, both directions.
struct TeamRadio {
  InterRoverLink& to_follower;
  FollowerNoticeLink& to_leader;
};

class ActionTick {
 public:
  static constexpr double kRestSpeedMps = 0.002;
  static constexpr int kRestTicks = 10;

  /// Reads the follower's clock (link), Eq. 5's lever arm (control) and motion.telemetry.
  explicit ActionTick(const config::RccConfig& config);

  /// The tick at simulated time now_s, the world's `tick`th, of the motion in `motion`.
  void run(Team& team, TeamRadio& radio, core::FaultSchedule& faults, core::RoverId leader,
           double now_s, int64_t tick, WrenchStatistics& statistics, MotionState& motion) const noexcept;

  /// The follower's clock at simulated time now_s.
  double follower_clock_s(double now_s) const noexcept;

 private:
  /// What the leader heard from the follower this tick (nullptr: nothing of this motion).
  struct Heard {
    const FollowerNotice* notice;
    double follower_clock_s;
  };
  void exchange(Team& team, TeamRadio& radio, core::FaultSchedule& faults, core::RoverId leader,
                double now_s, TeamAction& action, Heard& heard) const noexcept;
  void rover_tick(Team& team, TeamRadio& radio, RoverStack& stack, double now_s, int64_t tick,
                  const Heard& heard, WrenchStatistics& statistics, MotionState& motion) const noexcept;
  static void judge_done(const Team& team, MotionState& motion) noexcept;

  double clock_offset_s_;
  double clock_drift_ppm_;
  double lever_arm_m_;
  bool publish_statuses_;
};

}  // namespace rcc::executive
