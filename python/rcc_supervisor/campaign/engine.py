"""`rcc campaign run`: a campaign's trials as Dask tasks, their rows into the results store.

Contract:
  - Without a scheduler address a distributed.LocalCluster with K worker processes (one thread
    each) runs on this host; with `scheduler` the same tasks go to an existing Dask cluster.
  - One task per trial: run_trial_task(campaign, i) on any worker gives the same row (apart from
    wall_s, worker and attempts) - trial i depends on (seed, i) alone (campaign/trials.py) and
    the executive runs in lockstep with its worker, so the machine's load changes nothing.
  - A harness problem (no executive, an answer lost for good, a crashed executive) is retried once
    on a fresh executive, then recorded as outcome "error" with its reason; never as a failure.
  - A worker that dies takes its executive with it (--exit-with-stdin); Dask re-runs its trial on
    another worker. The client records each trial once (campaign/store.py).
  - Progress on the terminal (rich): trials done, failures by kind, errors, throughput, ETA.
    Interrupted (Ctrl-C) the store keeps every finished trial; re-run with the same --out, the
    campaign resumes and runs only the missing trials.
"""

from __future__ import annotations

import hashlib
import json
import os
import time
from collections import Counter
from dataclasses import asdict, dataclass, field, replace

from .. import __version__
from .trials import EXPERIMENTS, HarnessError, timed
from .store import ResultStore


# What a campaign's executives publish (docs/tutorial.md §7). A trial's row is made of results,
# acks, observations and SIM_TRUTH at each motion's start and end; the per-tick wrench and status
# streams (50 of a drive's 64 messages per simulated second) would only cost both processes CPU.
# A replay records everything; the user's own overrides come after these and win.
QUIET_OVERRIDES = ("motion.telemetry=false", "motion.truth_every_ticks=0")
RECORDING_OVERRIDES = ("motion.telemetry=true", "motion.truth_every_ticks=1")


@dataclass(frozen=True)
class Campaign:
    experiment: str
    seed: int
    trials: int                       # repetitions per condition
    config_files: tuple[str, ...] = ()
    overrides: tuple[str, ...] = ()
    conditions: tuple[str, ...] = ()  # empty: all the experiment's conditions
    lcm_port_base: int = 7700
    lcm_ttl: int = 0                  # udpm ttl of the workers' URLs: 0 stays on this host, 1 crosses a switch
    max_angle_deg: float = 15.0
    name: str = ""
    config_hash: str = field(default="", compare=False)
    recording: bool = False           # every stream published (replay: the run folder's log)

    def chosen_conditions(self) -> tuple[str, ...]:
        return self.conditions or EXPERIMENTS[self.experiment].conditions

    def total_trials(self) -> int:
        return self.trials * len(EXPERIMENTS[self.experiment].conditions)

    def trial_indices(self) -> list[int]:
        """The trials of the chosen conditions (indices into the full experiment)."""
        experiment = EXPERIMENTS[self.experiment]
        chosen = set(self.chosen_conditions())
        return [i for i in range(self.total_trials()) if experiment.locate(i)[0] in chosen]

    def executive_arguments(self) -> tuple[list[str], list[str]]:
        experiment = EXPERIMENTS[self.experiment]
        files = list(self.config_files)
        if experiment.scenario:
            from ..mission.runner import scenario_path

            files = [str(scenario_path(experiment.scenario)), *files]
        published = RECORDING_OVERRIDES if self.recording else QUIET_OVERRIDES
        return files, [f"world.seed={self.seed}", *published, *experiment.executive_overrides, *self.overrides]

    def validated(self) -> Campaign:
        """This campaign with its configuration loaded once here: a bad file or override raises the
        configuration's own error before any worker starts; the digest becomes config_hash."""
        from ..settings import load_settings

        return replace(self, config_hash=load_settings(*self.executive_arguments()).digest)

    def identity(self) -> str:
        return hashlib.sha256(json.dumps(asdict(self), sort_keys=True).encode()).hexdigest()

    def definition(self) -> dict:
        return {**asdict(self), "version": __version__, "conditions": list(self.chosen_conditions())}


def run_trial_task(campaign: Campaign, trial: int) -> dict:
    """One trial on this worker's executive (campaign/host.py), retried once on a harness error."""
    from .host import host_for, worker_index

    host = host_for(campaign)
    run = EXPERIMENTS[campaign.experiment].run
    reasons = []
    for attempt in (1, 2):
        try:
            host.ensure_running()
            row = timed(run, host, campaign, trial)
            row["attempts"] = attempt
            break
        except Exception as error:  # noqa: BLE001 - every harness problem is recorded, none is lost
            kind = "harness" if isinstance(error, HarnessError) else type(error).__name__
            reasons.append(f"attempt {attempt}: {kind}: {error}")
            host.close()  # a fresh executive for the retry and the next trial
    else:
        condition, repetition = EXPERIMENTS[campaign.experiment].locate(trial)
        from .trials import base_row

        row = base_row(condition, repetition)
        row.update(outcome="error", reason="; ".join(reasons), seed=-1, wall_s=float("nan"), attempts=2)
    row.update(campaign=campaign.name, experiment=campaign.experiment, trial=trial, version=__version__,
               config_hash=campaign.config_hash, worker=f"{os.uname().nodename}:{worker_index()}")
    return row


# A local cluster's workers run one trial at a time and nobody reads their dashboard: the
# statistical profiler (a stack walk of every thread each 10 ms), the GIL monitor and a system
# monitor reading disk counters twice a second only take CPU from the executives the trials wait
# for. A remote cluster keeps its own settings.
LOCAL_WORKER_CONFIG = {"distributed.worker.profile.enabled": False,
                       "distributed.admin.system-monitor.gil.enabled": False,
                       "distributed.admin.system-monitor.disk": False,
                       "distributed.admin.system-monitor.interval": "2s"}


def open_client(workers: int | None, scheduler: str | None):
    import dask
    from distributed import Client, LocalCluster

    if scheduler:
        return Client(scheduler), None
    with dask.config.set(LOCAL_WORKER_CONFIG):
        cluster = LocalCluster(n_workers=workers or os.cpu_count() or 1, threads_per_worker=1, processes=True,
                               dashboard_address=None, silence_logs=40,
                               # the scheduler's HTTP endpoints on a free loopback port, not 8787:
                               # two campaigns (or a bench's two clusters) never collide
                               scheduler_kwargs={"dashboard": False, "dashboard_address": "127.0.0.1:0"})
    return Client(cluster), cluster


def run_campaign(campaign: Campaign, out_dir: str, workers: int | None = None, scheduler: str | None = None,
                 quiet: bool = False) -> dict:
    """Runs the missing trials; returns {"rows": n, "ran": n, "skipped": n, "wall_s": s}."""
    from distributed import as_completed

    store = ResultStore(out_dir)
    store.open(campaign.definition())
    done = store.finished_trials()
    todo = [i for i in campaign.trial_indices() if i not in done]
    summary = {"skipped": len(campaign.trial_indices()) - len(todo), "ran": 0}
    started = time.monotonic()
    tally = Counter()
    for row in store.rows():
        tally[_tally_key(row)] += 1
    if todo:
        client, cluster = open_client(workers, scheduler)
        try:
            futures = [client.submit(run_trial_task, campaign, i, key=f"{campaign.name}-{campaign.identity()[:8]}-{i}",
                                     pure=False) for i in todo]
            with _Progress(len(todo), summary["skipped"], tally, quiet) as progress:
                for future in as_completed(futures):
                    row = future.result()
                    if store.append(row):
                        summary["ran"] += 1
                        tally[_tally_key(row)] += 1
                    progress.advance(tally)
        finally:
            client.close()
            if cluster is not None:
                cluster.close()
            store.write_parquet()
    else:
        store.write_parquet()
    summary["rows"] = len(store.rows())
    summary["wall_s"] = time.monotonic() - started
    summary["tally"] = dict(tally)
    return summary


def _tally_key(row: dict) -> str:
    return row["outcome"] if row["outcome"] != "failure" else f"{row['failure_kind']} failure"


class _Progress:
    """Trials done, failures by kind, errors, throughput and ETA (rich)."""

    def __init__(self, total: int, skipped: int, tally: Counter, quiet: bool):
        self.total, self.skipped, self.quiet = total, skipped, quiet
        self.done = 0
        self.started = time.monotonic()

    def __enter__(self):
        if self.quiet:
            return self
        from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeRemainingColumn

        self.progress = Progress(TextColumn("[bold]trials"), BarColumn(), MofNCompleteColumn(),
                                 TimeRemainingColumn(), TextColumn("{task.fields[tally]}"))
        self.progress.start()
        self.task = self.progress.add_task("trials", total=self.total, tally="")
        return self

    def advance(self, tally: Counter) -> None:
        self.done += 1
        if self.quiet:
            return
        elapsed_h = (time.monotonic() - self.started) / 3600.0
        rate = self.done / elapsed_h if elapsed_h > 0 else 0.0
        counts = ", ".join(f"{k} {v}" for k, v in sorted(tally.items()))
        self.progress.update(self.task, advance=1, tally=f"{counts} | {rate:.0f} trials/h")

    def __exit__(self, *exc):
        if not self.quiet:
            self.progress.stop()
        return False
