"""The return's dead reckoning in the rack's frame (construction/rack_frame.py): what each
motion result moves, the signs of reverse drives, where a later course's relocalization pose
lies from the anchor, and where the anchor places the structure.
"""

from __future__ import annotations

import math
from pathlib import Path
from types import SimpleNamespace

import pytest

import rcc
from rcc_supervisor.construction.rack_frame import RackFrame, to_rack
from rcc_supervisor.construction.site_map import SiteMap
from rcc_supervisor.settings import load_settings

Cmd = rcc.command_t
BUILD = Path(__file__).resolve().parents[2] / "config" / "scenarios" / "build.toml"


@pytest.fixture(scope="module")
def site() -> SiteMap:
    return SiteMap.from_settings(load_settings([str(BUILD)]).values).surveyed(5)


def command(kind, **fields):
    c = Cmd()
    c.kind = kind
    for k, v in fields.items():
        setattr(c, k, v)
    return c


def result(srr=0.0, srr2k=0.0, angle=0.0, gyro=None):
    # motion_result_t counts each rover's progress along the commanded direction (>= 0 when it
    # moved that way), a team turn's signed yaw (wheel odometry) and each rover's gyro heading
    # change (+ counter-clockwise); by default the gyros saw the turn's yaw
    gyro = (angle, angle) if gyro is None else gyro
    return SimpleNamespace(srr_achieved_m=srr, srr2k_achieved_m=srr2k, achieved_angle_rad=angle,
                           gyro_yaw_change_rad=list(gyro))


def test_the_grasp_puts_the_team_on_the_stored_beam_square_to_the_rack(site):
    frame = RackFrame("srr")
    frame.grasped(site, 2)
    x, y = to_rack(site, *site.stored_beam_x(2))
    assert (frame.pose.x_m, frame.pose.y_m, frame.pose.heading_rad) == pytest.approx((x, 0.0, 0.0), abs=1e-12)
    assert x == pytest.approx((2 - (site.stored_count - 1) / 2) * site.spacing_m)


def test_drive_turn_crab_and_a_reverse_move_the_team_centre_as_the_leader_achieved_them(site):
    frame = RackFrame("srr")
    frame.grasped(site, 0)
    x0 = frame.pose.x_m
    frame.moved(command(Cmd.KIND_DRIVE, distance_m=5.0), result(srr=4.9, srr2k=5.1))   # the leader's 4.9
    frame.moved(command(Cmd.KIND_TURN, angle_rad=math.pi / 2), result(angle=math.pi / 2))
    frame.moved(command(Cmd.KIND_CRAB, distance_m=-0.2), result(srr=0.2, srr2k=0.2))   # right: now +x
    frame.moved(command(Cmd.KIND_DRIVE, distance_m=-1.0), result(srr=1.0, srr2k=1.0))  # reverse: -y
    p = frame.pose
    assert (p.x_m - x0, p.y_m, p.heading_rad) == pytest.approx((4.9 + 0.2, -1.0, math.pi / 2), abs=1e-9)


def test_independent_moves_move_the_team_centre_by_the_two_rovers_mean(site):
    frame = RackFrame("srr2k")
    frame.grasped(site, 0)
    x0 = frame.pose.x_m
    frame.moved(command(Cmd.KIND_INDEPENDENT_DRIVE, srr_distance_m=0.03, srr2k_distance_m=-0.01),
                result(srr=0.03, srr2k=0.01))
    frame.moved(command(Cmd.KIND_INDEPENDENT_TURN, srr_angle_rad=0.02, srr2k_angle_rad=0.04),
                result(srr=0.02, srr2k=0.04, gyro=(0.02, 0.04)))
    assert (frame.pose.x_m - x0, frame.pose.heading_rad) == pytest.approx((0.01, 0.03), abs=1e-12)


def test_the_heading_follows_the_gyros_and_a_drive_that_slips_round_a_turn_bends(site):
    # A 5 m drive with no turn commanded whose gyros saw the team turn 5.3° (slip): the heading
    # is the gyros' mean, the drive goes along the heading halfway through it (the chord of the
    # arc), and a team turn counts what the gyros saw, not the wheels' 90°.
    frame = RackFrame("srr")
    frame.grasped(site, 0)
    x0 = frame.pose.x_m
    slip = math.radians(5.3)
    frame.moved(command(Cmd.KIND_DRIVE, distance_m=5.0), result(srr=5.0, srr2k=5.0, gyro=(slip - 0.001, slip + 0.001)))
    p = frame.pose
    assert p.heading_rad == pytest.approx(slip, abs=1e-12)
    assert (p.x_m - x0, p.y_m) == pytest.approx((5.0 * math.cos(slip / 2), 5.0 * math.sin(slip / 2)), abs=1e-12)
    frame.moved(command(Cmd.KIND_TURN, angle_rad=math.pi / 2), result(angle=math.pi / 2, gyro=(1.55, 1.55)))
    assert frame.pose.heading_rad == pytest.approx(slip + 1.55, abs=1e-12)
    assert (frame.pose.x_m, frame.pose.y_m) == pytest.approx((p.x_m, p.y_m), abs=1e-12), "a turn about the team centre"


def test_the_anchor_moves_with_the_front_walls_top_course_along_the_wall(site):
    frame = RackFrame("srr")
    frame.grasped(site, 0)
    frame.moved(command(Cmd.KIND_DRIVE, distance_m=8.0), result(srr=8.0))
    frame.relocalized(1)
    assert frame.pose is None, "tracking ends at the anchor"
    at1, at2 = frame.here(site, 1), frame.here(site, 2)
    (x1, y1, _), (x2, y2, _) = site.slot(0, 1), site.slot(0, 2)
    assert math.hypot(at2.x_m - at1.x_m, at2.y_m - at1.y_m) == pytest.approx(math.hypot(x2 - x1, y2 - y1), abs=1e-9)
    # the courses' alternate offsets lie along the wall: across the rack's axis, not along it
    assert abs(at2.y_m - at1.y_m) == pytest.approx(site.lateral_offset_m, abs=1e-9)


def test_without_a_front_wall_carry_there_is_no_anchor_and_other_walls_do_not_make_one(site):
    frame = RackFrame("srr")
    assert frame.here(site, 1) is None
    frame.moved(command(Cmd.KIND_DRIVE, distance_m=1.0), result(srr=1.0))   # not tracking: ignored
    frame.relocalized(1)
    assert frame.here(site, 1) is None


def test_an_anchor_survives_the_summary_and_a_broken_one_is_refused_by_name():
    from rcc_supervisor.construction.rack_frame import Anchor
    from rcc_supervisor.construction.route import Pose2
    a = Anchor(Pose2(3.5, -0.1, 0.02), 1)
    assert Anchor.of_row(a.row()) == a
    with pytest.raises(ValueError, match="top_course"):
        Anchor.of_row({"x_m": 1.0, "y_m": 0.0, "heading_rad": 0.0})
    with pytest.raises(ValueError, match="not finite"):
        Anchor.of_row({"x_m": float("nan"), "y_m": 0.0, "heading_rad": 0.0, "top_course": 1})


@pytest.mark.parametrize("top", [1, 2])
def test_the_anchor_places_the_structure_where_it_stands_against_the_rack(site, top):
    # The world's structure 8 cm and 1.5° off the map (its rack where the map says): an anchor
    # measured at the true relocalization pose places the map's structure exactly there, and an
    # anchor where the map predicts it gives the map's structure back.
    from dataclasses import replace

    from rcc_supervisor.construction.rack_frame import Anchor, relocalization_pose
    from rcc_supervisor.construction.route import Pose2
    from rcc_supervisor.construction.site_map import Landmark

    standoff = 1.4
    s = site.structure
    world = replace(site, structure=Landmark(s.x_m + 0.08, s.y_m - 0.05, s.yaw_rad + math.radians(1.5)))
    for stands, expected in ((world, world.structure), (site, s)):
        pose = relocalization_pose(stands, top, standoff)
        x, y = to_rack(site, pose.x_m, pose.y_m)
        frame = RackFrame("srr")
        frame.anchor = Anchor(Pose2(x, y, pose.heading_rad - site.storage.yaw_rad), top)
        seen = frame.structure_seen(site, standoff)
        assert (seen.x_m, seen.y_m, seen.yaw_rad) == pytest.approx((expected.x_m, expected.y_m, expected.yaw_rad), abs=1e-9)
    assert RackFrame("srr").structure_seen(site, standoff) is None
