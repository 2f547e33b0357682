"""§4.2, Table III: team alignment and beam placement from random initial conditions.

Protocol (the paper's, through the real executive over LCM): each trial rebuilds the world (its
own seed) with the team holding a beam in front of the structure at a random initial condition -
relative angle, range and lateral offset drawn uniformly, a small formation error - then sets the
formation references to that initial condition (§4.2: "the reference forces and torques are set to
the initial condition"), and runs alignment phases 1 and 2, placement and the vision check (the
mission's own steps, rcc_supervisor.mission.sequence). A draw from which neither rover sees the
structure is redrawn (§4.2: "positioned such that at least one rover can see the structure").
Both procedures run the same initial conditions, trial for trial.

The per-trial alignment error is SIM_TRUTH's (report only): the distance of each grasp point from
its slot's with the arms extended, just before the beam is lowered.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass

import numpy as np

import rcc

from ..alignment import Procedure
from ..mission.outcome import ALIGNMENT, ERROR, FORMATION, PLACEMENT, SUCCESS, MissionFailure
from ..mission.sequence import Mission
from ..mission.state_publisher import StatePublisher
from ..mission.team_client import TeamClient
from ..mission.truth import TruthMonitor

Cmd = rcc.command_t
MAX_REDRAWS = 20


@dataclass(frozen=True)
class InitialCondition:
    world_seed: int
    yaw_rad: float            # team heading relative to the structure's wall (+ counter-clockwise)
    range_m: float            # grasp points' midpoint to the structure's front face
    lateral_m: float          # grasp points' midpoint from the wall's centre, + left
    formation_error_x_m: float
    formation_error_y_m: float

    def as_dict(self) -> dict:
        return {"world_seed": self.world_seed, "yaw_deg": math.degrees(self.yaw_rad), "range_m": self.range_m,
                "lateral_m": self.lateral_m, "formation_error_m": [self.formation_error_x_m, self.formation_error_y_m]}


@dataclass(frozen=True)
class Distribution:
    max_yaw_rad: float = math.radians(15.0)   # ±15° (rcc campaign --max-angle-deg)
    range_m: tuple[float, float] = (1.9, 2.6)
    max_lateral_m: float = 0.2
    formation_sigma_x_m: float = 0.003        # as Table I's repositioning (experiments/transport.py)
    formation_sigma_y_m: float = 0.0002

    def draw(self, rng: np.random.Generator) -> InitialCondition:
        return InitialCondition(int(rng.integers(0, 2**31 - 1)), float(rng.uniform(-self.max_yaw_rad, self.max_yaw_rad)),
                                float(rng.uniform(*self.range_m)), float(rng.uniform(-self.max_lateral_m, self.max_lateral_m)),
                                float(np.clip(rng.normal(0, self.formation_sigma_x_m), -0.02, 0.02)),
                                float(np.clip(rng.normal(0, self.formation_sigma_y_m), -0.02, 0.02)))


def start_pose(settings: dict, ic: InitialCondition) -> tuple[float, float, float]:
    s, beam = settings["world"]["structure"], settings["world"]["beam"]
    face_x = s["x_m"] - s["side_m"] / 2.0 - beam["width_m"] / 2.0
    return face_x - ic.range_m, s["y_m"] + ic.lateral_m, s["yaw_rad"] + ic.yaw_rad


def reset(client: TeamClient, settings: dict, ic: InitialCondition) -> None:
    x, y, yaw = start_pose(settings, ic)
    result = client.execute(Cmd.KIND_RESET_WORLD, "reset the world", world_seed=ic.world_seed, set_start=True,
                            start_x_m=x, start_y_m=y, start_yaw_rad=yaw, start_grasped=True,
                            formation_error_x_m=ic.formation_error_x_m, formation_error_y_m=ic.formation_error_y_m)
    if result.status != rcc.motion_result_t.STATUS_DONE:
        raise MissionFailure(ERROR, f"reset failed: {result.reason}")
    client.capture_references()


def run_trial(link, settings: dict, procedure: Procedure, trial: int, seed: int,
              distribution: Distribution, progress=print) -> dict:
    rng = np.random.default_rng([seed, trial])  # from (seed, trial) alone: independent of other trials
    client = TeamClient.from_settings(link, settings)
    truth = TruthMonitor(link.lc)
    started = time.monotonic()
    redraws = 0
    try:
        client.set_leader(settings["formation"]["leader"])
        while True:
            ic = distribution.draw(rng)
            reset(client, settings, ic)
            views, _ = client.observe("structure")
            if any(v.sees for v in views.values()):
                break
            redraws += 1
            if redraws > MAX_REDRAWS:
                raise MissionFailure(ERROR, f"no initial condition with the structure in view in {MAX_REDRAWS} draws")
        mission = Mission(client, settings, truth, StatePublisher(link), procedure, progress=lambda _line: None)
        try:
            mission.place_and_verify()
            outcome, reason = SUCCESS, "beam placed, seated by the vision check"
        except MissionFailure as failure:
            outcome, reason = failure.kind, failure.reason
        record = mission.record
        iterations = record.iterations.get("phase1", 0) + record.iterations.get("phase2", 0)
        errors = record.alignment_error_m
        lost = record.lost_sight_of_both
    except MissionFailure as failure:
        outcome, reason, iterations, errors, lost, ic = failure.kind, failure.reason, 0, {}, False, None
    finally:
        truth.close()
        client.close()
    row = {"trial": trial, "seed": ic.world_seed if ic else None, "initial_condition": ic.as_dict() if ic else None,
           "redraws": redraws, "outcome": outcome, "reason": reason, "iterations": iterations,
           "alignment_error_m": errors, "lost_sight_of_both": lost, "simulated_s": client.counts.simulated_s,
           "wall_s": time.monotonic() - started}
    progress(f"  {procedure.value:<9} trial {trial:3d}: {outcome:<18} {iterations:2d} iterations"
             + (f", error srr {errors['srr'] * 1000:.1f} / srr2k {errors['srr2k'] * 1000:.1f} mm" if errors else "")
             + (f"  ({reason})" if outcome != SUCCESS else ""))
    return row


def tabulate(rows: list[dict]) -> dict:
    count = lambda kind: sum(1 for r in rows if r["outcome"] == kind)  # noqa: E731
    return {"alignments": len(rows), "formation_failures": count(FORMATION), "alignment_failures": count(ALIGNMENT),
            "placement_failures": count(PLACEMENT), "errors": count(ERROR), "trials": rows}


def format_table(document: dict) -> str:
    lines = ["Table III: Team Alignment and Beam Placement Results", "",
             f"{'Procedure':<11}{'Number of Alignments':>22}{'Formation Failures':>20}{'Alignment Failures':>20}"
             f"{'Placement Failures':>20}{'Harness errors':>16}"]
    for name, table in document["procedures"].items():
        lines.append(f"{name:<11}{table['alignments']:>22}{table['formation_failures']:>20}"
                     f"{table['alignment_failures']:>20}{table['placement_failures']:>20}{table['errors']:>16}")
    for name, table in document["procedures"].items():
        rows = table["trials"]
        if not rows:
            continue
        iterations = sum(r["iterations"] for r in rows) / len(rows)
        wall = sum(r["wall_s"] for r in rows) / len(rows)
        worst = max((max(r["alignment_error_m"].values()) for r in rows if r["alignment_error_m"]), default=math.nan)
        lost = sum(1 for r in rows if r["lost_sight_of_both"])
        lines.append(f"{name}: mean {iterations:.1f} iterations per trial, {wall:.1f} s wall per trial, largest "
                     f"grasp-point error {worst * 1000:.1f} mm (truth), both rovers lost sight in {lost} trial(s)")
    return "\n".join(lines)
