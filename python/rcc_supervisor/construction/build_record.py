"""What a build records (report only where it is truth): one row per beam of the plan, the
structure's count, where the team stands between beams, every contact with a wall or the rack,
and the team's trace after each command; the rows of a stopped run restored for a resume."""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from ..mission.outcome import SUCCESS


@dataclass
class BeamRecord:
    """One beam's row of the run's summary ("beams")."""

    beam: int
    wall: int
    course: int
    stored_index: int
    outcome: str = "not started"
    reason: str = ""
    step: str = ""
    alignment_error_m: dict[str, float] = field(default_factory=dict)
    alignment_error_detail_m: dict = field(default_factory=dict)   # per rover: range_m, lateral_m
    iterations: dict[str, int] = field(default_factory=dict)
    attempts: int = 0
    simulated_s: float = 0.0
    seated_by_vision: bool = False
    seat_check: dict = field(default_factory=dict)
    recoveries: int = 0   # formation stops recovered by a relief move
    realignments: int = 0  # alignments backed off and approached again

    def row(self) -> dict:
        return {"beam": self.beam, "wall": self.wall, "course": self.course, "stored_index": self.stored_index,
                "outcome": self.outcome, "reason": self.reason, "step": self.step,
                "alignment_error_m": dict(self.alignment_error_m),
                "alignment_error_detail_m": dict(self.alignment_error_detail_m), "iterations": dict(self.iterations),
                "attempts": self.attempts, "simulated_s": self.simulated_s,
                "seated_by_vision": self.seated_by_vision, "seat_check": self.seat_check,
                "recoveries": self.recoveries, "realignments": self.realignments}


@dataclass
class BuildRecord:
    beams: list[BeamRecord] = field(default_factory=list)
    planned: int = 0
    paths: list[dict] = field(default_factory=list)   # per beam: the planned carry and return, world (x, y)
    # Where the team stands between beams: "storage start" (after a return, before the next
    # storage alignment), "wall approach" (after the last beam), "" (mid-beam, or not started).
    team_at: str = ""
    stopped_after: int | None = None                  # --stop-after: the build paused after this beam
    contact_episodes: int = 0                         # SIM_TRUTH's count (report only)
    # The team as SIM_TRUTH saw it after each command (report only): [t_s, beam, srr x, y, srr2k x, y]
    trace: list[list[float]] = field(default_factory=list)
    placed_poses: list[dict] = field(default_factory=list)   # the free beams at the end (truth)
    contacts: list[dict] = field(default_factory=list)  # each episode seen: body, other, start_s, peak, beam, step
    rack_anchor: dict | None = None   # where the front wall stands in the rack's frame (rack_frame.py)
    # The rack and the structure where SIM_TRUTH showed them as the build began (report only;
    # TruthMonitor.site): the pictures draw the site there, not at the map.
    site_truth: dict = field(default_factory=dict)

    def robot_contacts(self) -> list[dict]:
        """Contacts other than a carried beam's own parts on a wall (its cones finding the holes
        of the course below as it is placed): a wheel, chassis, arm or wrist on anything, or a
        beam on the rack."""
        return [c for c in self.contacts if not (c["body"].startswith("beam") and c["other"].startswith(("wall", "beam")))]

    @property
    def placed(self) -> int:
        return sum(1 for b in self.beams if b.outcome == SUCCESS)

    def structure(self) -> dict:
        return {"placed": self.placed, "planned": self.planned, "complete": self.placed == self.planned}



def yaw_of(q_wxyz) -> float:
    """Heading of a w, x, y, z quaternion, rad."""
    w, x, y, z = q_wxyz
    return math.atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z))


def restore_row(row: BeamRecord, saved: dict) -> None:
    """A placed beam's row as the stopped run recorded it."""
    for key in ("outcome", "reason", "step", "alignment_error_m", "alignment_error_detail_m", "iterations", "attempts", "simulated_s",
                "seated_by_vision", "seat_check", "recoveries", "realignments"):
        if key in saved:
            setattr(row, key, saved[key])
