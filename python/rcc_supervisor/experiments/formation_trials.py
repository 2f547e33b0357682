"""Formation trials: carried drives and team turns under each formation law (docs/steering.md).

One trial: the world rebuilt from its seed with the beam held (world.start_grasped), both
rovers' references captured in it (KIND_CAPTURE_REFERENCES), then the condition's motions under the law it
names, through the real executive over LCM:

  drive       a 10 m carried drive, the mission's leader delay (supervisor.leader_delay_s, 0.5 s)
  turn+90 ... a team turn about the beam's midpoint by ±90° or ±180°
  turn+90+drive, turn-90+drive
              a ±90° team turn, then a carried drive of the build's carry legs (DRIVE_AFTER_TURN_M,
              the mission's leader delay): the drive that starts on what the turn left
  crab+40, crab-40
              a team crab of ±0.4 m (the mission's leader delay), the beam's length along
              the motion

What a trial measures (docs/steering.md):
  - peaks of |T_Z| and |F_Y| on each wrist over the 20-sample averages the law reads
    (RCC_ROVER_STATUS_*), and whether a safety monitor stopped the motion;
  - the formation error from SIM_TRUTH: the change, from the references' capture to the motion's
    end, of the follower's gripper relative to the leader's, in the team frame (along track and
    lateral, the lateral being the spacing along the beam), and the same for the chassis;
  - each rover's heading change over the motions from its gyro (motion_result_t).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

import rcc

from ..executive_link import ExecutiveLink
from ..mission.truth import TruthMonitor
from ..status_recorder import StatusRecorder
from .beam_carry import ExperimentError, execute, relative_formation

Cmd = rcc.command_t
Result = rcc.motion_result_t

LEADER, FOLLOWER = "srr", "srr2k"
DRIVE_DISTANCE_M = 10.0
DRIVE_AFTER_TURN_M = 3.6       # m: the build's carry leg after a turn (docs/build.md)
MISSION_LEADER_DELAY_S = 0.5   # supervisor.leader_delay_s
LAWS = {"paper": Cmd.FORMATION_PAPER, "steering": Cmd.FORMATION_STEERING}
MOTIONS = ("drive", "turn+90", "turn-90", "turn+180", "turn-180", "turn+90+drive", "turn-90+drive",
           "crab+40", "crab-40")  # ±0.4 m: about the alignment's longest team crabs (0.33-0.54 m)


@dataclass(frozen=True)
class FormationCondition:
    law: str      # "paper" or "steering"
    motion: str   # one of MOTIONS

    @property
    def name(self) -> str:
        return f"{self.law}:{self.motion}"

    @staticmethod
    def parse(name: str) -> FormationCondition:
        law, _, motion = name.partition(":")
        if law not in LAWS or motion not in MOTIONS:
            raise ValueError(f"formation condition {name!r}: accepted LAW:MOTION with LAW in {sorted(LAWS)} "
                             f"and MOTION in {list(MOTIONS)}")
        return FormationCondition(law, motion)


CONDITION_NAMES = tuple(FormationCondition(law, m).name for m in MOTIONS for law in ("steering", "paper"))


def world_seed_of(seed: int, repetition: int) -> int:
    """The world of repetition r: shared by every condition (conditions compare pairwise)."""
    return int(np.random.default_rng([seed, repetition, 30]).integers(0, 2**31 - 1))


def motion_fields(condition: FormationCondition) -> list[tuple[int, dict]]:
    """The condition's motions in order, each as (kind, command fields)."""
    fields = {"velocity_control": True, "formation_law": LAWS[condition.law]}
    if condition.motion == "drive":
        return [(Cmd.KIND_DRIVE, {**fields, "distance_m": DRIVE_DISTANCE_M, "leader_delay_s": MISSION_LEADER_DELAY_S})]
    if condition.motion.startswith("crab"):  # crab+40: +40 cm
        distance_m = 0.01 * float(condition.motion.removeprefix("crab"))
        return [(Cmd.KIND_CRAB, {**fields, "distance_m": distance_m, "leader_delay_s": MISSION_LEADER_DELAY_S})]
    turn_deg = float(condition.motion.removeprefix("turn").removesuffix("+drive"))
    motions = [(Cmd.KIND_TURN, {**fields, "angle_rad": math.radians(turn_deg)})]
    if condition.motion.endswith("+drive"):
        motions.append((Cmd.KIND_DRIVE, {**fields, "distance_m": DRIVE_AFTER_TURN_M,
                                         "leader_delay_s": MISSION_LEADER_DELAY_S}))
    return motions


def _peaks(series) -> dict:
    out = {}
    for rover in (LEADER, FOLLOWER):
        a = series[rover].arrays()
        tz, fy = np.abs(a["torque_z_nm"]), np.abs(a["force_y_n"])
        out[rover] = (float(tz.max()) if len(tz) else math.nan, float(fy.max()) if len(fy) else math.nan)
    return out


def reset_and_capture(link: ExecutiveLink, world_seed: int) -> None:
    """The world rebuilt from `world_seed` with the beam held, then both rovers' references
    captured in it; ExperimentError if either fails."""
    reset = execute(link, Cmd.KIND_RESET_WORLD, 60.0, world_seed=world_seed)
    if reset.status != Result.STATUS_DONE:
        raise ExperimentError(f"world seed {world_seed}: world reset failed: {reset.reason}")
    captured = execute(link, Cmd.KIND_CAPTURE_REFERENCES, 60.0)
    if captured.status != Result.STATUS_DONE:
        raise ExperimentError(f"world seed {world_seed}: capture failed: {captured.reason}")


def run_trial(link: ExecutiveLink, condition: FormationCondition, world_seed: int) -> dict:
    """One trial's record (see the module's docstring)."""
    recorder, truth = StatusRecorder(link.lc, link.inbox), TruthMonitor(link.lc, link.inbox)
    try:
        execute(link, Cmd.KIND_SET_ROLES, 10.0, leader=LEADER)
        reset_and_capture(link, world_seed)
        link.spin(0.05)
        at_capture = truth.latest
        truth.mark()
        recorder.take()
        duration_s, yaw_change = 0.0, [0.0, 0.0]
        for kind, fields in motion_fields(condition):
            result = execute(link, kind, 3600.0, **fields)
            duration_s += float(result.duration_s)
            yaw_change = [a + float(b) for a, b in zip(yaw_change, result.gyro_yaw_change_rad)]
            if result.status != Result.STATUS_DONE:
                break
        link.spin(0.05)
        series, at_end = recorder.take(), truth.latest
        at_capture = at_capture or truth.first_since_mark  # the motion's first: the world is at rest
    finally:
        recorder.close()
        truth.close()
    if at_capture is None or at_end is None:
        raise ExperimentError("no SIM_TRUTH at the capture and the motion's end: the formation error is unknown")
    gripper = relative_formation(at_end, "gripper") - relative_formation(at_capture, "gripper")
    chassis = relative_formation(at_end, "chassis") - relative_formation(at_capture, "chassis")
    if not len(series[LEADER].time_s) or not len(series[FOLLOWER].time_s):
        raise ExperimentError("no rover status during the motion: the peaks need motion.telemetry=true")
    peaks = _peaks(series)
    return {"done": result.status == Result.STATUS_DONE,
            "safety_stop": result.reason_code == Result.REASON_SAFETY_STOP, "reason": result.reason,
            "gripper_error_m": gripper.tolist(), "chassis_error_m": chassis.tolist(),
            "peak_torque_z_nm": [peaks[LEADER][0], peaks[FOLLOWER][0]],
            "peak_force_y_n": [peaks[LEADER][1], peaks[FOLLOWER][1]],
            "duration_s": duration_s, "gyro_yaw_change_rad": yaw_change}
