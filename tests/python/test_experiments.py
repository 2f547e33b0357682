"""§4.1 reproduced through the real executive over LCM (`rcc experiment`): what Tables I and II
must show, and that the same seed gives the same table digit for digit."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from conftest import shared_across_workers

pytestmark = [pytest.mark.integration, pytest.mark.slow]


def experiment(table: str, lcm_url: str, tmp_path, *extra: str) -> tuple[dict, str]:
    out = tmp_path / f"{table}-{len(list(tmp_path.iterdir()))}.json"
    done = subprocess.run([sys.executable, "-m", "rcc_supervisor.cli", "experiment", table,
                           "--lcm-url", lcm_url, "--json", str(out), *extra],
                          capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, done.stdout + done.stderr
    return json.loads(out.read_text()), done.stdout


def shared_table(tmp_path_factory, table: str) -> tuple[dict, str, Path]:
    """`rcc experiment TABLE` at its defaults (seed 7), run once per test run for every worker
    (conftest.shared_across_workers): its document, its stdout and its folder (plots/ inside)."""
    def produce(folder: Path, url: str) -> None:
        document, stdout = experiment(table, url, folder, "--out-dir", str(folder / "plots"))
        (folder / "document.json").write_text(json.dumps(document))
        (folder / "stdout.txt").write_text(stdout)

    folder = shared_across_workers(tmp_path_factory, f"experiment-{table}", produce)
    return json.loads((folder / "document.json").read_text()), (folder / "stdout.txt").read_text(), folder


@pytest.fixture(scope="session")
def table1(tmp_path_factory) -> tuple[dict, str, Path]:
    """Table I at seed 7, 5 runs per condition."""
    return shared_table(tmp_path_factory, "table1")


@pytest.fixture(scope="session")
def table2(tmp_path_factory) -> tuple[dict, str, Path]:
    """Table II at seed 7, 3 runs per distance and condition."""
    return shared_table(tmp_path_factory, "table2")


def test_table1_velocity_control_keeps_torque_near_zero(table1):
    document, stdout, tmp_path = table1
    assert document["table"] == "I" and document["unit"] == "N·m" and document["seed"] == 7
    conditions = document["conditions"]
    assert [len(conditions[k]) for k in ("velocity_control", "no_control_no_delay", "no_control_delay")] == [5, 5, 5]
    for run in conditions["velocity_control"]:
        assert run["distance_cm"] == 300
        assert not run["failed"], run["reason"]
        # The paper's worst controlled σ, 0.22 N·m, bounds every run (the calibration's 50, seed
        # 90210: at most 0.199). Its |mean| bound of 0.1 does not (at most 0.301 there, the lateral
        # force's l·F_Y: the xfail below); 0.4 still catches a law that lets the lead build.
        assert run["std"] <= 0.22, run
        assert abs(run["mean"]) <= 0.4, run
        # The law's own error (Eq. 5's E_D) is held near zero (the calibration's worst: 0.030 N·m).
        assert abs(run["law_error_mean"]) <= 0.1, run
    assert np.median([run["std"] for run in conditions["velocity_control"]]) <= 0.15  # calibration: 0.106
    for run in conditions["no_control_delay"]:
        assert run["failed"] or abs(run["mean"]) >= 1.0, run
    for controlled, run in zip(conditions["velocity_control"], conditions["no_control_no_delay"]):
        # Open loop the sand walks the lead: in the same world (a repetition shares its world
        # across the conditions) a run either drifts past the 4 N·m stop (the paper's 5 did not)
        # or spreads wider than the controlled run.
        assert run["failed"] or run["std"] > controlled["std"], (controlled, run)
    assert sum(run["failed"] for run in conditions["no_control_no_delay"]) <= 1
    assert "Table I: Forward Drive Results" in stdout
    assert (tmp_path / "plots" / "figure5_torque_drive.png").stat().st_size > 10_000
    assert (tmp_path / "plots" / "figure7_velocity_drive.png").stat().st_size > 10_000


def test_figure7_the_follower_waits_for_the_leader_then_returns_to_its_base_speed(table1):
    # Fig. 7: "the velocity slows to zero while the follower waits for the leader to catch up, then
    # increases to nominal". The bounds: below 0.2·V_B in the delay, back within 10 % of V_B
    # (for 5 s) within 30 s. With the gains read per N·m the lowest speed was 0.67·V_B.
    document, _, _ = table1
    for run in document["conditions"]["velocity_control"]:
        assert run["min_speed_during_delay_of_vb"] < 0.2, run
        assert run["recovery_s"] is not None and run["recovery_s"] <= 30.0, run


@pytest.mark.xfail(strict=True, reason=(
    "the paper's drive law regulates E_D = T_Z - T_Z0 - T_FY (Eq. 5), and T_Z - T_Z0 carries "
    "T_FY = l·F_Y besides it: the rovers' spacing along the beam drifts on the sand and loads the "
    "slides, which the paper's law (the follower's speed only) does not correct; over 50 runs at "
    "seed 90210 the controlled |mean| has a median of 0.079 N·m and a max of 0.301 (E_D's max: "
    "0.030), σ a max of 0.199 (docs/calibration.md, Calibration table)"))
def test_table1_velocity_control_is_within_the_papers_bounds_in_every_run(table1):
    document, _, _ = table1
    runs = document["conditions"]["velocity_control"]
    means, stds = [abs(r["mean"]) for r in runs], [r["std"] for r in runs]
    assert max(means) <= 0.1 and float(np.median(means)) <= 0.1, means
    assert max(stds) <= 0.22, stds


def test_table2_velocity_control_lowers_the_lateral_force_spread(table2):
    document, _, tmp_path = table2
    assert document["table"] == "II" and document["unit"] == "N"
    conditions = document["conditions"]
    controlled, baseline = conditions["velocity_control"], conditions["no_control_no_delay"]
    assert [r["distance_cm"] for r in controlled] == [80, 80, 80, -80, -80, -80]
    for with_control, without in zip(controlled, baseline):
        assert not with_control["failed"], with_control["reason"]
        assert (with_control["distance_cm"], with_control["world_seed"]) == (without["distance_cm"], without["world_seed"])
        assert with_control["std"] <= 7.2, with_control  # the paper's worst controlled σ (Table II)
    assert np.median([r["std"] for r in controlled]) < np.median([r["std"] for r in baseline])
    delayed = conditions["no_control_delay"]
    assert any(r["failed"] or abs(r["mean"]) >= 10.0 for r in delayed)
    assert (tmp_path / "plots" / "figure6_force_crab.png").exists()
    assert (tmp_path / "plots" / "figure8_velocity_crab.png").exists()


def test_table2_velocity_control_beats_no_control_in_every_run(table2):
    # It failed while the crab's ΔV_MAX was 0.5 cm/s per tick: the integrator wound up through
    # the slew limit into a ±10-15 N cycle (seed 7, +80 cm: 5.6 N against 2.4 N uncontrolled).
    conditions = table2[0]["conditions"]
    for with_control, without in zip(conditions["velocity_control"], conditions["no_control_no_delay"]):
        assert with_control["std"] < without["std"], (with_control, without)


def test_same_seed_gives_the_same_table(lcm_url, tmp_path):
    first, first_out = experiment("table2", lcm_url, tmp_path, "--runs", "1", "--seed", "3")
    second, second_out = experiment("table2", lcm_url, tmp_path, "--runs", "1", "--seed", "3")
    assert first["conditions"] == second["conditions"]
    table = lambda text: text[text.index("Table II: Crabbing"):text.index("wall time")]  # noqa: E731
    assert table(first_out) == table(second_out)


def test_an_unknown_condition_is_refused_by_name_before_anything_runs(lcm_url, tmp_path):
    out = tmp_path / "t.json"
    done = subprocess.run([sys.executable, "-m", "rcc_supervisor.cli", "experiment", "table1", "--lcm-url", lcm_url,
                           "--conditions", "steering,velocity_contrl", "--json", str(out)],
                          capture_output=True, text=True, timeout=60)
    assert done.returncode == 2, done.stdout + done.stderr
    assert "velocity_contrl" in done.stderr and "known: velocity_control" in done.stderr
    assert "steering" in done.stderr.split("known:")[1], "the steering is a condition of its own"
    assert not out.exists() and "Table I" not in done.stdout
