"""§4.1, Tables I and II: carrying a beam in rigid formation (the paper's cooperative transport).

Protocol (the paper's, through the real executive over LCM): the follower (SRR2K) on the right;
the formation references are captured once, when the executive starts, and never reset; every
run starts in a freshly built world (its own seed: terrain, kinematic errors, sensor noise) with
the follower placed with a small random formation error — the paper's "repositioned ... but the
reference force/torque is not reset". Each condition runs the same worlds (run i of every
condition shares its seed and formation error), so conditions are compared pairwise.

Statistic: mean ± σ of the follower's averaged T_Z (Table I) or F_Y (Table II) per action tick
(the 20-sample averages the controller sees), from motion.stats_settle_time_s after the leader
starts until the leader begins to decelerate (computed by the executive and reported in the
motion result). A run stopped by a safety monitor is a "Failure". Beside it, each run records the
formation error from SIM_TRUTH (the follower's chassis relative to the leader's, along track and
lateral in the team's start frame, its change from the start to the end of the run), and, for
controlled runs, the Figure 7/8 numbers: the follower's lowest commanded speed during the
leader's delay and how long after the leader starts it is back within 10 % of V_B. The document
says under which link (latency, loss, clock skew) the table was run.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass

import numpy as np

import rcc

from ..executive_link import ExecutiveLink
from ..mission.truth import TruthMonitor
from ..status_recorder import StatusRecorder
from ..viewers.scene import yaw_of

Cmd = rcc.command_t
Result = rcc.motion_result_t

FOLLOWER = "srr2k"     # on the right (§4.1)
FOLLOWER_INDEX = 1     # motion_result_t per-rover arrays: 0 = SRR, 1 = SRR2K
LEADER = "srr"
# The paper's "small initial offsets in formation" after repositioning "to reduce forces and
# torques": mostly along the direction of travel (what the drive's velocity control corrects);
# the spacing error is kept small since a drive cannot correct it (a 1 mm spacing error is
# already 2.35 N against the wrist's 2350 N/m lateral stiffness, world.wrist).
FORMATION_ERROR_SIGMA_X_M = 0.003
FORMATION_ERROR_SIGMA_Y_M = 0.0002


@dataclass(frozen=True)
class Condition:
    key: str
    title: str
    velocity_control: bool
    leader_delay_s: float
    formation_law: int = Cmd.FORMATION_PAPER


# The paper's three conditions run its law by name (whatever control.formation says), and the
# formation steering (docs/steering.md) runs beside them on the same worlds.
CONDITIONS = (
    Condition("velocity_control", "Velocity Control", True, 2.0),
    Condition("no_control_no_delay", "No Control, No Delay", False, 0.0),
    Condition("no_control_delay", "No Control, Delay", False, 2.0),
    Condition("steering", "Velocity Control + Steering", True, 2.0, Cmd.FORMATION_STEERING),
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


def world_of(seed: int, spec: TableSpec, distance_cm: int, repetition: int) -> World:
    """The world of one (distance, repetition), from the one seed and those two alone: the same
    world in `rcc experiment` and in a campaign's trial (campaign/trials.py), so the
    calibration report and `rcc campaign run` measure the same worlds for a seed."""
    return draw_world(np.random.default_rng([seed, repetition, spec.distances_cm.index(distance_cm)]))


def draw_worlds(seed: int, spec: TableSpec, runs: int) -> dict[tuple[int, int], World]:
    """One world per (distance, repetition) (world_of)."""
    return {(distance, rep): world_of(seed, spec, distance, rep)
            for distance in spec.distances_cm for rep in range(runs)}


def follower_relative_xy(truth: TruthMonitor, sample=None) -> tuple[float, float] | None:
    """The follower's chassis position relative to the leader's (world x, y; the team starts at
    yaw 0, so x is along track and y lateral), from `sample` or else the latest SIM_TRUTH."""
    bodies = truth.bodies(sample)
    if f"{FOLLOWER}/chassis" not in bodies or f"{LEADER}/chassis" not in bodies:
        return None
    f, le = bodies[f"{FOLLOWER}/chassis"][0], bodies[f"{LEADER}/chassis"][0]
    return float(f[0] - le[0]), float(f[1] - le[1])


def relative_formation(truth: rcc.sim_truth_t, part: str) -> np.ndarray:
    """The follower's `part` ("gripper" or "chassis") relative to the leader's, in the team frame
    (x along the mean chassis heading, y left), m."""
    idx = {n: i for i, n in enumerate(truth.body_names)}
    lead, follow = truth.position_m[idx[f"{LEADER}/{part}"]], truth.position_m[idx[f"{FOLLOWER}/{part}"]]
    yl = yaw_of(truth.quaternion_wxyz[idx[f"{LEADER}/chassis"]])
    yf = yaw_of(truth.quaternion_wxyz[idx[f"{FOLLOWER}/chassis"]])
    heading = math.atan2(math.sin(yl) + math.sin(yf), math.cos(yl) + math.cos(yf))
    c, s = math.cos(heading), math.sin(heading)
    dx, dy = follow[0] - lead[0], follow[1] - lead[1]
    return np.array([c * dx + s * dy, -s * dx + c * dy])


def speed_profile_numbers(series, delay_s: float, base_speed_mps: float) -> dict:
    """Fig. 7/8: the follower's lowest commanded speed during the leader's delay (fraction of V_B)
    and the time after the leader starts until it stays within 10 % of V_B for 5 s."""
    a = series[FOLLOWER].arrays()
    t, v = a["time_s"], np.abs(a["commanded_velocity_mps"])
    moving = np.nonzero(v > 0.0)[0]
    if len(moving) == 0 or base_speed_mps <= 0.0:
        return {"min_speed_during_delay_of_vb": None, "recovery_s": None}
    t0 = t[moving[0]]
    during = (t >= t0 + 0.5) & (t <= t0 + delay_s + 0.3)
    low = float(v[during].min() / base_speed_mps) if during.any() else None
    near = np.abs(v - base_speed_mps) <= 0.1 * base_speed_mps
    recovery = None
    after = np.nonzero(t >= t0 + delay_s)[0]
    for i in after:
        window = (t >= t[i]) & (t <= t[i] + 5.0)
        if near[window].all() and t[window][-1] >= t[i] + 4.5:
            recovery = float(t[i] - (t0 + delay_s))
            break
    return {"min_speed_during_delay_of_vb": low, "recovery_s": recovery}


def run_record(spec: TableSpec, distance_cm: int, result: rcc.motion_result_t, world: World) -> dict:
    failed = result.status != Result.STATUS_DONE
    if spec.quantity == "torque_z":
        mean = result.torque_z_mean_nm[FOLLOWER_INDEX]
        std = result.torque_z_std_nm[FOLLOWER_INDEX]
        std_raw = result.torque_z_raw_std_nm[FOLLOWER_INDEX]
        # Eq. 5's E_D: T_Z - T_Z0 less T_FY = l·F_Y, the part a lateral force makes
        law_mean = result.drive_error_mean_nm[FOLLOWER_INDEX]
        law_std = result.drive_error_std_nm[FOLLOWER_INDEX]
    else:
        mean = result.force_y_mean_n[FOLLOWER_INDEX]
        std = result.force_y_std_n[FOLLOWER_INDEX]
        std_raw = result.force_y_raw_std_n[FOLLOWER_INDEX]
        law_mean, law_std = mean, std  # Eq. 6's E_C is F_Y - F_Y0 itself
    ticks = int(result.stats_ticks[FOLLOWER_INDEX])
    return {
        "distance_cm": distance_cm,
        "mean": float(mean) if ticks > 0 else None,
        "std": float(std) if ticks > 0 else None,  # over the 20-sample averages (one per tick)
        "std_raw": float(std_raw) if ticks > 0 else None,  # over the raw 200 Hz samples
        # the follower law's own error E over the same ticks (Eq. 5 for a drive, Eq. 6 for a crab)
        "law_error_mean": float(law_mean) if ticks > 0 else None,
        "law_error_std": float(law_std) if ticks > 0 else None,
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
             world: World, truth: TruthMonitor | None = None) -> dict:
    """One run: the world rebuilt from its seed, the follower displaced by its formation error,
    then the drive or crab under the condition. Depends on its arguments alone (a reset restarts
    every stream of the executive from the world's seed). With `truth`, the record also holds the
    change of the follower's position relative to the leader over the run (SIM_TRUTH)."""
    reset = execute(link, Cmd.KIND_RESET_WORLD, 60.0, world_seed=world.seed,
                    formation_error_x_m=world.formation_error_x_m,
                    formation_error_y_m=world.formation_error_y_m)
    if reset.status != Result.STATUS_DONE:
        raise ExperimentError(f"world reset failed: {reset.reason}")
    if truth:
        truth.mark()  # the executive publishes SIM_TRUTH as the motion starts and as it ends
    result = execute(link, spec.kind, 1800.0, distance_m=distance_cm / 100.0,
                     velocity_control=condition.velocity_control,
                     leader_delay_s=condition.leader_delay_s, formation_law=condition.formation_law)
    # Everything the motion published reached this LCM instance before its result (the executive
    # drains its records first), so the last status tick and truth are in.
    first, last = (truth.first_since_mark, truth.latest) if truth else (None, None)
    start = follower_relative_xy(truth, first) if first else None
    end = follower_relative_xy(truth, last) if last else None
    record = run_record(spec, distance_cm, result, world)
    if start is not None and end is not None:
        record["formation_error_truth_m"] = {"along_track": end[0] - start[0], "lateral": end[1] - start[1]}
        moved = relative_formation(last, "gripper") - relative_formation(first, "gripper")
        record["gripper_error_m"] = [float(moved[0]), float(moved[1])]
    return record


def run_condition(link: ExecutiveLink, recorder: StatusRecorder, spec: TableSpec, condition: Condition,
                  worlds: dict[tuple[int, int], World], runs: int, progress=print,
                  truth: TruthMonitor | None = None, base_speed_mps: float = 0.0) -> tuple[list[dict], dict]:
    """Every repetition of one condition, in order. Returns the runs and their status series."""
    records, series = [], {}
    for distance in spec.distances_cm:
        for rep in range(runs):
            world = worlds[(distance, rep)]
            recorder.take()
            record = run_once(link, spec, condition, distance, world, truth)
            series[(distance, rep)] = recorder.take()
            if condition.velocity_control:
                record.update(speed_profile_numbers(series[(distance, rep)], condition.leader_delay_s,
                                                    base_speed_mps))
            records.append(record)
            progress(f"  {condition.title:<22} {distance:+5d} cm run {rep + 1}: {format_cell(record)}")
    return records, series


def format_cell(record: dict) -> str:
    if record["failed"]:
        return "Failure"
    if record["mean"] is None:
        return "n/a"
    return f"{record['mean']:.2f} ± {record['std']:.2f}"


def run_table(link: ExecutiveLink, spec: TableSpec, seed: int, runs: int, progress=print,
              conditions_wanted: tuple[str, ...] | None = None, link_conditions: dict | None = None,
              base_speed_mps: float = 0.0) -> tuple[dict, dict]:
    """The whole table on one executive. Returns (the JSON document, the status series)."""
    recorder = StatusRecorder(link.lc, link.inbox)
    truth = TruthMonitor(link.lc, link.inbox)
    try:
        roles = execute(link, Cmd.KIND_SET_ROLES, 10.0, leader=LEADER)
        if roles.status != Result.STATUS_DONE:
            raise ExperimentError(f"set roles failed: {roles.reason}")
        worlds = draw_worlds(seed, spec, runs)
        conditions, series = {}, {}
        started = time.monotonic()
        for condition in CONDITIONS:
            if conditions_wanted and condition.key not in conditions_wanted:
                continue
            records, condition_series = run_condition(link, recorder, spec, condition, worlds, runs, progress,
                                                      truth, base_speed_mps)
            conditions[condition.key] = records
            series[condition.key] = condition_series
        wall_s = time.monotonic() - started
    finally:
        recorder.close()
        truth.close()
    simulated_s = sum(r["duration_s"] for records in conditions.values() for r in records)
    document = {
        "table": spec.name,
        "unit": spec.unit,
        "seed": seed,
        "runs_per_distance": runs,
        "follower": FOLLOWER,
        "link": link_conditions or {},
        "statistic": "mean and σ over the follower's 20-sample averages (one per action tick)",
        "conditions": conditions,
        # wall-clock figures stay outside "conditions" (determinism is checked on conditions)
        "wall_time_s": wall_s,
        "simulated_motion_s": simulated_s,
    }
    return document, series


def format_table(document: dict, spec: TableSpec) -> str:
    """The table in the paper's layout."""
    width = 24
    shown = [c for c in CONDITIONS if c.key in document["conditions"]]
    lines = [f"Table {spec.name}: {spec.title} ({spec.unit.replace('·', '-')})", ""]
    lines.append("Distance".ljust(10) + "".join(c.title.ljust(width) for c in shown))
    for distance in spec.distances_cm:
        rows = [[r for r in document["conditions"][c.key] if r["distance_cm"] == distance]
                for c in shown]
        for rep in range(max(len(column) for column in rows)):
            label = f"{distance} cm" if rep == 0 else ""
            cells = [format_cell(column[rep]) if rep < len(column) else "" for column in rows]
            lines.append(label.ljust(10) + "".join(cell.ljust(width) for cell in cells))
    lines.append("")
    lines.append("σ over the follower's 20-sample averages; " + format_link(document.get("link", {})))
    lines.extend(summary_lines(document))
    return "\n".join(lines)


def format_link(link: dict) -> str:
    if not link:
        return "link: config defaults"
    return ("link: latency {latency_s:g} s, loss {loss_probability:g}, follower clock skew "
            "{clock_offset_s:g} s + {clock_drift_ppm:g} ppm").format(**link)


def summary_lines(document: dict) -> list[str]:
    """Per condition: medians over the runs, failures, formation error from SIM_TRUTH."""
    out = []
    for key, records in document["conditions"].items():
        ok = [r for r in records if not r["failed"] and r["mean"] is not None]
        fails = sum(r["failed"] for r in records)
        line = f"{key}: {len(records)} runs, {fails} failed"
        if ok:
            line += (f"; median |mean| {np.median([abs(r['mean']) for r in ok]):.2f}, "
                     f"median σ {np.median([r['std'] for r in ok]):.2f}, max σ {max(r['std'] for r in ok):.2f}")
        errors = [r["formation_error_truth_m"] for r in records if "formation_error_truth_m" in r]
        if errors:
            line += (f"; SIM_TRUTH formation error at the end, median |along| "
                     f"{1000 * np.median([abs(e['along_track']) for e in errors]):.1f} mm, |lateral| "
                     f"{1000 * np.median([abs(e['lateral']) for e in errors]):.1f} mm")
        grippers = [r["gripper_error_m"] for r in records if r.get("gripper_error_m")]
        if grippers:
            line += (f" (chassis, world frame); grippers in the team frame, median |along| "
                     f"{1000 * np.median([abs(g[0]) for g in grippers]):.1f} mm, |lateral| "
                     f"{1000 * np.median([abs(g[1]) for g in grippers]):.1f} mm")
        lows = [r["min_speed_during_delay_of_vb"] for r in records if r.get("min_speed_during_delay_of_vb") is not None]
        if lows:
            rec = [r["recovery_s"] for r in records if r.get("recovery_s") is not None]
            line += (f"; Fig. 7/8: lowest speed in the delay median {np.median(lows):.2f}·V_B (max {max(lows):.2f}), "
                     f"back within 10 % in {len(rec)}/{len(lows)} runs, median {np.median(rec) if rec else float('nan'):.1f} s")
        out.append(line)
    return out
