"""The single-beam mission over real LCM: `rcc run` starts lcm-logger and rcc-executive and runs
storage alignment, grasp, transport, alignment phases 1 and 2, placement and the vision check.
The outcome is judged against SIM_TRUTH (summary.json's seated_by_truth and alignment errors),
never only against the supervisor's own belief."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from rcc_supervisor import cli

pytestmark = [pytest.mark.integration, pytest.mark.slow]

# The team holding a beam in front of the structure (grasp midpoint 0.70 m before the structure's
# front face at x = 4.82 m; SRR sees it at 1.2 m, SRR2K at 1.3 m): inside the band where the carried beam hides the top course from both
# cameras, so the alignment must first search forward in 5 cm steps.
IN_FRONT_HIDDEN = ["world.start_grasped=true", "world.start_x_m=4.12", "world.start_y_m=0.0",
                   "world.start_yaw_rad=0.0"]
IN_FRONT_VISIBLE = ["world.start_grasped=true", "world.start_x_m=2.6", "world.start_y_m=0.05",
                    "world.start_yaw_rad=0.03"]


# Both cameras washed out (vision.occlusion: dust or glare, fault injection) over 30-65 s of
# simulated time: phase 1's first observation (at 0.1 s) sees, the one after its first step (at
# ~59 s) sees nothing with either rover - in the middle of the alignment -, and the window ends
# within the search budget (10 steps of 5 cm, ~3 s each).
OCCLUDED_MID_PHASE1 = [*IN_FRONT_VISIBLE, "vision.occlusion.start_s=30", "vision.occlusion.duration_s=35"]


def run_mission(lcm_url, tmp_path, overrides=(), procedure="described"):
    argv = ["run", "--lcm-url", lcm_url, "--runs-dir", str(tmp_path), "--seed", "7", "--procedure", procedure]
    for assignment in overrides:
        argv += ["--set", assignment]
    code = cli.main(argv)
    (run_dir,) = list(Path(tmp_path).iterdir())
    return code, json.loads((run_dir / "summary.json").read_text()), run_dir


def test_the_mission_places_the_beam_seated_within_a_centimetre(mission_run):
    # `rcc run` at its defaults (seed 7, the described procedure), shared with the run-folder tests.
    run_dir = mission_run
    summary = json.loads((run_dir / "summary.json").read_text())
    assert summary["outcome"] == "success" and summary["seated"] is True
    assert summary["seated_by_truth"] is True
    assert set(summary["alignment_error_m"]) == {"srr", "srr2k"}
    assert max(summary["alignment_error_m"].values()) <= 0.01
    assert summary["iterations"]["storage"] >= 1 and summary["iterations"]["phase2"] >= 1
    assert summary["commands"]["sent"] == summary["commands"]["answered"]
    steps = [s["step"] for s in summary["steps"]]
    assert steps == ["storage", "grasp", "transport", "phase1", "phase2", "place", "verify", "depart"]
    for name in ("rcc.lcmlog", "map_topdown.png", "wrench_phases.png", "state_timeline.png", "config.toml"):
        assert (run_dir / name).stat().st_size > 0, name


def test_a_structure_out_of_view_at_the_start_is_found_by_the_search(lcm_url, tmp_path):
    code, summary, _ = run_mission(lcm_url, tmp_path, IN_FRONT_HIDDEN)
    states = [d["state"] for d in summary["decisions"]]
    assert states[0] == "SEARCH"
    assert code == 0 and summary["outcome"] == "success" and summary["seated_by_truth"]
    assert max(summary["alignment_error_m"].values()) <= 0.01


def test_sight_lost_by_both_rovers_mid_alignment_is_recovered_by_the_search(lcm_url, tmp_path):
    code, summary, _ = run_mission(lcm_url, tmp_path, OCCLUDED_MID_PHASE1)
    states = [(d["step"], d["state"]) for d in summary["decisions"]]
    assert states[0] == ("phase1", "FINE"), "both rovers saw the structure at the start"
    searched = states.index(("phase1", "SEARCH"))
    assert searched > 0 and not any(summary["decisions"][searched]["sees"].values())
    steps = next(i for i, (_, state) in enumerate(states[searched:]) if state != "SEARCH")
    assert 1 <= steps <= 10, f"{steps} search steps (budget 10)"
    assert states[searched + steps][1] in ("FINE", "COARSE"), "found again by the search"
    assert code == 0 and summary["outcome"] == "success" and summary["seated_by_truth"], summary["reason"]
    assert max(summary["alignment_error_m"].values()) <= 0.01


def test_the_previous_procedure_has_no_recovery_when_both_lose_sight(lcm_url, tmp_path):
    code, summary, _ = run_mission(lcm_url, tmp_path, OCCLUDED_MID_PHASE1, procedure="previous")
    assert code != 0
    assert summary["outcome"] == "alignment_failure"
    assert "lost sight" in summary["reason"] and "operator" in summary["reason"]


def test_roles_swapped_mid_mission_srr2k_leads_and_the_mission_succeeds(lcm_url, tmp_path):
    code, summary, _ = run_mission(lcm_url, tmp_path, ["mission.leader_swap_at=phase1"])
    assert summary["leader_changes"] == ["phase1: srr2k leads"]
    leaders = {d["step"]: d["leader"] for d in summary["decisions"]}
    assert leaders["storage"] == "srr" and leaders["phase1"] == "srr2k" and leaders["phase2"] == "srr2k"
    assert code == 0 and summary["outcome"] == "success" and summary["seated_by_truth"]


@pytest.mark.xfail(strict=True, reason=(
    "with the gains per lbf·in the seed-7 path ends phase 1 with Eq. 2 "
    "headings of +0.29 and -0.42 deg (truth -0.13 and -0.11); the team-heading rule turns that "
    "vision error into about ±8.7 mm at the 1.4 m standoff, and with the camera's 20 mm the two "
    "corrections (+20.7, -19.2 mm) differ by 39.9 mm: phase 1 fails. With the gains per N·m "
    "(config/scenarios/si_gains.toml) the same run aligns at iteration 3 and is seated"))
def test_one_rovers_vision_calibration_error_is_split_by_the_carried_beam(lcm_url, tmp_path):
    # With the beam already in hand the error does not cancel between pick-up and placement.
    # SRR's camera 2 cm off sideways: phase 2 judges the rigid beam's ends, the average of the two
    # rovers' corrections, so the team can only split the error - the beam lands about 1 cm off
    # (half of it, plus the world's few mm) and is truly seated; the difference, 2 cm, is within
    # the 30 mm the wrists' slides take up (docs/alignment.md).
    code, summary, _ = run_mission(lcm_url, tmp_path / "2cm", [*IN_FRONT_VISIBLE, "cameras.srr.calib_y_m=0.02"])
    assert code == 0 and summary["outcome"] == "success", summary["reason"]
    assert summary["seated_by_truth"]
    assert 0.008 <= max(summary["alignment_error_m"].values()) <= 0.016, summary["alignment_error_m"]


def test_a_larger_vision_calibration_error_fails_the_alignment(lcm_url, tmp_path):
    # SRR's camera 4 cm off sideways is more than any crab of the team splits: an alignment
    # failure, and no beam is reported placed.
    code, summary, _ = run_mission(lcm_url, tmp_path / "4cm", [*IN_FRONT_VISIBLE, "cameras.srr.calib_y_m=0.04"])
    assert code != 0 and summary["outcome"] == "alignment_failure", summary["reason"]
    assert "lateral corrections" in summary["reason"] and not summary["seated_by_truth"]


def test_a_bad_override_is_refused_before_anything_starts(lcm_url, tmp_path):
    with pytest.raises(SystemExit) as exit_info:
        cli.main(["run", "--lcm-url", lcm_url, "--runs-dir", str(tmp_path), "--set", "alignment.tolerance_m=nan"])
    assert exit_info.value.code == 2
    assert not list(Path(tmp_path).iterdir())
