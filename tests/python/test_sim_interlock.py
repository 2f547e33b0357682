"""The interlock (cpp/sim/src/beams.cc): a beam seats when both its cones drop into the holes of
the beam below, a structure beam or a seated free beam, at the course's alternate offset (Fig. 1);
off the holes it rests on its cone tips, one cone height high, and is not seated. A placed beam
that stays still comes to rest until a beam lowered onto it wakes it.
"""

from __future__ import annotations

from pathlib import Path

import pytest

from rcc_supervisor import _core

ROOT = Path(__file__).resolve().parents[2]
BUILD = ROOT / "config" / "scenarios" / "build.toml"
CONE_HEIGHT_M = 0.02


def build_world():
    return _core.make_world(_core.load_config([str(BUILD)], []))


def drop_on_slot(world, course: int, along_m: float = 0.0, above_m: float = 0.004) -> int:
    p = world.structure_slot_pose(course).position_m
    return world.drop_beam(p[0], p[1] + along_m, p[2] + above_m, 0.0)


def state(world, beam_id: int):
    return next(b for b in world.beams() if b.id == beam_id)


def test_courses_one_and_two_seat_interlocked_at_alternate_offsets() -> None:
    world = build_world()
    first = drop_on_slot(world, 1)
    world.step_n(400)
    s1 = state(world, first)
    assert s1.seated and s1.course == 1
    assert s1.pose.position_m[2] == pytest.approx(world.structure_slot_pose(1).position_m[2], abs=0.003)
    second = drop_on_slot(world, 2)
    world.step_n(400)
    s2 = state(world, second)
    assert s2.seated and s2.course == 2
    assert s2.pose.position_m[2] == pytest.approx(world.structure_slot_pose(2).position_m[2], abs=0.003)
    # course 2 sits back at course 0's offset, lateral_offset_m from course 1
    assert s2.pose.position_m[1] - s1.pose.position_m[1] == pytest.approx(-0.1, abs=0.005)


def test_a_beam_off_the_holes_rests_on_its_cone_tips_unseated() -> None:
    world = build_world()
    off = drop_on_slot(world, 1, along_m=0.05, above_m=CONE_HEIGHT_M + 0.004)
    world.step_n(400)
    s = state(world, off)
    assert not s.seated
    assert s.pose.position_m[2] - world.structure_slot_pose(1).position_m[2] == pytest.approx(CONE_HEIGHT_M, abs=0.004)


def test_course_two_at_course_ones_offset_does_not_seat() -> None:
    world = build_world()
    first = drop_on_slot(world, 1)
    world.step_n(400)
    p1 = world.structure_slot_pose(1).position_m
    # the same offset as the course below: its cones miss the holes by lateral_offset_m
    wrong = world.drop_beam(p1[0], p1[1], world.structure_slot_pose(2).position_m[2] + CONE_HEIGHT_M + 0.004, 0.0)
    world.step_n(400)
    assert state(world, first).seated
    assert not state(world, wrong).seated


def test_a_seated_beam_comes_to_rest_and_a_beam_lowered_onto_it_wakes_it() -> None:
    # world.solver.rest_*: a free beam still for rest_steps steps is skipped by the solver, its
    # pose kept exactly, until a moving body touches it.
    world = build_world()
    first = drop_on_slot(world, 1)
    world.step_n(400)
    rested = state(world, first)
    assert rested.seated and rested.at_rest
    world.step_n(200)
    assert state(world, first).pose.position_m.tolist() == rested.pose.position_m.tolist()
    second = drop_on_slot(world, 2)
    woken = False
    for _ in range(80):
        world.step_n(5)
        woken = woken or not state(world, first).at_rest
    assert woken, "the beam landing on it woke the beam below"
    assert state(world, second).seated and state(world, first).seated
    world.step_n(400)
    assert state(world, first).at_rest and state(world, second).at_rest, "both at rest again"
