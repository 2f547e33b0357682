"""Every rule of the alignment state machine (§3.2.1, Fig. 2) from hand-made observations.

Team: SRR on the left with a 0.5 m reach and no gripper offset, SRR2K on the right with a 0.6 m
reach and its gripper 0.15 m left of its centre line, grasp points 1.7 m apart and 0.275 / 0.24 m
above the chassis centres; target standoff 0.1 m, so X_D(SRR) = 0.6 m and X_D(SRR2K) = 0.7 m."""

from __future__ import annotations

import math

import pytest

from rcc_supervisor.alignment import (AlignmentMachine, AlignmentParams, AlignmentTarget, Crab, Drive,
                                      IndependentCrab, IndependentDrive, IndependentTurn, Procedure, RoverGeometry, RoverView, State,
                                      TeamGeometry, Turn, correction, eq2_turn_rad, eq3_turn_rad)
from rcc_supervisor.alignment.geometry import (ROVERS, beam_lateral_error_m, in_team_heading, level_along_up_m,
                                               shortest_drive_m, spacing_error_m)

TEAM = TeamGeometry({"srr": RoverGeometry(0.5, 0.0, 0.275), "srr2k": RoverGeometry(0.6, 0.15, 0.24)}, 1.7)
TARGET = AlignmentTarget("structure", standoff_m=0.1)
PARAMS = AlignmentParams(tolerance_m=0.01, search_step_m=0.05, search_budget_steps=3, max_iterations=4,
                         min_turn_rad=math.radians(1.0), min_motion_m=0.002, max_open_loop_drive_m=0.3,
                         max_spacing_error_m=0.03, max_heading_difference_rad=math.radians(2.0),
                         previous_fixed_turn_rad=math.radians(5.0))


def seen(rover, x, y, heading_deg=0.0, dyt=0.1, z=None, roll_deg=0.0):
    """A valid view whose local heading is heading_deg (left group farther for > 0), of a level
    target beam from a rover rolled by roll_deg (+: about its x axis, its left side up), with the
    target at height z in the rover frame (default: the rover's own grasp height)."""
    h, r = math.radians(heading_deg), math.radians(roll_deg)
    direction = (math.sin(h), math.cos(h) * math.cos(r), -math.cos(h) * math.sin(r))
    z = TEAM.rovers[rover].grasp_height_m if z is None else z
    return RoverView(rover, True, x, y, dyt * math.tan(h), dyt, z, direction)


def blind(rover):
    return RoverView.blind(rover, "out of view")


def machine(procedure=Procedure.DESCRIBED, target=TARGET, params=PARAMS):
    return AlignmentMachine(params, TEAM, target, phase=1, procedure=procedure)


def kinds(decision):
    return [type(a) for a in decision.actions]


# -- Eq. 1-3 and their signs -----------------------------------------------------------------------
def test_eq1_correction_per_rover_uses_its_own_reach_and_gripper_offset():
    assert correction(seen("srr", 0.75, 0.02), TEAM.rovers["srr"], TARGET) == pytest.approx((0.15, 0.02))
    # SRR2K's gripper is 0.15 m left of its centre: seeing the grasp point at Y = +0.15 is aligned
    assert correction(seen("srr2k", 0.70, 0.15), TEAM.rovers["srr2k"], TARGET) == pytest.approx((0.0, 0.0))
    # a lateral offset target puts the gripper that far along the beam's +y from the grasp point
    offset = AlignmentTarget("structure", 0.1, lateral_offset_m=0.1)
    assert correction(seen("srr", 0.6, 0.0), TEAM.rovers["srr"], offset) == pytest.approx((0.0, 0.1))


def view_from_rolled_rover(rover, along_m, drop_m, roll_deg, x):
    """What a rover rolled by roll_deg (+: left side up) sees of a level target beam whose grasp
    point is along_m along the beam (+y) and drop_m below the rover's held grasp point."""
    g, phi = TEAM.rovers[rover], math.radians(roll_deg)
    # the world vector (along the beam, down) in the rolled rover's frame: R_x(phi)^T (0, a, -h)
    y = g.gripper_offset_y_m + along_m * math.cos(phi) - drop_m * math.sin(phi)
    z = g.grasp_height_m - along_m * math.sin(phi) - drop_m * math.cos(phi)
    return seen(rover, x, y, z=z, roll_deg=roll_deg)


@pytest.mark.parametrize("rover", ["srr", "srr2k"])
@pytest.mark.parametrize("roll_deg", [+1.9, -1.9])
def test_eq1_lateral_correction_is_measured_level_on_a_rolled_rover(rover, roll_deg):
    # the held beam 0.38 m above the target, the gripper 4 mm short of it along the beam: the
    # rover-frame Y alone would read 4 mm ∓ 12.6 mm; Eq. 1 measured level reads the 4 mm
    view = view_from_rolled_rover(rover, 0.004, 0.38, roll_deg, x=0.9)
    paper_d_y = view.lateral_y_m - TEAM.rovers[rover].gripper_offset_y_m
    assert abs(paper_d_y - 0.004) > 0.012
    assert correction(view, TEAM.rovers[rover], TARGET)[1] == pytest.approx(0.004, abs=1e-9)


@pytest.mark.parametrize("roll_deg", [+1.9, -1.9])
def test_eq1_for_a_placement_is_where_the_lift_lowers_the_gripper_on_a_rolled_rover(roll_deg):
    # The lift moves along the chassis' z: lowered to 7 cm above the target's point (the beam's
    # height + the clearance), a rolled rover's gripper ends 0.31 m × sin(roll) sideways of where
    # it stood; Eq. 1 for the placement is the along-beam offset from there, in the world.
    phi = math.radians(roll_deg)
    view = view_from_rolled_rover("srr", 0.004, 0.38, roll_deg, x=0.6)
    g = TEAM.rovers["srr"]
    d_y, d_z = view.lateral_y_m - g.gripper_offset_y_m, -0.07   # target - lowered gripper, rover frame
    world_along = math.cos(phi) * d_y - math.sin(phi) * d_z     # R_x(phi) applied, its y part
    place = AlignmentTarget("structure", 0.1, held_above_target_m=0.07)
    assert correction(view, g, place)[1] == pytest.approx(world_along, abs=1e-9)
    assert abs(world_along - 0.004) > 0.009   # not the carry pose's level offset
    assert correction(view, g, AlignmentTarget("storage", 0.1, held_above_target_m=0.0))[1] == \
        pytest.approx(math.cos(phi) * d_y, abs=1e-9)


@pytest.mark.parametrize("roll_deg", [+2.0, -2.0])
def test_a_course_seated_on_top_rises_one_beam_height_measured_level_on_a_rolled_rover(roll_deg):
    # The vision check after release (mission verify): the new course sits 0.1 m along and 6 cm
    # above the one seen before. In the rover frame the rise reads 6 cm ∓ 0.1 m × sin 2° (3.5 mm,
    # past the 6 mm seat tolerance with the furrows' 1-2° of roll); measured level it is 6 cm.
    before = view_from_rolled_rover("srr", 0.004, 0.38, roll_deg, x=0.6)
    after = view_from_rolled_rover("srr", 0.104, 0.32, roll_deg, x=0.6)
    assert abs((after.height_z_m - before.height_z_m) - 0.06) > 0.003
    (along, up), (along0, up0) = level_along_up_m(after), level_along_up_m(before)
    assert (along - along0, up - up0) == (pytest.approx(0.1, abs=1e-12), pytest.approx(0.06, abs=1e-12))
    with pytest.raises(ValueError, match="does not see"):
        level_along_up_m(blind("srr"))


def test_fine_aligns_two_rovers_rolled_differently_whose_grippers_agree():
    # phase 2 on a rough pit: SRR rolled -1.9 deg, SRR2K +0.3, both grippers 3 mm from their
    # targets; in the rover frame SRR would read 15.6 mm (beyond the 1 cm tolerance) and SRR2K 1 mm
    views = {"srr": view_from_rolled_rover("srr", 0.003, 0.38, -1.9, x=0.6),
             "srr2k": view_from_rolled_rover("srr2k", 0.003, 0.38, +0.3, x=0.7)}
    rover_frame = [views[r].lateral_y_m - TEAM.rovers[r].gripper_offset_y_m for r in ("srr", "srr2k")]
    assert abs(rover_frame[0] - rover_frame[1]) > 0.014
    d = machine().decide(views, "srr")
    assert d.aligned, d.reason


def test_views_reject_a_direction_that_is_not_the_target_beams_unit_axis():
    for direction in [(0.0, -1.0, 0.0), (math.nan, 1.0, 0.0), (0.0, 2.0, 0.0), (1.0, 0.0, 0.0)]:
        with pytest.raises(ValueError, match="direction"):
            RoverView("srr", True, 0.9, 0.0, 0.0, 0.1, 0.1, direction)
    with pytest.raises(ValueError, match="height_z_m"):
        RoverView("srr", True, 0.9, 0.0, 0.0, 0.1, math.nan, (0.0, 1.0, 0.0))


def test_eq2_turns_against_the_local_heading():
    # left group farther (structure turned clockwise in view): turn clockwise (negative)
    assert eq2_turn_rad(seen("srr", 1.0, 0.0, heading_deg=+3.0)) == pytest.approx(math.radians(-3.0))
    assert eq2_turn_rad(seen("srr", 1.0, 0.0, heading_deg=-2.0)) == pytest.approx(math.radians(+2.0))


def test_eq3_turns_the_farther_rover_forward():
    # left rover 5 cm farther than the right: clockwise turn (the left end moves forward)
    assert eq3_turn_rad(0.05, 0.0, 1.7) == pytest.approx(-math.atan2(0.05, 1.7))
    assert eq3_turn_rad(0.0, 0.05, 1.7) == pytest.approx(+math.atan2(0.05, 1.7))
    assert eq3_turn_rad(0.02, 0.02, 1.7) == 0.0


def test_shortest_drive_never_overshoots():
    assert shortest_drive_m([0.10, 0.04]) == pytest.approx(0.04)
    assert shortest_drive_m([-0.10, -0.04]) == pytest.approx(-0.04)
    assert shortest_drive_m([0.10, -0.04]) == 0.0


# -- search -------------------------------------------------------------------------------------------
def test_neither_sees_drives_forward_five_cm_until_the_budget_is_spent():
    m = machine()
    for step in range(1, PARAMS.search_budget_steps + 1):
        d = m.decide({"srr": blind("srr"), "srr2k": blind("srr2k")}, "srr")
        assert d.state is State.SEARCH and d.actions == (Drive(0.05),) and d.search_steps == step
    d = m.decide({"srr": blind("srr"), "srr2k": blind("srr2k")}, "srr")
    assert d.failed and "search budget" in d.reason and d.actions == ()


def test_search_budget_restarts_once_the_target_is_seen():
    m = machine()
    m.decide({"srr": blind("srr"), "srr2k": blind("srr2k")}, "srr")
    m.decide({"srr": seen("srr", 0.9, 0.0), "srr2k": blind("srr2k")}, "srr")
    assert m.search_steps == 0
    for _ in range(PARAMS.search_budget_steps):
        assert m.decide({"srr": blind("srr"), "srr2k": blind("srr2k")}, "srr").state is State.SEARCH


def test_previous_procedure_fails_when_both_lose_sight():
    d = machine(Procedure.PREVIOUS).decide({"srr": blind("srr"), "srr2k": blind("srr2k")}, "srr")
    assert d.failed and "operator" in d.reason


# -- coarse -----------------------------------------------------------------------------------------
@pytest.mark.parametrize("observer", ["srr", "srr2k"])
def test_coarse_from_either_rover_crabs_drives_and_turns_from_its_local_angle(observer):
    other = "srr2k" if observer == "srr" else "srr"
    y = -0.03 + TEAM.rovers[observer].gripper_offset_y_m
    x = TARGET.desired_range_m(TEAM.rovers[observer]) + 0.2
    d = machine().decide({observer: seen(observer, x, y, heading_deg=4.0), other: blind(other)}, "srr")
    assert d.state is State.COARSE
    assert d.actions == (Crab(pytest.approx(-0.03)), Drive(pytest.approx(0.2)), Turn(pytest.approx(math.radians(-4.0))))
    assert set(d.corrections) == {observer}


def test_coarse_previous_procedure_turns_a_fixed_angle_toward_the_heading():
    d = machine(Procedure.PREVIOUS).decide({"srr": seen("srr", 0.8, 0.0, heading_deg=2.0), "srr2k": blind("srr2k")}, "srr")
    assert d.actions[-1] == Turn(pytest.approx(math.radians(-5.0)))


def test_coarse_turn_under_one_degree_is_not_made():
    d = machine().decide({"srr": seen("srr", 0.8, 0.0, heading_deg=0.5), "srr2k": blind("srr2k")}, "srr")
    assert kinds(d) == [Drive]


# -- fine ----------------------------------------------------------------------------------------------
def test_fine_crabs_the_average_drives_the_shorter_range_and_turns_by_eq3():
    views = {"srr": seen("srr", 0.6 + 0.10, 0.02), "srr2k": seen("srr2k", 0.7 + 0.04, 0.15 + 0.04)}
    d = machine().decide(views, "srr")
    assert d.state is State.FINE
    crab, drive, turn = d.actions
    assert crab == Crab(pytest.approx(0.03))                 # (0.02 + 0.04) / 2
    assert drive == Drive(pytest.approx(0.04))               # the shorter of 0.10 and 0.04
    assert turn == Turn(pytest.approx(math.atan2(0.04 - 0.10, 1.7)))  # left farther: clockwise


def test_fine_right_after_a_coarse_step_turns_by_the_average_local_angle():
    m = machine()
    m.decide({"srr": seen("srr", 1.0, 0.0, heading_deg=6.0), "srr2k": blind("srr2k")}, "srr")
    views = {"srr": seen("srr", 0.7, 0.0, heading_deg=3.0), "srr2k": seen("srr2k", 0.75, 0.15, heading_deg=5.0)}
    d = m.decide(views, "srr")
    assert d.actions[-1] == Turn(pytest.approx(math.radians(-4.0)))
    assert "average of both local angles" in d.reason
    # the exception holds for one step only: the next both-see step uses Eq. 3 again
    d = m.decide(views, "srr")
    assert d.actions[-1] == Turn(pytest.approx(math.atan2(0.05 - 0.10, 1.7)))


def test_fine_turn_under_one_degree_drives_the_shared_range_in_formation_then_each_rest():
    views = {"srr": seen("srr", 0.6 + 0.530, 0.0), "srr2k": seen("srr2k", 0.7 + 0.520, 0.15)}
    d = machine().decide(views, "srr")       # atan2(0.01, 1.7) = 0.34 deg < 1 deg
    # 0.52 m both need (> max_open_loop_drive_m): a team drive (velocity control); the 1 cm only
    # srr needs: open loop
    assert d.actions == (Drive(pytest.approx(0.520)), IndependentDrive(pytest.approx(0.010), pytest.approx(0.0)))


def test_fine_turn_under_one_degree_becomes_independent_drives_to_each_short_range():
    views = {"srr": seen("srr", 0.6 + 0.030, 0.0), "srr2k": seen("srr2k", 0.7 + 0.020, 0.15)}
    d = machine().decide(views, "srr")       # atan2(0.01, 1.7) = 0.34 deg < 1 deg; 2 cm shared
    assert d.actions == (IndependentDrive(pytest.approx(0.030), pytest.approx(0.020)),)


def test_fine_turn_under_one_degree_with_ranges_of_opposite_sign_is_independent_drives_only():
    views = {"srr": seen("srr", 0.6 + 0.015, 0.0), "srr2k": seen("srr2k", 0.7 - 0.012, 0.15)}
    d = machine().decide(views, "srr")       # atan2(-0.027, 1.7) = -0.91 deg: no shared range
    assert d.actions == (IndependentDrive(pytest.approx(0.015), pytest.approx(-0.012)),)


def test_corrections_within_tolerance_end_the_phase():
    views = {"srr": seen("srr", 0.6 + 0.005, 0.004), "srr2k": seen("srr2k", 0.7 - 0.006, 0.15 + 0.005)}
    d = machine().decide(views, "srr")
    assert d.aligned and d.actions == ()
    with pytest.raises(RuntimeError):
        machine_after = machine()
        machine_after.decide(views, "srr")
        machine_after.decide(views, "srr")


def test_a_correction_just_beyond_tolerance_is_still_made():
    # 8 mm along and 8 mm across: 11.3 mm from the goal, beyond 1 cm
    views = {"srr": seen("srr", 0.608, 0.008), "srr2k": seen("srr2k", 0.7, 0.15)}
    d = machine().decide(views, "srr")
    assert d.state is State.FINE and d.actions


def test_an_average_crab_under_the_smallest_motion_is_made_when_it_lowers_the_largest_correction():
    # Lateral corrections -10.4 and +6.5 mm (a campaign's table3 trial 22): their average, -1.95 mm,
    # is under min_motion_m; not driven, neither rover would ever come within 1 cm. A 2 mm crab
    # leaves -8.4 and +8.5 mm.
    views = {"srr": seen("srr", 0.6, -0.0104), "srr2k": seen("srr2k", 0.7, 0.15 + 0.0065)}
    d = machine().decide(views, "srr")
    assert d.state is State.FINE and d.actions == (Crab(pytest.approx(-0.002)),)


def test_a_step_where_no_motion_lowers_the_largest_correction_fails_at_once_and_says_why():
    # -10.4 and +10.0 mm: the average (-0.2 mm) is not worth a crab and a 2 mm crab makes srr2k's
    # correction worse; every range is within a millimetre.
    views = {"srr": seen("srr", 0.6005, -0.0104), "srr2k": seen("srr2k", 0.7, 0.15 + 0.010)}
    d = machine().decide(views, "srr")
    assert d.failed and d.actions == ()
    assert "no team motion reduces the largest correction (10.4 mm" in d.reason
    assert "differ by 20.4 mm" in d.reason


# -- free rovers (no beam between the grippers): each aligns by itself ----------------------------------
FREE = AlignmentTarget("storage", standoff_m=0.1, free_rovers=True)


def test_free_rovers_first_square_up_each_by_its_own_eq2_angle():
    # srr turned 1.0 deg (its gripper swings 0.5 m x 17 mrad = 8.7 mm), srr2k 0.15 deg (0.6 m x
    # 2.6 mrad = 1.6 mm, under min_motion_m: left alone); corrections come after, observed again
    views = {"srr": seen("srr", 0.6 + 0.2, 0.01, heading_deg=1.0), "srr2k": seen("srr2k", 0.7 + 0.2, 0.15, heading_deg=0.15)}
    d = machine(target=FREE).decide(views, "srr")
    assert d.state is State.FINE
    assert d.actions == (IndependentTurn(pytest.approx(math.radians(-1.0)), 0.0),)  # Eq. 2 sign
    assert "its own Eq. 2 angle" in d.reason


def test_free_rovers_whose_eq2_angles_disagree_beyond_an_approach_in_formation_fail_and_say_so():
    # 2.5 deg apart, more than max_heading_difference_rad (2 deg): a camera is off; squaring each
    # up to its own view would grip the beam with the two chassis 2.5 deg apart
    views = {"srr": seen("srr", 0.8, 0.0, heading_deg=1.5), "srr2k": seen("srr2k", 0.9, 0.15, heading_deg=-1.0)}
    d = machine(target=FREE).decide(views, "srr")
    assert d.failed and d.actions == ()
    assert d.reason.startswith("heading disagreement") and "differ by 2.50 deg" in d.reason
    # 1.9 deg apart: the approach's wander, squared up
    views["srr2k"] = seen("srr2k", 0.9, 0.15, heading_deg=-0.4)
    assert machine(target=FREE).decide(views, "srr").actions[0] == IndependentTurn(
        pytest.approx(math.radians(-1.5)), pytest.approx(math.radians(0.4)))


def test_free_rovers_within_tolerance_but_not_square_are_not_aligned():
    views = {"srr": seen("srr", 0.6, 0.0, heading_deg=-0.5), "srr2k": seen("srr2k", 0.7, 0.15)}
    d = machine(target=FREE).decide(views, "srr")   # 0.5 m x 8.7 mrad = 4.4 mm
    assert d.actions == (IndependentTurn(pytest.approx(math.radians(0.5)), 0.0),)
    assert machine(target=TARGET).decide(views, "srr").aligned  # a held beam: judged on range and offset alone


def test_square_free_rovers_each_crab_their_own_offset_and_drive_their_own_range():
    # -10.4 and +10.0 mm across (the case a tied team cannot mend, above), 0.97 and 0.95 m along
    views = {"srr": seen("srr", 0.6 + 0.97, -0.0104), "srr2k": seen("srr2k", 0.7 + 0.95, 0.15 + 0.010)}
    d = machine(target=FREE).decide(views, "srr")
    assert d.actions == (IndependentCrab(pytest.approx(-0.0104), pytest.approx(0.010)),
                         IndependentDrive(pytest.approx(0.97), pytest.approx(0.95)))
    assert "each rover crabs its own lateral offset and drives its own range" in d.reason


def test_square_free_rovers_within_tolerance_are_aligned():
    views = {"srr": seen("srr", 0.6 + 0.004, -0.003), "srr2k": seen("srr2k", 0.7 - 0.002, 0.15 + 0.006)}
    assert machine(target=FREE).decide(views, "srr").aligned


# -- a carried beam: its ends go where the grippers' midpoint goes -------------------------------------
CARRIED = AlignmentTarget("structure", standoff_m=0.1, lateral_offset_m=0.1, carries_beam=True)


def test_spacing_error_is_positive_when_the_grippers_stand_closer_than_the_grasp_points():
    # SRR (left, +y) must move left and SRR2K right: the grippers are 22 mm too close together
    assert spacing_error_m({"srr": (0.0, +0.011), "srr2k": (0.0, -0.011)}, "srr", "srr2k") == pytest.approx(0.022)
    assert spacing_error_m({"srr": (0.0, -0.011), "srr2k": (0.0, +0.011)}, "srr", "srr2k") == pytest.approx(-0.022)
    assert beam_lateral_error_m({"srr": (0.0, +0.011), "srr2k": (0.0, -0.007)}) == pytest.approx(0.002)


@pytest.mark.parametrize("sign", [+1, -1])
def test_a_carried_beam_whose_rovers_disagree_by_its_spacing_error_is_aligned(sign):
    # Phase 2 on furrowed sand (Table III, seed 3, trial 42): the rovers rolled -0.87 and +0.97 deg
    # read +11.0 and -11.1 mm, the lift lowering each gripper 5 mm inward; the beam's ends truly
    # 1.4 mm from their marks. Judged per rover, no crab brings both within 1 cm.
    views = {"srr": seen("srr", 0.6, -0.1 + sign * 0.0110), "srr2k": seen("srr2k", 0.7, 0.05 - sign * 0.0111)}
    d = AlignmentMachine(PARAMS, TEAM, CARRIED, phase=2).decide(views, "srr")
    assert d.aligned and d.actions == () and "carried beam" in d.reason
    loose = AlignmentTarget("structure", standoff_m=0.1, lateral_offset_m=0.1)
    assert AlignmentMachine(PARAMS, TEAM, loose, phase=2).decide(views, "srr").failed


def test_a_carried_beam_crabs_by_the_average_and_judges_the_tolerance_on_it():
    # +20 and 0 mm: the beam's ends 10 mm off (at the edge), the spacing 20 mm; a 1 cm crab
    views = {"srr": seen("srr", 0.6, -0.1 + 0.0205), "srr2k": seen("srr2k", 0.7, 0.05 + 0.0005)}
    d = AlignmentMachine(PARAMS, TEAM, CARRIED, phase=2).decide(views, "srr")
    assert d.state is State.FINE and d.actions == (Crab(pytest.approx(0.0105)),)
    after = {"srr": seen("srr", 0.6, -0.1 + 0.010), "srr2k": seen("srr2k", 0.7, 0.05 - 0.010)}
    assert AlignmentMachine(PARAMS, TEAM, CARRIED, phase=2).decide(after, "srr").aligned


def test_a_carried_beam_beyond_the_slides_spacing_fails_at_once_and_names_it():
    # the beam's ends on their marks, the grippers 36 mm too close: more than the slides take up
    views = {"srr": seen("srr", 0.6, -0.1 + 0.018), "srr2k": seen("srr2k", 0.7, 0.05 - 0.018)}
    d = AlignmentMachine(PARAMS, TEAM, CARRIED, phase=2).decide(views, "srr")
    assert d.failed and d.actions == ()
    assert "formation spacing error" in d.reason and "differ by 36.0 mm" in d.reason
    assert "30 mm the wrists' slides take up" in d.reason


def test_a_target_with_its_own_tolerance_ends_the_phase_by_it():
    # Lateral corrections of -11.6 and +12.5 mm with both chassis square to the target: within a
    # target's own 2 cm (phase 1's), beyond the default 1 cm.
    views = {"srr": seen("srr", 0.6, -0.0116), "srr2k": seen("srr2k", 0.7, 0.15 + 0.0125)}
    far = AlignmentTarget("structure", standoff_m=0.1, tolerance_m=0.02)
    assert AlignmentMachine(PARAMS, TEAM, far, phase=1).decide(views, "srr").aligned
    assert machine().decide(views, "srr").failed   # 1 cm: no crab brings both within it


PHASE1 = AlignmentTarget("structure", standoff_m=1.4, tolerance_m=0.02)   # X_D = 1.9 / 2.0 m


def trial_706(sign=+1):
    """Table III trial 706's last phase-1 view (seed 3, replayed): lateral corrections -21.1 and
    +20.2 mm 1.4 m from the target, the chassis at +0.43 and -0.58 deg (sign=-1: twisted the
    other way) against it under the held beam."""
    return {"srr": seen("srr", 1.901, -0.0211, heading_deg=sign * 0.43),
            "srr2k": seen("srr2k", 2.000, 0.15 + 0.0202, heading_deg=sign * -0.58)}


def test_with_a_beam_held_each_lateral_correction_is_read_along_the_teams_mean_heading():
    # delta = +/-0.505 deg against the mean (-0.075 deg), 1.401 / 1.400 m ahead of each gripper:
    # D_y' = D_y cos(delta) + ahead sin(delta)
    views = trial_706()
    raw = {r: correction(views[r], TEAM.rovers[r], PHASE1) for r in ROVERS}
    read = in_team_heading(views, TEAM, raw)
    delta = math.radians(0.505)
    assert read["srr"] == pytest.approx((0.001, -0.0211 * math.cos(delta) + 1.401 * math.sin(delta)), abs=1e-9)
    assert read["srr2k"] == pytest.approx((0.0, 0.0202 * math.cos(delta) - 1.400 * math.sin(delta)), abs=1e-9)
    assert read["srr"][1] == pytest.approx(-0.0088, abs=1e-4) and read["srr2k"][1] == pytest.approx(0.0079, abs=1e-4)


def test_a_twist_both_chassis_share_stays_in_the_lateral_corrections():
    # the team drives along its mean heading: a yaw both share is the crab the next drive keeps
    views = {"srr": seen("srr", 1.90, -0.004, heading_deg=0.8), "srr2k": seen("srr2k", 2.0, 0.15 - 0.004, heading_deg=0.8)}
    raw = {r: correction(views[r], TEAM.rovers[r], PHASE1) for r in ROVERS}
    read = in_team_heading(views, TEAM, raw)
    for r in ROVERS:
        assert read[r] == pytest.approx(raw[r], abs=1e-12)


def test_phase_one_with_the_chassis_twisted_apart_under_the_beam_is_aligned():
    # Judged in each chassis' own frame the two corrections were 41 mm apart and no team crab
    # mends that (this trial failed "no team motion reduces the largest correction"); along the
    # team's heading they are -8.8 and +7.9 mm, within phase 1's 2 cm.
    d = AlignmentMachine(PARAMS, TEAM, PHASE1, phase=1).decide(trial_706(), "srr")
    assert d.aligned and d.corrections["srr"][1] == pytest.approx(-0.0088, abs=1e-4)
    # twisted the other way the same rover-frame readings mean grippers 65 mm apart: not aligned
    other = AlignmentMachine(PARAMS, TEAM, PHASE1, phase=1).decide(trial_706(sign=-1), "srr")
    assert not other.aligned and other.corrections["srr"][1] == pytest.approx(-0.0334, abs=1e-4)


def test_free_rovers_keep_their_own_frames():
    # at the storage each rover turns square by itself (no beam carries them along one line)
    free = AlignmentTarget("storage", standoff_m=1.4, tolerance_m=0.02, free_rovers=True)
    d = AlignmentMachine(PARAMS, TEAM, free, phase=1).decide(trial_706(), "srr")
    assert d.corrections["srr"] == pytest.approx(correction(trial_706()["srr"], TEAM.rovers["srr"], free), abs=1e-12)


def test_phase_two_aligns_to_the_lateral_offset():
    phase2 = AlignmentTarget("structure", 0.1, lateral_offset_m=0.1)
    aligned_in_front = {"srr": seen("srr", 0.6, 0.0), "srr2k": seen("srr2k", 0.7, 0.15)}
    assert machine().decide(aligned_in_front, "srr").aligned
    d = AlignmentMachine(PARAMS, TEAM, phase2, phase=2).decide(aligned_in_front, "srr")
    assert d.phase == 2 and d.actions == (Crab(pytest.approx(0.1)),)
    at_offset = {"srr": seen("srr", 0.6, -0.1), "srr2k": seen("srr2k", 0.7, 0.05)}
    assert AlignmentMachine(PARAMS, TEAM, phase2, phase=2).decide(at_offset, "srr").aligned


# -- roles and failures ---------------------------------------------------------------------------------
def test_the_current_leader_selects_and_may_change_between_decisions():
    m = machine()
    views = {"srr": seen("srr", 0.9, 0.0), "srr2k": blind("srr2k")}
    assert m.decide(views, "srr").leader == "srr"
    d = m.decide(views, "srr2k")
    assert d.leader == "srr2k" and "shared with the leader srr2k" in d.reason
    assert d.actions == (Drive(pytest.approx(0.3)),)   # the same data gives the same action
    with pytest.raises(ValueError):
        m.decide(views, "rover3")


def test_no_convergence_within_the_iteration_limit_is_an_alignment_failure():
    m = machine()
    views = {"srr": seen("srr", 0.9, 0.0), "srr2k": seen("srr2k", 1.0, 0.15)}
    for _ in range(PARAMS.max_iterations):
        assert m.decide(views, "srr").state is State.FINE
    d = m.decide(views, "srr")
    assert d.failed and "no convergence" in d.reason


def test_views_must_name_both_rovers_and_be_finite_when_valid():
    with pytest.raises(ValueError):
        machine().decide({"srr": seen("srr", 0.9, 0.0)}, "srr")
    with pytest.raises(ValueError):
        RoverView("srr", True, math.nan, 0.0, 0.0, 0.1)
    with pytest.raises(ValueError):
        RoverView("srr3", False)
