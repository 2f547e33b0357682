"""The single-beam mission (§3.1, §3.2, Fig. 3, Fig. 9), step by step, with no operator:

  storage    align with the nearest stored beam from its fiducials (the alignment state machine
             with the stored beam as target; grasp points right above its centre line)
  grasp      lower both arms to the beam's observed height, grip with both grippers, lift it clear
             (mission.lift_clear_m), set the formation references (§4.1)
  transport  back out (mission.back_out_m), arms back to the carry pose (clear of the rack, so
             that the drive's formation law takes out the twist the lowering leaves), drive in
             formation with velocity control to the structure (the site map: world.storage,
             world.structure)
  phase1     align directly in front of the structure's fiducials (alignment.phase1_standoff_m)
  phase2     align at the course's alternate lateral offset, at the placing range
  place      extend the arms (mission.place_extension_m), lower the beam to just above its seat
             (from the observed course below), release, arms back
  verify     observe again: the new top course must be one beam height above the course below,
             at the planned offset (else a placement failure: never a success vision did not see)
  depart     back away (mission.depart_m)

Decisions come from observations, acknowledgements and results only. SIM_TRUTH (TruthMonitor) is
read for the report's final alignment errors, never for a decision.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import rcc

from ..alignment import AlignmentMachine, AlignmentParams, AlignmentTarget, Procedure, RoverView, TeamGeometry, describe_actions
from .outcome import ALIGNMENT, PLACEMENT, MissionFailure
from .seat_check import seat_check
from .state_publisher import StatePublisher
from .team_client import TeamClient
from .truth import TruthMonitor

Cmd = rcc.command_t
OTHER = {"srr": "srr2k", "srr2k": "srr"}


@dataclass
class MissionRecord:
    iterations: dict[str, int] = field(default_factory=dict)
    steps: list[dict] = field(default_factory=list)        # name, start/end simulated µs
    decisions: list[dict] = field(default_factory=list)
    alignment_error_m: dict[str, float] = field(default_factory=dict)
    alignment_error_detail: dict = field(default_factory=dict)
    seated_by_vision: bool = False
    seat_check: dict = field(default_factory=dict)
    lost_sight_of_both: bool = False
    leader_changes: list[str] = field(default_factory=list)


class Mission:
    def __init__(self, client: TeamClient, settings: dict, truth: TruthMonitor, publisher: StatePublisher,
                 procedure: Procedure = Procedure.DESCRIBED, progress=print, wall: int = 0, course: int | None = None):
        """wall, course: where the beam goes (default: the front wall's first unbuilt course,
        world.structure.courses_built)."""
        self.client = client
        self.cfg = settings
        self.truth = truth
        self.publisher = publisher
        self.procedure = Procedure(procedure)
        self.progress = progress
        self.params = AlignmentParams.from_config(settings)
        self.team = TeamGeometry.from_config(settings)
        self.leader = settings["formation"]["leader"]
        self.record = MissionRecord()
        self.step = "start"
        world = settings["world"]
        self.beam = world["beam"]
        self.wall = wall
        self.course = world["structure"]["courses_built"] if course is None else course  # the course this beam becomes
        offsets = [world["structure"]["lateral_offset_m"] if k % 2 == 1 else 0.0 for k in (self.course - 1, self.course)]
        self.course_offset_m = offsets[1] - offsets[0]       # relative to the course below (± alternately)
        # Phase 2's goal moved by what the vision check measured of a previous placement of this
        # beam (a placement again after one not seated): range (+: farther from the structure)
        # and along the wall (+: the beam's +y), m.
        self.place_correction_m = (0.0, 0.0)
        self.on_step_end = None   # called with the step's name as each step ends (the build's contact log)

    # -- bookkeeping ------------------------------------------------------------------------------
    def _begin(self, step: str) -> None:
        self.step = step
        swap = self.cfg["mission"]["leader_swap_at"]
        if swap == step:
            self.leader = OTHER[self.leader]
            self.client.set_leader(self.leader)
            self.record.leader_changes.append(f"{step}: {self.leader} leads")
            self.progress(f"[{step}] roles change: {self.leader} leads, {OTHER[self.leader]} follows")
        self.client.step = step
        self.record.steps.append({"step": step, "leader": self.leader,
                                  "start_utime": self.client.link.last_executive_utime})
        self.publisher.publish(step, "BEGIN", self.leader, f"{step} begins")

    def _end(self) -> None:
        self.record.steps[-1]["end_utime"] = self.client.link.last_executive_utime
        if self.on_step_end is not None:
            self.on_step_end(self.step)

    # -- the alignment loop -------------------------------------------------------------------------
    def align(self, step: str, target: AlignmentTarget, phase: int) -> dict[str, RoverView]:
        machine = AlignmentMachine(self.params, self.team, target, phase, self.procedure)
        while True:
            views, _raw = self.client.observe(target.name)
            decision = machine.decide(views, self.leader)
            if not any(v.sees for v in views.values()):
                self.record.lost_sight_of_both = self.record.lost_sight_of_both or decision.iteration > 0 or decision.failed
            seen = ", ".join(v.summary() for v in views.values())
            self.progress(f"[{step}] iteration {decision.iteration} {decision.state.value}: {seen}")
            self.progress(f"    -> {describe_actions(decision.actions)}: {decision.reason}")
            self.publisher.publish(step, decision.state.value, decision.leader, decision.reason,
                                   target=target.name, decision=decision)
            self.record.decisions.append({
                "step": step, "phase": phase, "state": decision.state.value, "iteration": decision.iteration,
                "utime": self.client.link.last_executive_utime, "leader": decision.leader,
                "sees": {r: v.sees for r, v in views.items()}, "actions": describe_actions(decision.actions),
                "reason": decision.reason})
            self.record.iterations[step] = decision.iteration
            if decision.failed:
                raise MissionFailure(ALIGNMENT, f"{step}: {decision.reason}")
            if decision.aligned:
                return views
            for action in decision.actions:
                self.client.act(action)

    # -- the steps -----------------------------------------------------------------------------------
    def storage_target(self) -> AlignmentTarget:
        """The storage alignment's target: each gripper at its grasp point on the nearest stored
        beam (free rovers; a beam a spacing farther is set aside)."""
        spacing = self.cfg["world"]["storage"]["spacing_m"]
        return AlignmentTarget("storage", -self.beam["width_m"] / 2.0, held_above_target_m=0.0,
                               same_beam_range_m=spacing / 2.0, free_rovers=True)

    def storage(self) -> dict[str, RoverView]:
        self._begin("storage")
        views = self.align("storage", self.storage_target(), 1)
        self._end()
        return views

    def grasp(self, storage_views: dict[str, RoverView]) -> None:
        self._begin("grasp")
        lift = sum(storage_views[r].height_z_m - self.team.rovers[r].grasp_height_m for r in storage_views) / 2.0
        self.client.arm(f"arms down {lift * 100:+.1f} cm to the stored beam", 0.0, lift)
        result = self.client.execute(Cmd.KIND_GRIP, "grip")
        if result.status != 0:
            raise MissionFailure(ALIGNMENT, f"grip after the storage alignment: {result.reason}")
        self.client.carrying = True
        self.client.arm("lift the beam clear", 0.0, self.cfg["mission"]["lift_clear_m"])
        self.progress(f"[grasp] gripped; {self.client.capture_references()}")
        self._end()

    def transport(self) -> None:
        self._begin("transport")
        m, world = self.cfg["mission"], self.cfg["world"]
        self.client.motion(Cmd.KIND_DRIVE, "back out", distance_m=-m["back_out_m"])
        storage = world["storage"]
        nearest_stored_x = storage["x_m"] - (storage["count"] - 1) / 2.0 * storage["spacing_m"]
        face_x = world["structure"]["x_m"] - world["structure"]["side_m"] / 2.0 - self.beam["width_m"] / 2.0
        distance = (face_x - m["approach_standoff_m"]) - (nearest_stored_x - m["back_out_m"])
        self.client.arm("arms to the carry pose", 0.0, 0.0)
        self.progress(f"[transport] drive {distance:.2f} m in formation to the structure (site map)")
        self.client.motion(Cmd.KIND_DRIVE, f"transport {distance:.2f} m", distance_m=distance)
        self._end()

    def align_structure(self) -> dict[str, RoverView]:
        a, m = self.cfg["alignment"], self.cfg["mission"]
        self._begin("phase1")
        self.align("phase1", AlignmentTarget("structure", a["phase1_standoff_m"],
                                             tolerance_m=a["phase1_tolerance_m"]), 1)
        self._end()
        self._begin("phase2")
        # Phase 2 judges the carried beam's ends (AlignmentTarget.carries_beam): the lift lowers
        # each gripper along its own chassis' z, and two rovers rolled against each other end
        # with opposite lateral corrections that the slides take up. Phase 1 keeps each rover's
        # own correction (read along the team's heading: the chassis' twist against each other
        # × the 1.4 m range is taken out, docs/alignment.md) within its 2 cm.
        standoff = m["place_extension_m"] - self.beam["width_m"] / 2.0 + self.place_correction_m[0]
        release_above_m = self.beam["height_m"] + m["place_clearance_m"]  # place() lowers the arms to it
        views = self.align("phase2", AlignmentTarget("structure", standoff, self.course_offset_m + self.place_correction_m[1],
                                                     held_above_target_m=release_above_m, carries_beam=True), 2)
        self._end()
        return views

    def place(self, aligned: dict[str, RoverView]) -> None:
        self._begin("place")
        m = self.cfg["mission"]
        self.client.arm("extend the arms", m["place_extension_m"], 0.0)
        errors = self.truth.grasp_point_errors(self.truth.slot(self.cfg["world"], self.wall, self.course), self.team.grasp_spacing_m)
        if errors is not None:
            self.record.alignment_error_detail = errors
            self.record.alignment_error_m = {r: e["distance_m"] for r, e in errors.items()}
        seat_z = sum(aligned[r].height_z_m + self.beam["height_m"] - self.team.rovers[r].grasp_height_m for r in aligned) / 2.0
        self.client.arm(f"lower the beam to {m['place_clearance_m'] * 100:.0f} cm above its seat",
                        m["place_extension_m"], seat_z + m["place_clearance_m"])
        self.client.execute(Cmd.KIND_RELEASE, "release")
        self.client.carrying = False
        self.client.arm("arms back to the carry pose", 0.0, 0.0)
        self._end()

    def verify(self, before: dict[str, RoverView]) -> None:
        self._begin("verify")
        views, _raw = self.client.observe("structure")
        checks, problems = seat_check(before, views, self.beam["height_m"], self.course_offset_m,
                                      self.cfg["mission"]["seat_height_tolerance_m"],
                                      self.cfg["world"]["beam"]["capture_tolerance_m"])
        self.record.seat_check = checks
        self.record.seated_by_vision = not problems
        self.publisher.publish("verify", "SEATED" if not problems else "NOT_SEATED", self.leader,
                               "; ".join(problems) or "vision confirms the beam is seated")
        self._end()
        if problems:
            raise MissionFailure(PLACEMENT, "; ".join(problems))
        self.progress("[verify] vision: seated (" + ", ".join(
            f"{r} rose {c['rise_m'] * 100:.1f} cm, offset {c['lateral_shift_m'] * 100:+.1f} cm" for r, c in checks.items()) + ")")

    def depart(self) -> None:
        self._begin("depart")
        self.client.motion(Cmd.KIND_DRIVE, "back away", distance_m=-self.cfg["mission"]["depart_m"])
        self._end()

    # -- whole runs ------------------------------------------------------------------------------------
    def run_single_beam(self) -> MissionRecord:
        """The whole mission. A team that starts holding a beam (world.start_grasped, e.g. a
        scenario that begins in front of the structure) skips storage, grasp and transport."""
        self.client.set_leader(self.leader)
        self.client.carrying = bool(self.cfg["world"]["start_grasped"])
        if not self.client.carrying:
            self.grasp(self.storage())
            self.transport()
        self.place_and_verify()
        self.depart()
        return self.record

    def place_and_verify(self) -> MissionRecord:
        aligned = self.align_structure()
        self.place(aligned)
        self.verify(aligned)
        return self.record
