"""§4.1: cooperative transport in rigid formation, Tables I and II.

Protocol (the paper's, through the real executive over LCM): the follower (SRR2K) on the right;
the formation references are captured once, when the executive starts, and never reset; every
run starts in a freshly built world (its own seed: terrain, kinematic errors, sensor noise) with
the follower placed with a small random formation error — the paper's "repositioned ... but the
reference force/torque is not reset". Each condition runs the same worlds (run i of every
condition shares its seed and formation error), so conditions are compared pairwise.

Statistic: mean ± σ of the follower's averaged T_Z (Table I) or F_Y (Table II) per action tick,
from motion.stats_settle_time_s after the leader starts until the leader begins to decelerate
(computed by the executive and reported in the motion result). A run stopped by a safety
monitor is a "Failure".
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np

import rcc

from ..executive_link import ExecutiveLink
from ..status_recorder import StatusRecorder

Cmd = rcc.command_t
Result = rcc.motion_result_t

FOLLOWER = "srr2k"     # on the right (§4.1)
FOLLOWER_INDEX = 1     # motion_result_t per-rover arrays: 0 = SRR, 1 = SRR2K
LEADER = "srr"
# The paper's "small initial offsets in formation" after repositioning "to reduce forces and
# torques": mostly along the direction of travel (what the drive's velocity control corrects);
# the spacing error is kept small since a drive cannot correct it (a 1 mm spacing error is
# already 5 N against the wrist's 5000 N/m lateral stiffness).
FORMATION_ERROR_SIGMA_X_M = 0.003
FORMATION_ERROR_SIGMA_Y_M = 0.0002


@dataclass(frozen=True)
class Condition:
    key: str
    title: str
    velocity_control: bool
    leader_delay_s: float


CONDITIONS = (
    Condition("velocity_control", "Velocity Control", True, 2.0),
    Condition("no_control_no_delay", "No Control, No Delay", False, 0.0),
    Condition("no_control_delay", "No Control, Delay", False, 2.0),
)


@dataclass(frozen=True)
class TableSpec:
    name: str               # "I" or "II"
    title: str
    unit: str
    kind: int               # command_t.KIND_DRIVE or KIND_CRAB
    distances_cm: tuple[int, ...]
    default_runs: int
    quantity: str           # "torque_z" or "force_y"


TABLE_I = TableSpec("I", "Forward Drive Results", "N·m", Cmd.KIND_DRIVE, (300,), 5, "torque_z")
TABLE_II = TableSpec("II", "Crabbing Results", "N", Cmd.KIND_CRAB, (80, -80), 3, "force_y")
TABLES = {"table1": TABLE_I, "table2": TABLE_II}


@dataclass(frozen=True)
class World:
    """The world of one repetition: shared by every condition."""

    seed: int
    formation_error_x_m: float
    formation_error_y_m: float


def draw_world(rng: np.random.Generator) -> World:
    error = np.clip(rng.normal(0.0, [FORMATION_ERROR_SIGMA_X_M, FORMATION_ERROR_SIGMA_Y_M]), -0.02, 0.02)
    return World(int(rng.integers(0, 2**31 - 1)), float(error[0]), float(error[1]))


def draw_worlds(seed: int, spec: TableSpec, runs: int) -> dict[tuple[int, int], World]:
    """One world per (distance, repetition), drawn from the one seed in a fixed order."""
    rng = np.random.default_rng(seed)
    return {(distance, rep): draw_world(rng) for distance in spec.distances_cm for rep in range(runs)}


def run_record(spec: TableSpec, distance_cm: int, result: rcc.motion_result_t, world: World) -> dict:
    failed = result.status != Result.STATUS_DONE
    if spec.quantity == "torque_z":
        mean = result.torque_z_mean_nm[FOLLOWER_INDEX]
        std = result.torque_z_std_nm[FOLLOWER_INDEX]
    else:
        mean = result.force_y_mean_n[FOLLOWER_INDEX]
        std = result.force_y_std_n[FOLLOWER_INDEX]
    ticks = int(result.stats_ticks[FOLLOWER_INDEX])
    return {
        "distance_cm": distance_cm,
        "mean": float(mean) if ticks > 0 else None,
        "std": float(std) if ticks > 0 else None,
        "failed": failed,
        "reason": result.reason if failed else None,
        "first_tripped_rover": result.first_tripped_rover or None,
        "first_trip_s": result.first_trip_utime * 1e-6 if result.first_tripped_rover else None,
        "stats_ticks": ticks,
        "achieved_cm": [round(result.srr_achieved_m * 100, 3), round(result.srr2k_achieved_m * 100, 3)],
        "duration_s": result.duration_s,
        "world_seed": world.seed,
        "formation_error_m": [world.formation_error_x_m, world.formation_error_y_m],
    }


class ExperimentError(RuntimeError):
    pass


def execute(link: ExecutiveLink, kind: int, timeout_s: float, **fields) -> rcc.motion_result_t:
    """One command to its result; re-sent (same bytes, never re-executed) when UDP loses the ack
    or the result."""
    exchange = link.request(kind, timeout_s=5.0, resend_after_s=0.5, **fields)
    if not exchange.ack.accepted:
        raise ExperimentError(f"executive refused {fields}: {exchange.ack.reason}")
    return link.wait_result(exchange, timeout_s, resend_after_s=2.0)


def run_once(link: ExecutiveLink, spec: TableSpec, condition: Condition, distance_cm: int,
             world: World) -> dict:
    """One run: the world rebuilt from its seed, the follower displaced by its formation error,
    then the drive or crab under the condition. Depends on its arguments alone (a reset restarts
    every stream of the executive from the world's seed)."""
    reset = execute(link, Cmd.KIND_RESET_WORLD, 60.0, world_seed=world.seed,
                    formation_error_x_m=world.formation_error_x_m,
                    formation_error_y_m=world.formation_error_y_m)
    if reset.status != Result.STATUS_DONE:
        raise ExperimentError(f"world reset failed: {reset.reason}")
    result = execute(link, spec.kind, 600.0, distance_m=distance_cm / 100.0,
                     velocity_control=condition.velocity_control,
                     leader_delay_s=condition.leader_delay_s)
    return run_record(spec, distance_cm, result, world)


def run_condition(link: ExecutiveLink, recorder: StatusRecorder, spec: TableSpec, condition: Condition,
                  worlds: dict[tuple[int, int], World], runs: int, progress=print) -> tuple[list[dict], dict]:
    """Every repetition of one condition, in order. Returns the runs and their status series."""
    records, series = [], {}
    for distance in spec.distances_cm:
        for rep in range(runs):
            world = worlds[(distance, rep)]
            recorder.take()
            record = run_once(link, spec, condition, distance, world)
            link.spin(0.05)  # the last status ticks
            records.append(record)
            series[(distance, rep)] = recorder.take()
            progress(f"  {condition.title:<22} {distance:+5d} cm run {rep + 1}: {format_cell(record)}")
    return records, series


def format_cell(record: dict) -> str:
    if record["failed"]:
        return "Failure"
    if record["mean"] is None:
        return "n/a"
    return f"{record['mean']:.2f} ± {record['std']:.2f}"


def run_table(link: ExecutiveLink, spec: TableSpec, seed: int, runs: int, progress=print) -> tuple[dict, dict]:
    """The whole table on one executive. Returns (the JSON document, the status series)."""
    recorder = StatusRecorder(link.lc)
    try:
        roles = execute(link, Cmd.KIND_SET_ROLES, 10.0, leader=LEADER)
        if roles.status != Result.STATUS_DONE:
            raise ExperimentError(f"set roles failed: {roles.reason}")
        worlds = draw_worlds(seed, spec, runs)
        conditions, series = {}, {}
        started = time.monotonic()
        for condition in CONDITIONS:
            records, condition_series = run_condition(link, recorder, spec, condition, worlds, runs, progress)
            conditions[condition.key] = records
            series[condition.key] = condition_series
        wall_s = time.monotonic() - started
    finally:
        recorder.close()
    simulated_s = sum(r["duration_s"] for records in conditions.values() for r in records)
    document = {
        "table": spec.name,
        "unit": spec.unit,
        "seed": seed,
        "runs_per_distance": runs,
        "follower": FOLLOWER,
        "conditions": conditions,
        # wall-clock figures stay outside "conditions" (determinism is checked on conditions)
        "wall_time_s": wall_s,
        "simulated_motion_s": simulated_s,
    }
    return document, series


def format_table(document: dict, spec: TableSpec) -> str:
    """The table in the paper's layout."""
    width = 24
    lines = [f"Table {spec.name}: {spec.title} ({spec.unit.replace('·', '-')})", ""]
    lines.append("Distance".ljust(10) + "".join(c.title.ljust(width) for c in CONDITIONS))
    for distance in spec.distances_cm:
        rows = [[r for r in document["conditions"][c.key] if r["distance_cm"] == distance]
                for c in CONDITIONS]
        for rep in range(max(len(column) for column in rows)):
            label = f"{distance} cm" if rep == 0 else ""
            cells = [format_cell(column[rep]) if rep < len(column) else "" for column in rows]
            lines.append(label.ljust(10) + "".join(cell.ljust(width) for cell in cells))
    return "\n".join(lines)
