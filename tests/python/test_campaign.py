"""Campaigns on Dask (rcc_supervisor.campaign): a trial's row depends on (seed, trial) alone - the
same on 1 idle worker or 2 workers under CPU load -, a campaign resumes without re-running a
trial, a killed worker costs nothing but time, and a replay reproduces a stored trial exactly."""

from __future__ import annotations

import json
import math
import signal
import subprocess
import sys
import threading
import time

import lcm
import psutil
import pytest

from rcc_supervisor.campaign.engine import Campaign, run_campaign
from rcc_supervisor.campaign.replay import replay
from rcc_supervisor.campaign.store import ResultStore, read_table
from rcc_supervisor.campaign.trials import EXPERIMENTS

pytestmark = [pytest.mark.integration]
VOLATILE = {"wall_s", "worker", "attempts", "campaign"}


def comparable(rows: list[dict]) -> list[dict]:
    return [{k: (None if isinstance(v, float) and math.isnan(v) else v) for k, v in r.items() if k not in VOLATILE}
            for r in rows]


# Table I: the paper's three conditions and the steering.
TABLE1_CONDITIONS = len(EXPERIMENTS["table1"].conditions)


def assert_no_harness_errors(rows: list[dict]) -> None:
    """Every trial ran to a physical outcome: no harness error. The world is as hard as the paper's
    sand (docs/world.md), so an uncontrolled run may end in a formation failure (a safety stop, as
    in the paper's Table I "Failure"); a velocity-controlled one must not."""
    assert all(r["outcome"] in ("ok", "failure") for r in rows), [r["reason"] for r in rows]
    for r in rows:
        if r["outcome"] == "failure":
            assert r["failure_kind"] == "formation" and r["condition"] != "velocity_control", r


def busy_processes(count: int) -> list[subprocess.Popen]:
    return [subprocess.Popen([sys.executable, "-c", "while True: pass"]) for _ in range(count)]


@pytest.mark.slow
def test_rows_are_the_same_on_two_loaded_workers_as_on_one_idle_worker_and_a_rerun_resumes(tmp_path, port_base):
    campaign = Campaign(experiment="table1", seed=90210, trials=1, lcm_port_base=port_base)
    alone = run_campaign(campaign, tmp_path / "one", workers=1, quiet=True)
    load = busy_processes(1)  # with the other pytest worker beside it: both cores busy
    try:
        shared = run_campaign(Campaign(experiment="table1", seed=90210, trials=1, lcm_port_base=port_base + 10),
                              tmp_path / "two", workers=2, quiet=True)
    finally:
        for process in load:
            process.kill()
            process.wait()
    one, two = read_table(tmp_path / "one").to_pylist(), read_table(tmp_path / "two").to_pylist()
    assert alone["rows"] == shared["rows"] == TABLE1_CONDITIONS
    assert_no_harness_errors(one + two)
    assert not any("heartbeat" in r["reason"] for r in one + two)
    assert comparable(one) == comparable(two)
    assert len({r["worker"] for r in one}) == 1, "the idle campaign ran on one worker"
    for r in one:  # the follower's drift relative to the leader over the drive, from SIM_TRUTH
        assert abs(r["formation_error_along_m"]) < 0.2 and abs(r["formation_error_lateral_m"]) < 0.2, r
        assert r["formation_error_along_m"] != 0.0, r

    resumed = run_campaign(Campaign(experiment="table1", seed=90210, trials=2, lcm_port_base=port_base),
                           tmp_path / "one", workers=1, quiet=True)
    n = TABLE1_CONDITIONS
    assert (resumed["skipped"], resumed["ran"], resumed["rows"]) == (n, n, 2 * n)
    assert sorted(r["trial"] for r in read_table(tmp_path / "one").to_pylist()) == list(range(2 * n))

    again = replay(str(tmp_path / "one"), 4, str(tmp_path / "runs"), lcm_port_base=port_base + 15)
    assert again["identical"], again["differences"]
    (log_path,) = list((tmp_path / "runs").glob("*/rcc.lcmlog"))
    channels = {event.channel for event in lcm.EventLog(str(log_path), "r")}
    # The campaign's executives send no telemetry; a replay records every stream.
    assert {"RCC_WRENCH_SRR", "RCC_ROVER_STATUS_SRR2K", "SIM_TRUTH"} <= channels, channels


def worker_processes() -> list[psutil.Process]:
    """Dask worker processes below this one: the parents of the campaign's executives."""
    me = psutil.Process()
    return [p.parent() for p in me.children(recursive=True)
            if p.name() == "rcc-executive" and p.parent() is not None and p.parent().pid != me.pid]


@pytest.mark.slow
def test_a_worker_killed_mid_campaign_costs_no_trial_and_leaves_no_executive(tmp_path, port_base):
    store = ResultStore(tmp_path / "killed")
    killed: list[int] = []
    orphans: list[int] = []

    def kill_one_worker():
        deadline = time.monotonic() + 120.0
        while time.monotonic() < deadline and not killed:
            rows = store.rows() if store.journal_path.exists() else []
            workers = worker_processes()
            if rows and workers:
                victim = workers[0]
                executives = [c.pid for c in victim.children() if c.name() == "rcc-executive"]
                victim.send_signal(signal.SIGKILL)
                killed.append(victim.pid)
                for pid in executives:
                    try:
                        psutil.Process(pid).wait(timeout=10.0)
                    except psutil.TimeoutExpired:
                        orphans.append(pid)
                    except psutil.NoSuchProcess:
                        pass
            time.sleep(0.2)

    killer = threading.Thread(target=kill_one_worker)
    killer.start()
    summary = run_campaign(Campaign(experiment="table1", seed=5, trials=2, lcm_port_base=port_base),
                           tmp_path / "killed", workers=2, quiet=True)
    killer.join()
    assert killed, "no worker was killed (the test did not exercise anything)"
    assert not orphans, f"executives outlived their killed worker: {orphans}"
    rows = read_table(tmp_path / "killed").to_pylist()
    assert summary["rows"] == 2 * TABLE1_CONDITIONS
    assert sorted(r["trial"] for r in rows) == list(range(2 * TABLE1_CONDITIONS)), "each trial exactly once"
    assert_no_harness_errors(rows)


def test_bench_campaign_refuses_a_bad_override_before_it_starts_a_worker(tmp_path, port_base):
    done = subprocess.run([sys.executable, "-m", "rcc_supervisor.cli", "bench", "campaign", "table1", "--trials", "1",
                           "--lcm-port-base", str(port_base), "--set", "executive.lockstep_lead_s=0.4"],
                          capture_output=True, text=True, timeout=60)
    assert done.returncode == 2, done.stdout + done.stderr
    assert "executive.lockstep_lead_s = 0.4 exceeds executive.watchdog_timeout_s" in done.stderr
    assert "Traceback" not in done.stderr and "worker" not in done.stdout + done.stderr


@pytest.mark.slow
def test_bench_campaign_reports_trials_per_hour_and_identical_rows(tmp_path, port_base):
    out = tmp_path / "bench.json"
    done = subprocess.run([sys.executable, "-m", "rcc_supervisor.cli", "bench", "campaign", "table1", "--trials", "1",
                           "--workers", "1", "2", "--lcm-port-base", str(port_base), "--json", str(out)],
                          capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stdout + done.stderr
    figures = json.loads(out.read_text())
    assert figures["rows_identical"] is True
    assert [r["workers"] for r in figures["runs"]] == [1, 2]
    assert [r["trials"] for r in figures["runs"]] == [TABLE1_CONDITIONS] * 2  # one repetition of each
    first, second = figures["runs"]
    assert second["speedup"] == pytest.approx(second["trials_per_hour"] / first["trials_per_hour"])
    assert first["trials_per_hour"] == pytest.approx(TABLE1_CONDITIONS / first["wall_s"] * 3600)


@pytest.mark.slow
def test_an_experiment_and_a_campaign_of_one_seed_measure_the_same_worlds(tmp_path, port_base, lcm_url):
    # The calibration report runs `rcc experiment`; a campaign's trial i draws its world from
    # (seed, repetition, distance) alone. Both must measure the same worlds, run for run, or the
    # report and `rcc campaign run` print two different draws for one seed.
    run_campaign(Campaign(experiment="table1", seed=4242, trials=1, lcm_port_base=port_base), tmp_path / "c",
                 workers=1, quiet=True)
    rows = {r["condition"].split("@")[0]: r for r in read_table(tmp_path / "c").to_pylist()}
    out = tmp_path / "t1.json"
    done = subprocess.run([sys.executable, "-m", "rcc_supervisor.cli", "experiment", "table1", "--runs", "1",
                           "--seed", "4242", "--lcm-url", lcm_url, "--json", str(out)],
                          capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, done.stdout[-2000:] + done.stderr[-2000:]
    conditions = json.loads(out.read_text())["conditions"]
    assert set(conditions) == set(rows)
    for key, (run,) in conditions.items():
        row = rows[key]
        assert run["world_seed"] == row["seed"] == json.loads(row["initial_conditions"])["world_seed"], (key, run, row)
        assert run["failed"] == (row["outcome"] == "failure"), (key, run, row)
        if not run["failed"]:
            assert (run["mean"], run["std"]) == (row["mean"], row["std"]), (key, run, row)
