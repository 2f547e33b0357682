"""The route follower re-aims each planned leg from the team's dead-reckoned pose
(construction/route_follow.py): turns to the planned headings, drives to the planned points."""

from __future__ import annotations

import math

import pytest

from rcc_supervisor.alignment.actions import Crab, Drive, Turn
from rcc_supervisor.construction.route import Pose2, Step
from rcc_supervisor.construction.route_follow import LATERAL_FIX_M, after_drive, final_turn, leg


def step(action, end: Pose2) -> Step:
    return Step(action, Pose2(0.0, 0.0, 0.0), end, True, 0.0)


def test_a_turn_after_a_drive_that_slipped_round_turns_to_the_planned_heading():
    # planned: face -y (-90°); the team slipped to +4° on the drive before: it turns -94°
    here = Pose2(1.0, 0.0, math.radians(4.0))
    t = leg(step(Turn(-math.pi / 2), Pose2(1.0, 0.0, -math.pi / 2)), here)
    assert isinstance(t, Turn) and t.angle_rad == pytest.approx(math.radians(-94.0))


def test_a_drive_goes_to_the_planned_point_along_the_team_heading_and_crabs_onto_it():
    # a 5 m leg along +x, the team 3° to the left of it: the drive is the projection, the
    # 5 m x sin 3° = 26 cm left over across the heading is crabbed (to the right: negative)
    here = Pose2(0.0, 0.0, math.radians(3.0))
    plan = step(Drive(5.0), Pose2(5.0, 0.0, 0.0))
    d = leg(plan, here)
    assert isinstance(d, Drive) and d.distance_m == pytest.approx(5.0 * math.cos(math.radians(3.0)))
    after = Pose2(d.distance_m * math.cos(here.heading_rad), d.distance_m * math.sin(here.heading_rad), here.heading_rad)
    c = after_drive(plan, after, crab_max_m=0.5)
    assert isinstance(c, Crab) and c.distance_m == pytest.approx(-5.0 * math.sin(math.radians(3.0)), abs=1e-3)
    # within LATERAL_FIX_M across, no crab; beyond crab_max_m, at most crab_max_m
    assert after_drive(plan, Pose2(5.0, LATERAL_FIX_M * 0.9, 0.0), crab_max_m=0.5) is None
    assert after_drive(plan, Pose2(5.0, 0.9, 0.0), crab_max_m=0.5).distance_m == pytest.approx(-0.5)


def test_a_crab_crabs_across_the_team_heading_and_a_reached_end_asks_nothing():
    here = Pose2(2.0, 1.0, 0.0)
    c = leg(step(Crab(-0.3), Pose2(2.0, 0.7, 0.0)), here)
    assert isinstance(c, Crab) and c.distance_m == pytest.approx(-0.3)
    assert leg(step(Drive(1.0), Pose2(2.0, 1.0, 0.0)), here) is None


def test_the_route_ends_facing_the_planned_heading_within_a_degree():
    steps = [step(Turn(math.pi / 2), Pose2(0.0, 0.0, math.pi / 2))]
    assert final_turn(steps, Pose2(0.0, 0.0, math.pi / 2 - math.radians(0.8))) is None
    t = final_turn(steps, Pose2(0.0, 0.0, math.pi / 2 - math.radians(5.4)))
    assert isinstance(t, Turn) and t.angle_rad == pytest.approx(math.radians(5.4))
