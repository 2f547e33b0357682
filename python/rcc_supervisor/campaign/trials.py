"""A campaign's trials: what trial i of each experiment is, from (seed S, i) alone, and its row.

Trial i of a campaign with conditions C_0..C_{n-1} is repetition r = i // n of condition
C_{i mod n}. Every condition's repetition r shares its world (drawn from (S, r) and, for Tables I
and II, the distance), so conditions are compared pairwise, as in the paper. Nothing about trial
i depends on which trials ran before it, on which worker, or in which order: the executive's
RESET_WORLD restarts every stream and phase from the world's seed.

Each experiment (EXPERIMENTS: Tables I and II through experiments/beam_carry.py, Table III
through experiments/alignment_trials.py, the mission through mission/runner.py) turns one trial
into one row of the results store (campaign/store.py), with the columns the store declares:
outcome "ok", "failure" (formation, alignment or placement: the physics or the procedure) or
"error" (the harness: raised as HarnessError, retried once).
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field

import numpy as np

import rcc

from ..alignment import Procedure
from ..executive_link import NoExecutive
from ..experiments import alignment_trials, beam_carry, formation_trials
from ..mission.outcome import ERROR, SUCCESS
from ..mission.runner import MissionResult, Steps, quiet, run_mission
from ..mission.truth import TruthMonitor

Cmd = rcc.command_t
NAN = math.nan


class HarnessError(RuntimeError):
    """The harness failed (no executive, lost answers, a refused command): not a result."""


@dataclass(frozen=True)
class Experiment:
    name: str
    description: str
    conditions: tuple[str, ...]
    executive_overrides: tuple[str, ...] = ()
    scenario: str = ""            # config/scenarios/<scenario>.toml under the configuration; "": none
    run: object = field(default=None, repr=False, compare=False)  # (host, spec, trial) -> row

    def locate(self, trial: int) -> tuple[str, int]:
        """(condition, repetition) of trial `trial`."""
        return self.conditions[trial % len(self.conditions)], trial // len(self.conditions)


# A beam-carry record's statistics, stored under the same names (campaign/store.py).
STATISTIC_COLUMNS = ("mean", "std", "std_raw", "law_error_mean", "law_error_std")


def base_row(condition: str, repetition: int) -> dict:
    return {"condition": condition, "repetition": repetition, "outcome": "ok", "failure_kind": "",
            "reason": "", "mean": NAN, "std": NAN, "std_raw": NAN, "law_error_mean": NAN, "law_error_std": NAN,
            "stats_ticks": 0, "iterations": 0,
            "alignment_error_srr_m": NAN, "alignment_error_srr2k_m": NAN, "formation_error_along_m": NAN,
            "formation_error_lateral_m": NAN, "initial_conditions": {},
            "statistics": {}, "simulated_s": NAN}


# -- Tables I and II (§4.1) ------------------------------------------------------------------------
def _carry_conditions(spec: beam_carry.TableSpec) -> tuple[str, ...]:
    return tuple(f"{c.key}@{d:+d}cm" for d in spec.distances_cm for c in beam_carry.CONDITIONS)


def _run_carry(spec: beam_carry.TableSpec):
    by_key = {c.key: c for c in beam_carry.CONDITIONS}

    def run(host, campaign, trial: int) -> dict:
        experiment = EXPERIMENTS[campaign.experiment]
        condition_name, repetition = experiment.locate(trial)
        key, distance_text = condition_name.split("@")
        distance_cm = int(distance_text.removesuffix("cm"))
        # The world of repetition r at this distance: shared by every condition.
        world = beam_carry.world_of(campaign.seed, spec, distance_cm, repetition)
        truth = TruthMonitor(host.link.lc, host.link.inbox)
        try:
            beam_carry.execute(host.link, beam_carry.Cmd.KIND_SET_ROLES, 10.0, leader=beam_carry.LEADER)
            record = beam_carry.run_once(host.link, spec, by_key[key], distance_cm, world, truth)
        except (beam_carry.ExperimentError, NoExecutive, TimeoutError) as error:
            raise HarnessError(str(error)) from error
        finally:
            truth.close()
        return _carry_row(condition_name, repetition, distance_cm, world, record)

    return run


def _carry_row(condition_name: str, repetition: int, distance_cm: int, world: beam_carry.World,
               record: dict) -> dict:
    """A drive's or a crab's row; a motion that failed without a safety stop is the harness's."""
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
               statistics={**{k: record[k] for k in ("achieved_cm", "first_tripped_rover", "first_trip_s")},
                           "gripper_error_m": record.get("gripper_error_m")})
    if record["failed"]:
        safety = "safety stop" in (record["reason"] or "")
        if not safety:
            raise HarnessError(f"motion failed without a safety stop: {record['reason']}")
        row.update(outcome="failure", failure_kind="formation", reason=record["reason"])
    return row


# -- Formation trials: carried drives and team turns under each law (docs/steering.md) ------------
def _run_formation(host, campaign, trial: int) -> dict:
    condition_name, repetition = EXPERIMENTS[campaign.experiment].locate(trial)
    condition = formation_trials.FormationCondition.parse(condition_name)
    world_seed = formation_trials.world_seed_of(campaign.seed, repetition)
    try:
        record = formation_trials.run_trial(host.link, condition, world_seed)
    except (beam_carry.ExperimentError, NoExecutive, TimeoutError) as error:
        raise HarnessError(str(error)) from error
    row = base_row(condition_name, repetition)
    along, lateral = record["gripper_error_m"]
    row.update(seed=world_seed, simulated_s=record["duration_s"], initial_conditions={"world_seed": world_seed},
               formation_error_along_m=along, formation_error_lateral_m=lateral,
               statistics={k: record[k] for k in ("peak_torque_z_nm", "peak_force_y_n", "chassis_error_m",
                                                  "gyro_yaw_change_rad")})
    if not record["done"]:
        if not record["safety_stop"]:
            raise HarnessError(f"motion failed without a safety stop: {record['reason']}")
        row.update(outcome="failure", failure_kind="formation", reason=record["reason"])
    return row


# -- Table III (§4.2) and the mission ---------------------------------------------------------------
def _run_table3(host, campaign, trial: int) -> dict:
    condition, repetition = EXPERIMENTS[campaign.experiment].locate(trial)
    distribution = alignment_trials.Distribution(max_yaw_rad=math.radians(campaign.max_angle_deg))
    done = alignment_trials.run_trial(host.link, host.settings.values, Procedure(condition), repetition,
                                      campaign.seed, distribution, progress=quiet)
    ic = done.initial_condition
    return _mission_row(condition, repetition, done.result, seed=ic.world_seed if ic else None,
                        initial_conditions=ic.as_dict() if ic else {}, redraws=done.redraws)


def _run_mission(host, campaign, trial: int) -> dict:
    condition, repetition = EXPERIMENTS[campaign.experiment].locate(trial)
    world_seed = int(np.random.default_rng([campaign.seed, repetition]).integers(0, 2**31 - 1))

    def reset(client) -> None:
        client.execute(Cmd.KIND_RESET_WORLD, "reset the world", world_seed=world_seed)

    result = run_mission(host.link, host.settings.values, Procedure(condition), Steps.SINGLE_BEAM, prepare=reset)
    if result.record is None:   # the reset failed: the harness's
        raise HarnessError(result.reason)
    return _mission_row(condition, repetition, result, seed=world_seed)


def _run_build(host, campaign, trial: int) -> dict:
    """One whole build in a world reset to the trial's seed, from a site map surveyed with the
    default error from the same seed; the per-beam rows go into the row's statistics."""
    from ..construction.build_run import run_build
    from ..construction.site_map import SiteMap

    condition, repetition = EXPERIMENTS[campaign.experiment].locate(trial)
    world_seed = int(np.random.default_rng([campaign.seed, repetition]).integers(0, 2**31 - 1))
    settings = host.settings.values
    site = SiteMap.from_settings(settings).surveyed(world_seed)
    done = run_build(host.link, settings, site, Procedure(condition), world_seed=world_seed)
    if done.outcome == ERROR:
        raise HarnessError(done.reason)
    row = base_row(condition, repetition)
    rec = done.record
    row.update(seed=world_seed, iterations=sum(sum(b.iterations.values()) for b in rec.beams),
               simulated_s=float(done.simulated_s), reason=done.reason,
               statistics={**rec.structure(), "beams": [b.row() for b in rec.beams],
                           "robot_contacts": len(rec.robot_contacts()), "contact_episodes": rec.contact_episodes})
    if done.outcome != SUCCESS:
        row.update(outcome="failure", failure_kind=done.outcome.removesuffix("_failure"))
    return row


def _mission_row(condition: str, repetition: int, result: MissionResult, *, seed: int | None,
                 initial_conditions: dict | None = None, redraws: int = 0) -> dict:
    """A mission's or a Table III trial's row; an "error" outcome is the harness's (HarnessError)."""
    if result.outcome == ERROR:
        raise HarnessError(result.reason)
    row = base_row(condition, repetition)
    errors = result.alignment_error_m
    row.update(seed=seed if seed is not None else -1, iterations=int(result.total_iterations),
               alignment_error_srr_m=float(errors.get("srr", NAN)),
               alignment_error_srr2k_m=float(errors.get("srr2k", NAN)),
               initial_conditions=initial_conditions or {},
               statistics={"lost_sight_of_both": bool(result.lost_sight_of_both), "redraws": int(redraws),
                           "transport_leader_peak_torque_z_nm": result.leader_peak_torque_z_nm("transport"),
                           "peaks": result.peaks},
               simulated_s=float(result.simulated_s), reason=result.reason)
    if result.outcome != SUCCESS:
        row.update(outcome="failure", failure_kind=result.outcome.removesuffix("_failure"))
    return row


EXPERIMENTS: dict[str, Experiment] = {
    "table1": Experiment("table1", "Table I: 300 cm drives, the paper's three conditions and the steering (§4.1)",
                         _carry_conditions(beam_carry.TABLE_I), run=_run_carry(beam_carry.TABLE_I)),
    "table2": Experiment("table2", "Table II: ±80 cm crabs, the paper's three conditions and the steering (§4.1)",
                         _carry_conditions(beam_carry.TABLE_II), run=_run_carry(beam_carry.TABLE_II)),
    "table3": Experiment("table3", "Table III: alignment and placement from random initial conditions (§4.2)",
                         (Procedure.DESCRIBED.value, Procedure.PREVIOUS.value),
                         executive_overrides=("world.start_grasped=true",), run=_run_table3),
    "formation": Experiment("formation", "10 m carried drives, ±90°, ±180° team turns and turns then drives under each formation law",
                            formation_trials.CONDITION_NAMES, executive_overrides=("motion.telemetry=true",),
                            run=_run_formation),
    "mission": Experiment("mission", "the single-beam mission end to end (rcc run)", (Procedure.DESCRIBED.value,),
                          scenario="single_beam", run=_run_mission),
    "build": Experiment("build", "the four-sided structure, 8 beams, from a site map surveyed 10 cm off (rcc build)",
                        (Procedure.DESCRIBED.value,), scenario="build",
                        # the rovers' statuses: the wrists the build relieves after turns and stops
                        executive_overrides=("motion.telemetry=true",), run=_run_build),
}


def timed(run, host, campaign, trial: int) -> dict:
    started = time.monotonic()
    row = run(host, campaign, trial)
    row["wall_s"] = time.monotonic() - started
    return row
