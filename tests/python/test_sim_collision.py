"""The robots' bodies against the walls and the rack (cpp/sim/src/collision.cc), through the
bindings: on the build site (robots_collide = true) a rover driven into a wall is stopped by it and
the contact is logged with its bodies, times and force; with robots_collide = false (the default
worlds) the contact is logged but passes through; the default worlds step bit for bit as the worlds of
Tables I-III and the single-beam mission (pinned fingerprints).
"""

from __future__ import annotations

from pathlib import Path

import pytest

from rcc_supervisor import _core

ROOT = Path(__file__).resolve().parents[2]
WORLD = ROOT / "config" / "world.toml"
BUILD = ROOT / "config" / "scenarios" / "build.toml"
SINGLE_BEAM = ROOT / "config" / "scenarios" / "single_beam.toml"
SRR, SRR2K = _core.RoverId.SRR, _core.RoverId.SRR2K
# Pinned: FNV-1a of the truth every 50 steps over 400 steps of a 3 cm/s drive (fingerprint()),
# the same with and without the robots' geoms; a change here is a change of those worlds.
FINGERPRINTS = {"default": 16579519161685946646, "single_beam": 8166249329703754376}


def drive_all(world, speed_mps: float, steps: int) -> None:
    cmd = _core.BodyVelocityCommand(speed_mps, 0.0, 0.0)
    for r in (SRR, SRR2K):
        world.command_body_velocity(r, cmd)
    world.step_n(steps)


def fingerprint(files: list[Path]) -> int:
    world = _core.make_world(_core.load_config([str(f) for f in files], []))
    cmd = _core.BodyVelocityCommand(0.03, 0.0, 0.0)
    for r in (SRR, SRR2K):
        world.command_body_velocity(r, cmd)
    h = _core.hash_truth(world.truth())
    for _ in range(8):
        world.step_n(50)
        h = _core.hash_truth(world.truth(), h)
    return h


def test_default_worlds_step_as_before() -> None:
    assert fingerprint([WORLD]) == FINGERPRINTS["default"]
    assert fingerprint([WORLD, SINGLE_BEAM]) == FINGERPRINTS["single_beam"]


def wall_world(solid: bool):
    """The build site with the team 0.45 m in front of the front wall (x = 4.85 m), no beam."""
    sets = ["world.start_x_m=4.4", "world.start_y_m=0.3", f"world.robots_collide={'true' if solid else 'false'}"]
    return _core.make_world(_core.load_config([str(BUILD)], sets))


def test_a_rover_driven_into_a_wall_is_stopped_and_reported() -> None:
    world = wall_world(solid=True)
    x0 = world.chassis_pose(SRR2K).position_m[0]
    drive_all(world, 0.05, 6000)  # 30 s at 5 cm/s: 1.5 m if nothing stopped it
    x1 = world.chassis_pose(SRR2K).position_m[0]
    contacts = [c for c in world.contacts() if c.other == "wall0/course0"]
    assert contacts, world.contacts()
    assert {c.body.split("/")[0] for c in contacts} == {"srr", "srr2k"}
    first = min(c.start_s for c in contacts)
    assert 0.0 < first < 30.0
    assert max(c.peak_force_n for c in contacts) > 10.0  # the wall holds the drive's push
    # stopped at the wall: the SRR2K's front wheels (0.375 m ahead of its centre) at its face
    wall_face_x = 4.85 - 0.03
    assert x1 - x0 < 1.0
    assert x1 + 0.375 == pytest.approx(wall_face_x, abs=0.05)


def test_a_ghost_contact_is_reported_and_passes_through() -> None:
    world = wall_world(solid=False)
    x0 = world.chassis_pose(SRR2K).position_m[0]
    drive_all(world, 0.05, 6000)
    x1 = world.chassis_pose(SRR2K).position_m[0]
    assert x1 - x0 > 1.2  # nothing stopped it (less the slip)
    contacts = [c for c in world.contacts() if c.other == "wall0/course0"]
    assert contacts and all(c.peak_force_n == 0.0 for c in contacts)
    assert all(c.end_s >= c.start_s for c in contacts)


def test_a_team_at_rest_on_the_build_site_touches_nothing() -> None:
    world = _core.make_world(_core.load_config([str(BUILD)], []))
    world.step_n(400)
    assert list(world.contacts()) == []


def test_a_placement_touches_nothing_but_through_its_cones() -> None:
    """The team holding a beam over the front wall's course-1 slot lowers it, releases, lifts:
    the beam seats, and no robot part or the carried beam touched the wall (the cones drop into
    the holes; the released beam is not touched by the wrists)."""
    config = _core.load_config([str(BUILD)], ["world.start_grasped=true", "world.start_x_m=4.85", "world.start_y_m=0.1"])
    world = _core.make_world(config)
    slot_z = world.structure_slot_pose(1).position_m[2]
    beam = next(b for b in world.beams() if b.where == "carried")
    down = slot_z - beam.pose.position_m[2] + 0.003
    for r in (SRR, SRR2K):
        world.command_arm(r, _core.ArmCommand(down, 0.0))
    world.step_n(4000)
    for r in (SRR, SRR2K):
        world.release(r)
    world.step_n(400)
    for r in (SRR, SRR2K):
        world.command_arm(r, _core.ArmCommand(down + 0.05, 0.0))
    world.step_n(1000)
    placed = next(b for b in world.beams() if b.id == beam.id)
    assert placed.seated and placed.course == 1
    assert list(world.contacts()) == []
