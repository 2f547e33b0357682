"""The experiments a campaign can run, as seeded trials: what trial i is, from (seed S, i) alone.

Trial i of a campaign with conditions C_0..C_{n-1} is repetition r = i // n of condition
C_{i mod n}. Every condition's repetition r shares its world (drawn from (S, r) and, for Tables I
and II, the distance), so conditions are compared pairwise, as in the paper. Nothing about trial
i depends on which trials ran before it, on which worker, or in which order: the executive's
RESET_WORLD restarts every stream and phase from the world's seed.

Each experiment turns one trial into one row of the results store (campaign/store.py), with the
columns the store declares: outcome "ok", "failure" (formation, alignment or placement: the
physics or the procedure) or "error" (the harness: raised as HarnessError, retried once).
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field

import numpy as np

from ..alignment import Procedure
from ..executive_link import NoExecutive
from ..experiments import alignment, transport
from ..mission.outcome import ERROR, SUCCESS
from ..mission.truth import TruthMonitor

NAN = math.nan


class HarnessError(RuntimeError):
    """The harness failed (no executive, lost answers, a refused command): not a result."""


@dataclass(frozen=True)
class Experiment:
    name: str
    description: str
    conditions: tuple[str, ...]
    executive_overrides: tuple[str, ...] = ()
    uses_scenario: bool = False
    run: object = field(default=None, repr=False, compare=False)  # (host, spec, trial) -> row

    def locate(self, trial: int) -> tuple[str, int]:
        """(condition, repetition) of trial `trial`."""
        return self.conditions[trial % len(self.conditions)], trial // len(self.conditions)


# A transport record's statistics, stored under the same names (campaign/store.py).
STATISTIC_COLUMNS = ("mean", "std", "std_raw", "law_error_mean", "law_error_std")


def base_row(condition: str, repetition: int) -> dict:
    return {"condition": condition, "repetition": repetition, "outcome": "ok", "failure_kind": "",
            "reason": "", "mean": NAN, "std": NAN, "std_raw": NAN, "law_error_mean": NAN, "law_error_std": NAN,
            "stats_ticks": 0, "iterations": 0,
            "alignment_error_srr_m": NAN, "alignment_error_srr2k_m": NAN, "formation_error_along_m": NAN,
            "formation_error_lateral_m": NAN, "initial_conditions": {},
            "statistics": {}, "simulated_s": NAN}


# -- Tables I and II (§4.1) ------------------------------------------------------------------------
def _transport_conditions(spec: transport.TableSpec) -> tuple[str, ...]:
    return tuple(f"{c.key}@{d:+d}cm" for d in spec.distances_cm for c in transport.CONDITIONS)


def _run_transport(spec: transport.TableSpec):
    by_key = {c.key: c for c in transport.CONDITIONS}

    def run(host, campaign, trial: int) -> dict:
        experiment = EXPERIMENTS[campaign.experiment]
        condition_name, repetition = experiment.locate(trial)
        key, distance_text = condition_name.split("@")
        distance_cm = int(distance_text.removesuffix("cm"))
        # The world of repetition r at this distance: shared by the three conditions.
        world = transport.world_of(campaign.seed, spec, distance_cm, repetition)
        truth = TruthMonitor(host.link.lc)
        try:
            transport.execute(host.link, transport.Cmd.KIND_SET_ROLES, 10.0, leader=transport.LEADER)
            record = transport.run_once(host.link, spec, by_key[key], distance_cm, world, truth)
        except (transport.ExperimentError, NoExecutive, TimeoutError) as error:
            raise HarnessError(str(error)) from error
        finally:
            truth.close()
        row = base_row(condition_name, repetition)
        formation = record.get("formation_error_truth_m")
        if formation is None:
            raise HarnessError("no SIM_TRUTH at the motion's start and end: the formation error is unknown")
        row.update(formation_error_along_m=formation["along_track"], formation_error_lateral_m=formation["lateral"])
        # The wrench statistics: NaN where the run has none (the record's None).
        row.update({k: NAN if record[k] is None else record[k] for k in STATISTIC_COLUMNS})
        row.update(seed=world.seed, stats_ticks=record["stats_ticks"],
                   simulated_s=record["duration_s"],
                   initial_conditions={"world_seed": world.seed, "distance_cm": distance_cm,
                                       "formation_error_m": [world.formation_error_x_m,
                                                             world.formation_error_y_m]},
                   statistics={k: record[k] for k in ("achieved_cm", "first_tripped_rover", "first_trip_s")})
        if record["failed"]:
            safety = "safety stop" in (record["reason"] or "")
            if not safety:
                raise HarnessError(f"motion failed without a safety stop: {record['reason']}")
            row.update(outcome="failure", failure_kind="formation", reason=record["reason"])
        return row

    return run


# -- Table III (§4.2) and the mission ---------------------------------------------------------------
def _run_table3(host, campaign, trial: int) -> dict:
    experiment = EXPERIMENTS[campaign.experiment]
    condition, repetition = experiment.locate(trial)
    distribution = alignment.Distribution(max_yaw_rad=math.radians(campaign.max_angle_deg))
    result = alignment.run_trial(host.link, host.settings.values, Procedure(condition), repetition,
                                 campaign.seed, distribution, progress=lambda _line: None)
    return _mission_row(condition, repetition, result)


def _mission_row(condition: str, repetition: int, result: dict) -> dict:
    if result["outcome"] == ERROR:
        raise HarnessError(result["reason"])
    row = base_row(condition, repetition)
    errors = result.get("alignment_error_m") or {}
    row.update(seed=result.get("seed") if result.get("seed") is not None else -1,
               iterations=int(result.get("iterations", 0)),
               alignment_error_srr_m=float(errors.get("srr", NAN)),
               alignment_error_srr2k_m=float(errors.get("srr2k", NAN)),
               initial_conditions=result.get("initial_condition") or {},
               statistics={"lost_sight_of_both": bool(result.get("lost_sight_of_both", False)),
                           "redraws": int(result.get("redraws", 0))},
               simulated_s=float(result.get("simulated_s", NAN)), reason=result.get("reason", ""))
    if result["outcome"] != SUCCESS:
        row.update(outcome="failure", failure_kind=result["outcome"].removesuffix("_failure"))
    return row


def _run_mission(host, campaign, trial: int) -> dict:
    from ..mission.sequence import Mission
    from ..mission.outcome import MissionFailure
    from ..mission.state_publisher import StatePublisher
    from ..mission.team_client import TeamClient
    from ..mission.truth import TruthMonitor

    condition, repetition = EXPERIMENTS[campaign.experiment].locate(trial)
    world_seed = int(np.random.default_rng([campaign.seed, repetition]).integers(0, 2**31 - 1))
    client = TeamClient.from_settings(host.link, host.settings.values)
    truth = TruthMonitor(host.link.lc)
    try:
        client.execute(transport.Cmd.KIND_RESET_WORLD, "reset the world", world_seed=world_seed)
        mission = Mission(client, host.settings.values, truth, StatePublisher(host.link), Procedure(condition),
                          progress=lambda _line: None)
        try:
            mission.run_single_beam()
            outcome, reason = SUCCESS, "beam placed, seated by the vision check"
        except MissionFailure as failure:
            outcome, reason = failure.kind, failure.reason
    except MissionFailure as failure:
        raise HarnessError(failure.reason) from failure
    finally:
        truth.close()
        client.close()
    record = mission.record
    iterations = sum(record.iterations.values())
    return _mission_row(condition, repetition, {
        "outcome": outcome, "reason": reason, "seed": world_seed, "iterations": iterations,
        "alignment_error_m": record.alignment_error_m, "lost_sight_of_both": record.lost_sight_of_both,
        "simulated_s": client.counts.simulated_s})


EXPERIMENTS: dict[str, Experiment] = {
    "table1": Experiment("table1", "Table I: 300 cm drives, three conditions (§4.1)",
                         _transport_conditions(transport.TABLE_I), run=_run_transport(transport.TABLE_I)),
    "table2": Experiment("table2", "Table II: ±80 cm crabs, three conditions (§4.1)",
                         _transport_conditions(transport.TABLE_II), run=_run_transport(transport.TABLE_II)),
    "table3": Experiment("table3", "Table III: alignment and placement from random initial conditions (§4.2)",
                         (Procedure.DESCRIBED.value, Procedure.PREVIOUS.value),
                         executive_overrides=("world.start_grasped=true",), run=_run_table3),
    "mission": Experiment("mission", "the single-beam mission end to end (rcc run)", (Procedure.DESCRIBED.value,),
                          uses_scenario=True, run=_run_mission),
}


def timed(run, host, campaign, trial: int) -> dict:
    started = time.monotonic()
    row = run(host, campaign, trial)
    row["wall_s"] = time.monotonic() - started
    return row
