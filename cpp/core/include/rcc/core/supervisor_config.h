// Parameters of the supervisor: the alignment state machine of §3.2.1 ([alignment]) and the
// single-beam mission ([mission]). The supervisor is Python; these are declared here, once, so the
// one loader validates them with the rest of RccConfig (the executive carries and ignores them).
//
// Ranges are along the rover's x axis, at the grasp point (Eq. 1: D_x = X - X_D). The rovers'
// arms differ in reach, so the supervisor sets each rover's X_D from one "standoff": the distance
// from the rover's own grasp point (carry pose) to the observed grasp point on the target beam's
// front face, X_D = arm_reach_m (world.srr/srr2k) + standoff_m. M_Y of Eq. 1 is the rover's
// gripper offset (world.<rover>.gripper_offset_y_m).
#pragma once

#include <string>

#include "rcc/core/params.h"

namespace rcc::core {

/// [alignment]: the iterative alignment of §3.2.1 (Fig. 2, Fig. 3).
struct AlignmentConfig {
  /// An iteration whose corrections are all within this ends a phase (§3.2.1: "within 1 cm").
  /// A correction at a grasp point is the planar distance (D_x, D_y) of Eq. 1.
  double tolerance_m = 0.01;
  /// Neither rover sees the target: the team drives forward this far and observes again (§3.2.1).
  double search_step_m = 0.05;
  /// ... at most this many times in a row; then an alignment failure (ours).
  int search_budget_steps = 10;
  /// Iterations allowed per phase before an alignment failure (no convergence; ours).
  int max_iterations = 12;
  /// Turns smaller than this are done as independent drives to each rover's range (§3.2.1: 1°).
  double min_turn_rad = 0.017453292519943295;
  /// Corrections smaller than this are not executed (below what the rovers' odometry resolves;
  /// ours). They still count toward the phase-end test above.
  double min_motion_m = 0.002;
  /// An independent drive (open loop) longer than this drives the part both rovers share as a
  /// team drive under velocity control first, then each rover its own rest: open loop, the sand's
  /// slip walks one rover's heading against the beam, and the rest (a rotation under 1°) adds its
  /// own twist on top, up to ~2 N·m, so the open-loop part must stay short to keep both under the
  /// 4 N·m stop (ours; docs/alignment.md). Shorter shared parts stay open loop.
  double max_open_loop_drive_m = 0.1;
  /// With a beam carried, the largest difference between the two rovers' lateral corrections
  /// (the formation's spacing error along the beam) that still ends a phase. The rigid beam's ends
  /// go where the grippers' midpoint goes, so the tolerance is judged on the average; the
  /// difference is taken up by the two wrists' slides, half each: 15 mm × 2350 N/m = 35 N of F_Y,
  /// under the 44.6 N lateral stop (ours; docs/alignment.md). Phase 2 on the furrowed sand ends
  /// with the two rovers rolled against each other by ~1°: their grippers stand a few mm inside
  /// the beam's grasp points and the lift lowers them further inward along their chassis' z,
  /// 18.8-22.6 mm in all (the 11 of 1,000 Table III trials at seed 3 that failed so before).
  double max_spacing_error_m = 0.03;
  /// With no beam between them (the storage), the largest difference between the two rovers'
  /// Eq. 2 angles to the same beam before each squares up by its own. They approach it together
  /// from one formation, so their headings differ only by the wander of that drive (up to 2.17°
  /// in 30 missions on the default sand, docs/alignment.md); more means a camera is
  /// off (SRR's camera yawed by 0.05 rad read 3.1° apart at seed 7) and each squaring up to its
  /// own view would grip the beam with the two chassis that far apart in heading (ours: 2.5°,
  /// between the two; on this sand the margin is thin).
  double max_heading_difference_rad = 0.04363323129985824;
  /// Attempts per rover per observation before "not visible" (§3.2.1: "repeating observations as
  /// necessary"; ours).
  int observe_repeats = 5;
  /// Phase 1, directly in front of the structure's fiducials: standoff of the observing range.
  /// 1.4 m puts SRR's camera-to-grasp range at 1.9 m and SRR2K's at 2.0 m, beyond the band
  /// (about 0.9-1.6 m) where the carried beam hides the structure's top course from both cameras
  /// (measured with rcc observe; docs/alignment.md).
  double phase1_standoff_m = 1.4;
  /// Phase 1's tolerance (replaces tolerance_m there). At the 1.4 m standoff a rover's own yaw
  /// against the beam moves the grasp-point correction it sees sideways by 1.4 m × the yaw: the
  /// wrists' 0.5° twist after the turns (about 1 N·m) reads as ±12 mm, opposite on the two rovers,
  /// which no team crab removes. Phase 1 only has to bring the team square in front of the
  /// fiducials; the 1 cm of placement is phase 2's, at a 0.12 m standoff where the same twist reads
  /// as ~1 mm (ours; docs/alignment.md).
  double phase1_tolerance_m = 0.02;
  // Phase 2 (the lateral offset for placement) and the stored beam have derived standoffs, not
  // parameters: phase 2 the one at which the arms, extended by mission.place_extension_m, hold
  // the beam's centre line over the course below (place_extension_m - world.beam.width_m / 2);
  // storage the one that puts the grasp points right above the stored beam's centre line in the
  // carry pose (-world.beam.width_m / 2).
  /// The earlier procedure of §4.2 ("previous"): in coarse alignment the team turns by this fixed
  /// angle toward the observed heading instead of by the local angle (the paper gives no value).
  double previous_fixed_turn_rad = 0.08726646259971647;

  template <class V>
  void visit(V& v) {
    v.real("tolerance_m", tolerance_m, {1.0e-4, 0.2}, "m");
    v.real("search_step_m", search_step_m, {0.005, 0.5}, "m");
    v.integer("search_budget_steps", search_budget_steps, {0, 200});
    v.integer("max_iterations", max_iterations, {1, 200});
    v.real("min_turn_rad", min_turn_rad, {0.0, 0.2}, "rad");
    v.real("min_motion_m", min_motion_m, {0.0, 0.05}, "m");
    v.real("max_open_loop_drive_m", max_open_loop_drive_m, {0.0, 20.0}, "m");
    v.real("max_spacing_error_m", max_spacing_error_m, {0.0, 0.2}, "m");
    v.real("max_heading_difference_rad", max_heading_difference_rad, {0.0, 0.5}, "rad");
    v.integer("observe_repeats", observe_repeats, {1, 100});
    v.real("phase1_standoff_m", phase1_standoff_m, {-0.2, 3.0}, "m");
    v.real("phase1_tolerance_m", phase1_tolerance_m, {1.0e-4, 0.2}, "m");
    v.real("previous_fixed_turn_rad", previous_fixed_turn_rad, {0.0, 0.5}, "rad");
  }
};

/// [mission]: the single-beam mission's arm moves and drives between the alignments.
struct MissionConfig {
  /// After gripping, the arms lift the beam this far above the carry pose: clear of the other
  /// stored beams and their supports while the team drives over them (ours).
  double lift_clear_m = 0.1;
  /// The leader's start delay in the mission's carried drives and crabs, s (ours; Tables I and II
  /// keep formation.leader_delay_s, the paper's 2 s). The alignment's sub-degree turns are
  /// independent drives that leave both wrists twisted (±2-3 N·m); a 2 s head start then adds the
  /// follower's V_B·2 s of lead, which tripped 4 N·m in 9 of 1,000 Table III trials (0.5 s: 0).
  double leader_delay_s = 0.5;
  /// The team backs out of the storage this far before transport (ours).
  double back_out_m = 0.3;
  /// Transport ends with the grasp points this far in front of the structure's front face (from
  /// the site map: world.structure and world.storage), where phase 1 starts observing (ours).
  double approach_standoff_m = 1.8;
  /// The arms extend this far to place the beam (Fig. 3, "extend arms to place beam"; ours).
  double place_extension_m = 0.15;
  /// The beam is lowered to this far above its seat (from the observed course below) and released:
  /// it drops the rest, so the arms never press it onto the structure (ours).
  double place_clearance_m = 0.01;
  /// After the vision check the team backs away this far (ours).
  double depart_m = 0.5;
  /// The build's route legs with no beam held (the return round the structure and the reverse
  /// into the rack): drives and crabs at this speed, team turns at it over the turn radius. No
  /// wrist to sense and no formation to keep (ours; the alignments keep control.*.base_speed_cmps).
  double unladen_speed_cmps = 6.0;
  /// Vision check after release: the new top course must be one beam height above the course
  /// observed before placement within this (a beam on its cone tips sits world.beam.cone_height_m
  /// too high), and at the planned lateral offset and range within alignment.tolerance_m.
  double seat_height_tolerance_m = 0.006;
  /// Roles change at run time (§3.2.1): at the start of this mission step the other rover takes
  /// the lead ("never": formation.leader leads throughout).
  std::string leader_swap_at = "never";

  template <class V>
  void visit(V& v) {
    v.real("lift_clear_m", lift_clear_m, {0.0, 0.1}, "m");
    v.real("leader_delay_s", leader_delay_s, {0.0, 10.0}, "s");
    v.real("back_out_m", back_out_m, {0.0, 2.0}, "m");
    v.real("approach_standoff_m", approach_standoff_m, {0.3, 4.0}, "m");
    v.real("place_extension_m", place_extension_m, {-0.05, 0.35}, "m");
    v.real("place_clearance_m", place_clearance_m, {0.0, 0.05}, "m");
    v.real("depart_m", depart_m, {0.0, 3.0}, "m");
    v.real("unladen_speed_cmps", unladen_speed_cmps, {0.2, 50.0}, "cm/s");
    v.real("seat_height_tolerance_m", seat_height_tolerance_m, {0.001, 0.05}, "m");
    v.text("leader_swap_at", leader_swap_at,
           {"never", "storage", "transport", "phase1", "phase2", "place"});
  }
};

}  // namespace rcc::core
