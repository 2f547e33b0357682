"""§4.2, Table III: team alignment and beam placement from random initial conditions.

Protocol (the paper's, through the real executive over LCM): each trial rebuilds the world (its
own seed) with the team holding a beam in front of the structure at a random initial condition -
relative angle, range and lateral offset drawn uniformly, a small formation error - then sets the
formation references to that initial condition (§4.2: "the reference forces and torques are set to
the initial condition"), and runs alignment phases 1 and 2, placement and the vision check (the
mission's own steps, run by rcc_supervisor.mission.runner). A draw from which neither rover sees the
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
from ..mission.runner import MissionResult, Steps, run_mission
from ..mission.team_client import TeamClient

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
    formation_sigma_x_m: float = 0.003        # as Table I's repositioning (experiments/beam_carry.py)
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


class Placement:
    """A trial's set-up (MissionRun.prepare): the configured leader, then initial conditions drawn
    from `rng` and the world reset to each until a rover sees the structure. Keeps the count of
    redraws and, once one is seen, the initial condition."""

    def __init__(self, settings: dict, distribution: Distribution, rng: np.random.Generator):
        self.settings = settings
        self.distribution = distribution
        self.rng = rng
        self.redraws = 0
        self.initial_condition: InitialCondition | None = None

    def __call__(self, client: TeamClient) -> None:
        client.set_leader(self.settings["formation"]["leader"])
        while True:
            ic = self.distribution.draw(self.rng)
            reset(client, self.settings, ic)
            views, _ = client.observe("structure")
            if any(v.sees for v in views.values()):
                self.initial_condition = ic
                return
            self.redraws += 1
            if self.redraws > MAX_REDRAWS:
                raise MissionFailure(ERROR, f"no initial condition with the structure in view in {MAX_REDRAWS} draws")


@dataclass(frozen=True)
class Trial:
    """One trial: its initial condition (None when the set-up failed), the redraws it took, the
    mission's result from phase 1 to the vision check, and its wall time."""

    number: int
    initial_condition: InitialCondition | None
    redraws: int
    result: MissionResult
    wall_s: float

    def as_row(self) -> dict:
        """The trial as a row of the Table III document (rcc experiment table3 --json)."""
        ic, r = self.initial_condition, self.result
        return {"trial": self.number, "seed": ic.world_seed if ic else None,
                "initial_condition": ic.as_dict() if ic else None, "redraws": self.redraws,
                "outcome": r.outcome, "reason": r.reason, "iterations": r.total_iterations,
                "alignment_error_m": r.alignment_error_m, "lost_sight_of_both": r.lost_sight_of_both,
                "simulated_s": r.simulated_s, "wall_s": self.wall_s}


def run_trial(link, settings: dict, procedure: Procedure, trial: int, seed: int,
              distribution: Distribution, progress=print) -> Trial:
    """Trial `trial` of `procedure`, from (seed, trial) alone: independent of other trials."""
    placement = Placement(settings, distribution, np.random.default_rng([seed, trial]))
    started = time.monotonic()
    result = run_mission(link, settings, procedure, Steps.PLACE_AND_VERIFY, prepare=placement)
    done = Trial(trial, placement.initial_condition, placement.redraws, result, time.monotonic() - started)
    progress(progress_line(procedure, done))
    return done


def progress_line(procedure: Procedure, trial: Trial) -> str:
    r, errors = trial.result, trial.result.alignment_error_m
    return (f"  {procedure.value:<9} trial {trial.number:3d}: {r.outcome:<18} {r.total_iterations:2d} iterations"
            + (f", error srr {errors['srr'] * 1000:.1f} / srr2k {errors['srr2k'] * 1000:.1f} mm" if errors else "")
            + (f"  ({r.reason})" if r.outcome != SUCCESS else ""))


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
