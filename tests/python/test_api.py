"""The scripting API (rcc_supervisor.api, docs/api.md) against real rcc-executive processes over
real LCM: the examples/ scripts run as a user runs them, each on an LCM port of its own, and
print what the team did; the Team's own contract (what it owns, what it refuses) is checked
directly."""

from __future__ import annotations

import math
import re
import subprocess
import sys
from pathlib import Path

import pytest

import rcc_supervisor
from rcc_supervisor import STEPS, Team

pytestmark = pytest.mark.integration

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"
NUMBER = r"([-+]?\d+(?:\.\d+)?)"


def run_example(name: str, lcm_url: str, *args: str) -> str:
    done = subprocess.run([sys.executable, str(EXAMPLES / name), "--lcm-url", lcm_url, *args],
                          capture_output=True, text=True, timeout=900)
    assert done.returncode == 0, done.stdout[-3000:] + done.stderr[-3000:]
    return done.stdout


def numbers(pattern: str, text: str) -> list[float]:
    match = re.search(pattern, text)
    assert match, f"{pattern!r} not in:\n{text}"
    return [float(g) for g in match.groups()]


def test_drive_crab_turn_example_moves_the_team_as_asked_and_both_rovers_see_the_storage(lcm_url):
    out = run_example("drive_crab_turn.py", lcm_url)
    srr, srr2k, _ = numbers(rf"drive: srr {NUMBER} m, srr2k {NUMBER} m in {NUMBER} s", out)
    assert srr == pytest.approx(0.10, abs=0.005) and srr2k == pytest.approx(0.10, abs=0.005)
    srr, srr2k, _ = numbers(rf"crab: srr {NUMBER} m, srr2k {NUMBER} m in {NUMBER} s", out)
    assert srr == pytest.approx(0.05, abs=0.005) and srr2k == pytest.approx(0.05, abs=0.005)
    (turned_deg, _) = numbers(rf"turn: {NUMBER} deg in {NUMBER} s", out)
    assert turned_deg == pytest.approx(2.0, abs=0.2)
    ranges = [numbers(rf"observe {rover}: valid True, range {NUMBER} m, lateral {NUMBER} m", out)[0]
              for rover in ("srr", "srr2k")]
    # One stored beam, square to the team within the 1.7° the scenario starts at plus the 2° turn:
    # both grasp points' ranges agree within 4° x 0.6 m + noise.
    assert abs(ranges[0] - ranges[1]) < 0.05
    ticks, top_speed = numbers(rf"status: {NUMBER} srr ticks, top speed {NUMBER} m/s", out)
    assert top_speed <= 0.024 * 1.05   # control.drive.base_speed_cmps, the faster of the two motions
    assert ticks >= 10 * 8.0           # 10 Hz action ticks over at least the motions' 8 s


def test_carry_example_reads_the_followers_wrench_at_the_sensor_rate(lcm_url, tmp_path):
    out = run_example("carry_wrench.py", lcm_url, "--out", str(tmp_path / "torque.png"))
    srr, srr2k, duration_s = numbers(rf"drive: srr {NUMBER} m, srr2k {NUMBER} m in {NUMBER} s", out)
    # The leader (SRR) runs the profile on its odometry; the follower's velocity law moves it as
    # far as holding the wrench takes (its wheel-radius bias, slip, the formation error).
    assert srr == pytest.approx(0.50, abs=0.01) and srr2k == pytest.approx(0.50, abs=0.05)
    samples, span_s, _mean, _std, peak = numbers(
        rf"wrench: {NUMBER} samples over {NUMBER} s, T_Z {NUMBER} \+- {NUMBER} N·m, max \|T_Z\| {NUMBER} N·m",
        out)
    assert samples / span_s == pytest.approx(200.0, rel=0.02)   # world.wrist sample_rate_hz
    assert span_s >= duration_s                                 # the samples cover the whole drive
    assert peak < 4.0                                           # no safety stop (the drive ended DONE)
    assert (tmp_path / "torque.png").stat().st_size > 10_000


@pytest.mark.slow
def test_mission_steps_example_takes_every_step_to_a_seated_beam(lcm_url):
    out = run_example("mission_steps.py", lcm_url)
    for step in STEPS:
        assert re.search(rf"^step {step}: done at", out, re.M), out[-3000:]
    assert "vision: seated" in out


def test_team_start_owns_its_executive_and_team_connect_leaves_one_running(lcm_url, executive):
    with Team.connect(executive.lcm_url) as joined:
        views = joined.observe("structure")
        assert set(views) == {"srr", "srr2k"}
        assert all(view.reason or view.valid for view in views.values())   # "not visible" says why
    assert executive.process.poll() is None, "Team.connect stopped an executive it did not start"


def test_team_start_stops_its_executive_on_close(lcm_url):
    team = Team.start(lcm_url, seed=3)
    process = team.session.process
    team.drive(0.02)
    assert team.close() == 0
    assert process.poll() == 0


def test_bad_requests_are_refused_by_name_before_anything_moves(lcm_url):
    with pytest.raises(ValueError, match="unknown scenario 'nowhere'"):
        Team.start(lcm_url, scenario="nowhere")
    with pytest.raises(SystemExit) as refused:
        Team.start(lcm_url, overrides=["control.drive.base_speed_cmps=fast"])
    assert refused.value.code == 2
    with Team.start(lcm_url, seed=3) as team:
        with pytest.raises(ValueError, match="unknown step 'dance'"):
            team.step("dance")
        with pytest.raises(ValueError, match="step 'grasp' needs step 'storage' first"):
            team.step("grasp")
        with pytest.raises(ValueError, match="unknown rover 'srr3'"):
            team.status("srr3")
        assert team.status("srr")["odometry_m"].size == 0 or not math.isnan(team.time_s)


def test_status_and_wrench_come_as_arrays_and_as_pandas_frames_of_the_same_samples(lcm_url, monkeypatch):
    import pandas as pd

    with Team.start(lcm_url, scenario=None, seed=3) as team:
        team.drive(0.05)
        status, wrench = team.status("srr2k"), team.wrench("srr2k")
        frame = team.status_frame("srr2k")
        samples = wrench.dataframe()
        # Without pandas (the [pandas] extra) the call names the extra to install.
        with monkeypatch.context() as without:
            without.setitem(sys.modules, "pandas", None)
            with pytest.raises(ModuleNotFoundError, match=r"needs the \[pandas\] extra.*rcc-supervisor\[pandas\]"):
                team.status_frame("srr2k")
            with pytest.raises(ModuleNotFoundError, match=r"\[pandas\] extra"):
                team.wrench("srr2k").dataframe()
    n = status["time_s"].size
    assert status["force_n"].shape == (n, 3) and status["torque_nm"].shape == (n, 3)
    assert wrench.force_n.shape == wrench.torque_nm.shape == (wrench.time_s.size, 3)
    t = wrench.time_s
    assert (t.size - 1) / (t[-1] - t[0]) == pytest.approx(200.0, rel=0.01)   # world.wrist sample_rate_hz
    assert n > 0 and t[0] <= status["time_s"][0] and status["time_s"][-1] <= t[-1] + 0.1
    # The status frame: one row per tick, 3-vectors split by axis, modes by name, same numbers.
    assert isinstance(frame, pd.DataFrame) and len(frame) == n
    assert list(frame.columns[:2]) == ["time_s", "tick"]
    assert frame["torque_z_nm"].to_numpy() == pytest.approx(status["torque_nm"][:, 2])
    assert frame["force_y_n"].to_numpy() == pytest.approx(status["force_n"][:, 1])
    assert frame["actual_velocity_mps"].to_numpy() == pytest.approx(status["actual_velocity_mps"])
    assert "drive" in set(frame["mode"]) and set(frame["mode"]) <= {"idle", "drive", "waiting_start", "stopped"}
    assert frame["actual_velocity_mps"][frame["mode"] == "drive"].max() > 0.01   # the drive moved it
    # The wrench frame: every F/T sample, in time order, columns in SI units.
    assert list(samples.columns) == ["time_s", "force_x_n", "force_y_n", "force_z_n",
                                     "torque_x_nm", "torque_y_nm", "torque_z_nm"]
    assert len(samples) == t.size and samples["time_s"].is_monotonic_increasing
    assert samples["torque_z_nm"].to_numpy() == pytest.approx(wrench.torque_nm[:, 2])
    assert samples["force_x_n"].to_numpy() == pytest.approx(wrench.force_n[:, 0])


def test_the_api_is_importable_from_the_package_without_loading_it_for_the_cli():
    assert rcc_supervisor.Team is Team
    with pytest.raises(AttributeError):
        rcc_supervisor.NoSuchThing  # noqa: B018
