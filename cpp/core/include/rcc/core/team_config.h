// Parameters of the team's motions and of the link between the two rovers (our choices: the
// paper gives none of these numbers).
#pragma once

#include "rcc/core/params.h"

namespace rcc::core {

/// [link]: the simulated inter-rover radio that carries the leader's action and the
/// synchronisation signal (the only thing the rovers share).
struct LinkConfig {
  double latency_s = 0.02;        // one-way delivery delay
  double loss_probability = 0.0;  // each message is lost independently with this probability
  /// The leader repeats its current action every action tick while a motion runs, so a lost
  /// message delays the follower by one tick instead of stranding it.
  /// A rover stops (a latched safety stop, link_silent) when its partner's newest message (the
  /// leader's action, the follower's notice) was sent longer ago than this: 10 action ticks. Ours: a few lost messages are ridden through
  /// (at loss_probability 0.5, ten in a row happen once in ~1000 ticks), an outage is not.
  double silence_timeout_s = 1.0;
  /// The follower's clock against the leader's (the sync instant is the leader's clock):
  /// follower time = t + clock_offset_s + clock_drift_ppm·1e-6·t, t the leader's time.
  double clock_offset_s = 0.0;
  double clock_drift_ppm = 0.0;

  template <class V>
  void visit(V& v) {
    v.real("latency_s", latency_s, {0.0, 5.0}, "s");
    v.real("loss_probability", loss_probability, {0.0, 0.9});
    v.real("silence_timeout_s", silence_timeout_s, {0.05, 60.0}, "s");
    v.real("clock_offset_s", clock_offset_s, {-5.0, 5.0}, "s");
    v.real("clock_drift_ppm", clock_drift_ppm, {-1000.0, 1000.0}, "ppm");
  }
};

/// [motion]: how the rovers execute a motion primitive.
struct MotionConfig {
  /// Acceleration of the commanded speed profile (trapezoid) of drives, crabs and turns.
  double accel_mps2 = 0.05;
  /// Wrench statistics (Tables I, II) start this long after the leader starts moving, and end
  /// when the leader begins to decelerate at the end of the move (§4.1: "after initial settling
  /// time to time robot begins to stop").
  double stats_settle_time_s = 5.0;
  /// Arm moves end when every joint is within this of its target ...
  double arm_tolerance_m = 0.005;
  /// ... or fail after this long.
  double arm_timeout_s = 30.0;
  /// A motion fails when it runs longer than this factor times its nominal duration plus
  /// motion_timeout_margin_s (e.g. a follower that hovers with its leader stopped).
  double motion_timeout_factor = 3.0;
  double motion_timeout_margin_s = 20.0;
  /// SIM_TRUTH at a motion's first and last tick, and every this many action ticks in between
  /// (0: none in between).
  int truth_every_ticks = 1;
  /// Each action tick's wrench batches (RCC_WRENCH_*) and rover status (RCC_ROVER_STATUS_*).
  /// Off, the executive publishes only what answers and warns: acks, results, safety events,
  /// observations, heartbeats and loop status (a campaign whose rows need none of the rest).
  bool telemetry = true;

  template <class V>
  void visit(V& v) {
    v.real("accel_mps2", accel_mps2, {1.0e-3, 5.0}, "m/s^2");
    v.real("stats_settle_time_s", stats_settle_time_s, {0.0, 120.0}, "s");
    v.real("arm_tolerance_m", arm_tolerance_m, {1.0e-4, 0.1}, "m");
    v.real("arm_timeout_s", arm_timeout_s, {0.1, 600.0}, "s");
    v.real("motion_timeout_factor", motion_timeout_factor, {1.0, 100.0});
    v.real("motion_timeout_margin_s", motion_timeout_margin_s, {0.0, 600.0}, "s");
    v.integer("truth_every_ticks", truth_every_ticks, {0, 1000});
    v.flag("telemetry", telemetry);
  }
};

}  // namespace rcc::core
