// Gains and limits of the formation steering law (formation_steering.h), [control.steering].
//
// The paper gives none: its steering against off-axis formation error is future work (§3.2.2,
// §5). Every value here is ours, tuned on world seeds 1-6 (10 m carried drives and ±90° team
// turns, tools/formation_trials.py) and judged on other seeds (docs/steering.md). Angles in rad,
// curvatures in 1/m, forces in N, torques in N·m; "per tick" is per action tick (10 Hz).
#pragma once

#include <string>
#include <string_view>

namespace rcc::core {

/// One steering channel: a PI on a formation error whose output (an angle in rad or a curvature
/// in 1/m) is clamped to ±max and slewed by at most max_step per action tick.
struct SteeringChannelConfig {
  double kp = 0.0;           // output per unit of error
  double ki = 0.0;           // output per unit of accumulated error (a plain sum over ticks)
  double integral_max = 0.0; // |ΣE| limit, unit of error × ticks
  double max = 0.0;          // |output| limit
  double max_step = 0.0;     // output change per action tick
  std::string_view error_unit = "N";     // names the units in the schema and in messages
  std::string_view output_unit = "rad";

  template <class V>
  void visit(V& v) {
    const std::string error(error_unit), output(output_unit);
    v.real("kp", kp, {0.0, 100.0}, output + "/" + error);
    v.real("ki", ki, {0.0, 10.0}, output + "/" + error + " per tick");
    v.real("integral_max", integral_max, {0.0, 1.0e4}, error + "·tick");
    v.real("max", max, {0.0, 1.0}, output);
    v.real("max_step", max_step, {1.0e-6, 1.0}, output + " per tick");
  }
};

/// [control.steering.settle]: after a team turn under the steering law, the leader at rest, the
/// follower's own move against the along-arc and spacing errors (formation_settle.h).
struct SettleConfig {
  double duration_max_s = 8.0;          // s; 0: the turn ends with the leader (no settle)
  double min_turn_rad = 0.5235987755982988;  // rad (30°): smaller team turns end with the leader
  double along_gain_mps_per_nm = 0.02;  // m/s per N·m of E_A
  double max_speed_mps = 0.01;          // |v_x| limit, m/s
  double along_deadband_nm = 0.03;      // |E_A| within it for hold_ticks ticks: settled
  double spacing_gain_mps_per_n = 8.5e-4;  // m/s per N of E_S = F_Y − F_Y0
  double spacing_deadband_n = 1.0;      // |E_S| within it (and |E_A| within its own): settled
  int hold_ticks = 3;                   // action ticks in a row

  template <class V>
  void visit(V& v) {
    v.real("duration_max_s", duration_max_s, {0.0, 60.0}, "s");
    v.real("min_turn_rad", min_turn_rad, {0.0, 3.141592653589793}, "rad");
    v.real("along_gain_mps_per_nm", along_gain_mps_per_nm, {0.0, 1.0}, "m/s per N·m");
    v.real("max_speed_mps", max_speed_mps, {0.0, 0.1}, "m/s");
    v.real("along_deadband_nm", along_deadband_nm, {0.0, 1.0}, "N·m");
    v.real("spacing_gain_mps_per_n", spacing_gain_mps_per_n, {0.0, 0.01}, "m/s per N");
    v.real("spacing_deadband_n", spacing_deadband_n, {0.0, 20.0}, "N");
    v.integer("hold_ticks", hold_ticks, {1, 100});
  }
};

/// [control.steering.leader_pace]: the leader of a steered drive or team turn slows while its own
/// wrist is loaded (leader_pace.h).
struct LeaderPaceConfig {
  double start_nm = 0.5;       // N·m of |E_D,L| below which the leader runs its profile
  double span_nm = 0.75;       // N·m over start_nm at which it reaches min_fraction
  double min_fraction = 0.2;   // the slowest, as a fraction of its profile speed

  template <class V>
  void visit(V& v) {
    v.real("start_nm", start_nm, {0.0, 4.0}, "N·m");
    v.real("span_nm", span_nm, {1.0e-3, 4.0}, "N·m");
    v.real("min_fraction", min_fraction, {0.01, 1.0}, "fraction of the profile speed");
  }
};

/// [control.steering]: the follower's corrections across the motion, and the leader's pace.
struct SteeringConfig {
  /// Spacing, drives and turns: a crab angle (rad) against E_S = F_Y − F_Y0 (N).
  SteeringChannelConfig spacing{0.02, 0.002, 25.0, 0.3, 0.01, "N", "rad"};
  /// Along track, crabs: a drive angle (rad) against E_A = (E_D,F + E_D,L)/2 (N·m, Eq. 5).
  SteeringChannelConfig along_crab{0.15, 0.015, 3.0, 0.05, 0.01, "N·m", "rad"};
  /// Along the arc, turns: a drive angle (rad) against E_A (N·m).
  SteeringChannelConfig along_turn{0.3, 0.03, 3.0, 0.35, 0.01, "N·m", "rad"};
  /// Heading, every formation motion: a curvature (1/m) against E_H = E_D,L − E_D,F (N·m).
  SteeringChannelConfig heading{0.15, 0.01, 3.0, 0.3, 0.05, "N·m", "1/m"};
  /// Heading hold, crabs, both rovers: a curvature (1/m) against the gyro heading's change
  /// since the crab began (rad, crab_heading_hold.h).
  SteeringChannelConfig crab_heading{30.0, 1.0, 0.5, 0.5, 0.05, "rad", "1/m"};
  /// After a team turn: the follower's settle against the along-arc error.
  SettleConfig settle;
  /// The leader's pace against its own wrist's load.
  LeaderPaceConfig leader_pace;
  /// A drive's speed law (Eq. 4) on E_A = (E_D,F + E_D,L)/2 of both wrists, not E_D,F alone.
  bool drive_along_both_wrists = true;

  template <class V>
  void visit(V& v) {
    v.section("spacing", spacing);
    v.section("along_crab", along_crab);
    v.section("along_turn", along_turn);
    v.section("heading", heading);
    v.section("crab_heading", crab_heading);
    v.section("settle", settle);
    v.section("leader_pace", leader_pace);
    v.flag("drive_along_both_wrists", drive_along_both_wrists);
  }
};

}  // namespace rcc::core
