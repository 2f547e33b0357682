"""The vision check after release (rcc_supervisor/mission/seat_check.py): the new course must
have risen one beam height and sit at the planned offset, measured level on a rolled rover."""

from __future__ import annotations

import math

import pytest

from rcc_supervisor.alignment import RoverView
from rcc_supervisor.mission.seat_check import seat_check

BEAM_HEIGHT_M, OFFSET_M, SEAT_TOL_M, CAPTURE_TOL_M = 0.06, 0.1, 0.006, 0.01


def view(rover, along_m, up_m, roll_deg, x=0.62):
    """What a rover rolled by roll_deg (+: left side up) sees of a level course whose grasp point
    is along_m along it (+y) and up_m above the rover's origin, in the world's level frame."""
    phi = math.radians(roll_deg)
    y = along_m * math.cos(phi) + up_m * math.sin(phi)     # R_x(phi)^T (0, along, up)
    z = -along_m * math.sin(phi) + up_m * math.cos(phi)
    return RoverView(rover, True, x, y, 0.0, 0.1, z, (0.0, math.cos(phi), -math.sin(phi)))


def check(before, after):
    return seat_check(before, after, BEAM_HEIGHT_M, OFFSET_M, SEAT_TOL_M, CAPTURE_TOL_M)


@pytest.mark.parametrize("roll_deg", [+4.0, -4.0])
def test_a_seated_course_passes_on_a_rolled_rover_where_the_rover_frame_would_not(roll_deg):
    # On the furrowed pit (Table III, seed 3, trial 776) SRR rolled +3.5 deg read 5.2 cm of rise
    # in its own frame, the beam seated by truth. At 4 deg the rover frame misreads the rise by
    # 0.1 m x sin 4 deg ~ 7 mm either way, past the 6 mm tolerance; measured level it is exact.
    before = {"srr": view("srr", -0.088, 0.03, roll_deg), "srr2k": view("srr2k", 0.042, 0.03, 0.0)}
    after = {"srr": view("srr", 0.012, 0.09, roll_deg), "srr2k": view("srr2k", 0.142, 0.09, 0.0)}
    rover_frame_rise = after["srr"].height_z_m - before["srr"].height_z_m
    assert abs(rover_frame_rise - BEAM_HEIGHT_M) > SEAT_TOL_M
    checks, problems = check(before, after)
    assert problems == []
    for r in ("srr", "srr2k"):
        assert checks[r]["rise_m"] == pytest.approx(0.06, abs=1e-12)
        assert checks[r]["lateral_shift_m"] == pytest.approx(0.1, abs=1e-12)
        assert checks[r]["range_shift_m"] == 0.0


def test_a_beam_on_its_cone_tips_or_off_its_offset_or_out_of_view_is_not_seated_and_named():
    before = {"srr": view("srr", -0.088, 0.03, 1.0), "srr2k": view("srr2k", 0.042, 0.03, -1.0)}
    on_tips = {"srr": view("srr", 0.012, 0.11, 1.0), "srr2k": view("srr2k", 0.142, 0.09, -1.0)}
    _, problems = check(before, on_tips)
    assert len(problems) == 1 and problems[0].startswith("srr: the top course rose 8.0 cm"), problems
    off = {"srr": view("srr", 0.012, 0.09, 1.0), "srr2k": view("srr2k", 0.162, 0.09, -1.0)}
    _, problems = check(before, off)
    assert len(problems) == 1 and problems[0].startswith("srr2k: the new course sits +12.0 cm along"), problems
    blind = {"srr": view("srr", 0.012, 0.09, 1.0), "srr2k": RoverView.blind("srr2k", "out of view")}
    checks, problems = check(before, blind)
    assert problems == ["srr2k cannot see the structure after release (out of view)"] and list(checks) == ["srr"]
