"""The build (`rcc build`) over real LCM: lcm-logger and rcc-executive on the build site
(config/scenarios/build.toml), beams placed one after another on the walls in the build order,
judged against SIM_TRUTH (the placed beams seated, their grasp-point errors, every contact of a
robot part with a wall or the rack), never only against the supervisor's belief.

World and survey seeds here (world 5 and 6, survey 1 and 2) are not the ones the build's
procedure was tuned on (world 7, exact map; docs/build.md)."""

from __future__ import annotations

import json
import math
from pathlib import Path

import pytest

from rcc_supervisor import cli
from rcc_supervisor.construction.site_map import SiteMap
from rcc_supervisor.mission.runner import scenario_path
from rcc_supervisor.mission.truth import Slot, structure_pose_of
from rcc_supervisor.settings import load_settings

pytestmark = [pytest.mark.integration]


def run_build(lcm_url, tmp_path, *extra):
    code = cli.main(["build", "--lcm-url", lcm_url, "--runs-dir", str(tmp_path), *extra])
    (run_dir,) = list(Path(tmp_path).iterdir())
    return code, json.loads((run_dir / "summary.json").read_text()), run_dir


def build_settings() -> dict:
    return load_settings([str(scenario_path("build"))], []).values


@pytest.mark.slow
@pytest.mark.longest
def test_a_build_from_a_site_map_10_cm_off_reaches_the_walls_in_order_and_seats_each_beam(lcm_url, tmp_path):
    code, summary, run_dir = run_build(lcm_url, tmp_path, "--seed", "5", "--beams", "2", "--survey-seed", "1")
    # The map the supervisor planned by is off the world's layout (the survey error, within its bound).
    truth = SiteMap.from_settings(build_settings())
    moved = [abs(summary["site_map"][k]["x_m"] - getattr(truth, k).x_m) for k in ("storage", "structure")]
    assert max(moved) > 0.02 and max(moved) <= 0.10
    assert code == 0 and summary["outcome"] == "success"
    assert [(b["wall"], b["course"]) for b in summary["beams"]] == [(0, 1), (1, 1)]
    assert summary["structure"] == {"placed": 2, "planned": 2, "complete": True, "seated_by_truth": 2}
    for b in summary["beams"]:
        assert b["outcome"] == "success" and b["seated_by_vision"]
        # Both grasp points' errors (truth, before lowering) are in the row for the report
        # (docs/build.md: up to ~1.3 cm where a rover pitches on the furrows; not asserted).
        assert set(b["alignment_error_m"]) == {"srr", "srr2k"}
    assert summary["contacts"]["robot"] == 0, summary["contacts"]["list"]
    for name in ("build_plan.png", "build_topdown.png", "build_structure.png", "rcc.lcmlog"):
        assert (run_dir / name).stat().st_size > 0, name
    # The site as the truth had it when the build began (the pictures draw it there): here the
    # world stands it at the map, which the survey error moved only in the supervisor's belief.
    for k in ("storage", "structure"):
        stands, at = summary["site_truth"][k], getattr(truth, k)
        assert math.dist((stands["x_m"], stands["y_m"]), (at.x_m, at.y_m)) < 1e-3, (k, stands)


@pytest.mark.slow
def test_a_beam_placed_badly_on_purpose_is_found_by_the_vision_check_and_placed_again(lcm_url, tmp_path):
    # Phase 2's goal 2.5 cm short of the wall on every placement of beam 1 (a camera-to-arm
    # calibration error): the cones miss the holes (capture 1 cm), the vision check sees it, the
    # beam is lifted, and phase 2's goal moved by the error it measured.
    code, summary, _ = run_build(lcm_url, tmp_path, "--seed", "6", "--beams", "1", "--place-bias", "1:0.025")
    (beam,) = summary["beams"]
    assert code == 0 and beam["outcome"] == "success", summary["reason"]
    assert beam["attempts"] >= 2
    assert summary["structure"]["seated_by_truth"] == 1


def test_the_wall_slots_the_build_scores_by_are_where_the_simulator_builds_its_walls():
    from rcc_supervisor import _core

    settings = build_settings()
    world = _core.make_world(_core.load_config([str(scenario_path("build"))], []))
    walls = {}
    for b in world.beams():
        if b.where == "structure" and b.course == 0:
            walls[len(walls)] = b
    assert len(walls) == 4
    for wall in range(4):
        slot = Slot.of_wall(settings["world"], wall, 0)
        nearest = min(walls.values(), key=lambda b: math.hypot(b.pose.position_m[0] - slot.centre_xy[0],
                                                                b.pose.position_m[1] - slot.centre_xy[1]))
        assert math.hypot(nearest.pose.position_m[0] - slot.centre_xy[0],
                          nearest.pose.position_m[1] - slot.centre_xy[1]) < 1e-9, wall


@pytest.mark.parametrize("overrides", [[], ["world.errors.scale=1", "world.errors.hardware_seed=4"]])
def test_the_truth_report_scores_by_the_walls_where_the_world_stands_them(overrides):
    # With the site drawn off its map (scale 1) the truth side finds the structure from the wall
    # beams themselves: each wall's slot of course 0 is where the simulator built that wall.
    from rcc_supervisor import _core

    settings = build_settings()
    world = _core.make_world(_core.load_config([str(scenario_path("build"))], overrides))
    walls = [b for b in world.beams() if b.where == "structure"]
    named = [(f"beam{b.id}/structure", (list(b.pose.position_m), list(b.pose.quaternion_wxyz), True)) for b in walls]
    stands_at = structure_pose_of(named)
    for b in (b for b in walls if b.course == 0):
        slots = [Slot.of_wall(settings["world"], wall, 0, stands_at).centre_xy for wall in range(4)]
        assert min(math.dist(b.pose.position_m[:2], slot) for slot in slots) < 1e-9
    moved = math.dist(stands_at[:2], (settings["world"]["structure"]["x_m"], settings["world"]["structure"]["y_m"]))
    assert (moved > 0.005) == bool(overrides), moved


@pytest.mark.parametrize("overrides", [[], ["world.errors.scale=1", "world.errors.hardware_seed=4"]])
def test_the_build_pictures_stand_the_rack_and_walls_where_the_truth_has_them(overrides):
    # The pictures draw the site from the run's site_truth (the rack from its stored beams, the
    # structure from its walls): with the site drawn off its map, every wall of course 0 and every
    # stored beam is drawn where the simulator built it, not at the map.
    from rcc_supervisor import _core
    from rcc_supervisor.construction.build_figures import site_as_built
    from rcc_supervisor.mission.truth import storage_pose_of

    settings = build_settings()
    world = _core.make_world(_core.load_config([str(scenario_path("build"))], overrides))
    named = {where: [(f"beam{b.id}/{where}", (list(b.pose.position_m), list(b.pose.quaternion_wxyz), True))
                     for b in world.beams() if b.where == where] for where in ("storage", "structure")}
    poses = {"storage": storage_pose_of(named["storage"]), "structure": structure_pose_of(named["structure"])}
    drawn = site_as_built({"site_truth": {k: dict(zip(("x_m", "y_m", "yaw_rad"), p)) for k, p in poses.items()}},
                          settings)
    walls = [body[0][:2] for _n, body in named["structure"]]
    for wall in range(4):
        x, y, _z = drawn.slot(wall, 0)
        assert min(math.dist((x, y), w) for w in walls) < 1e-9, wall
    stored = [body[0][:2] for _n, body in named["storage"]]
    for i in range(drawn.stored_count):
        assert min(math.dist(drawn.stored_beam_x(i), b) for b in stored) < 1e-9, i
    at_map = SiteMap.from_settings(settings)
    off = math.dist((drawn.storage.x_m, drawn.storage.y_m), (at_map.storage.x_m, at_map.storage.y_m))
    assert (off > 0.005) == bool(overrides), off
    assert site_as_built({}, settings) == at_map


@pytest.mark.parametrize("argv, message", [
    (["--beams", "9"], "a build places 1..8 beams"),
    (["--beams", "0"], "a build places 1..8 beams"),
])
def test_a_build_of_too_many_or_no_beams_is_refused_before_anything_starts(tmp_path, capsys, argv, message):
    code = cli.main(["build", "--lcm-url", "udpm://239.255.76.67:7199?ttl=0", "--runs-dir", str(tmp_path), *argv])
    assert code == 2
    assert message in capsys.readouterr().err
    assert not any(Path(tmp_path).iterdir())   # no run folder, no executive


def test_a_malformed_place_bias_is_refused_naming_what_was_wrong(capsys):
    with pytest.raises(SystemExit):
        cli.main(["build", "--place-bias", "one:2"])
    assert "--place-bias 'one:2': accepted BEAM:METRES" in capsys.readouterr().err


@pytest.mark.slow
@pytest.mark.longest
def test_a_build_stopped_after_beam_3_and_resumed_finishes_the_structure(lcm_url, tmp_path):
    # One executive keeps its world across two supervisors: the first stops once beam 3 is placed
    # and the team is back at the rack, the second (--resume) takes up beam 4 from there.
    from rcc_supervisor import processes
    from rcc_supervisor.executive_link import ExecutiveLink

    executive = processes.start_executive(lcm_url, [str(scenario_path("build"))], ["world.seed=8"],
                                          exit_with_parent=True)
    try:
        with ExecutiveLink(lcm_url) as probe:
            probe.wait_for_executive(30.0)
        first, second = tmp_path / "first", tmp_path / "second"
        code, summary, run_dir = run_build(lcm_url, first, "--attach", "--survey-seed", "2", "--stop-after", "3")
        assert code == 0 and summary["outcome"] == "stopped", summary["reason"]
        assert summary["structure"]["placed"] == 3 and summary["team_at"] == "storage start"
        code, summary, _ = run_build(lcm_url, second, "--attach", "--resume", str(run_dir))
        assert code == 0 and summary["outcome"] == "success", summary["reason"]
        assert summary["structure"] == {"placed": 8, "planned": 8, "complete": True, "seated_by_truth": 8}
        assert summary["contacts"]["robot"] == 0, summary["contacts"]["list"]
    finally:
        processes.stop_process(executive)
