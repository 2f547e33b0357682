"""The build, beam after beam, with no operator (§3.1: "Robots return to storage and repeat the
process to build the structure").

For each beam of the plan (plan.py: order, carry and return routes from the site map):
  storage   align with the next stored beam from its fiducials (mission/sequence.py), grasp
  carry     the carry route: lifted over the rack to its exit, arms to the carry pose, round the
            structure's ring to the wall's approach, facing it (team drives, crabs and turns
            with the beam held, the formation controller on); once the front wall's carry has
            measured where the structure stands against the rack (rack_frame.py), planned from
            that structure instead of the map's
  phase1/2  align against that wall's fiducials, at the course's alternate offset
  place     extend, lower, release; verify by vision that the beam sits one beam height above the
            course below at the planned offset (its cones in the holes of the beam below)
  return    back off to the wall's approach, then round the ring and the rack to the next stored
            beam's storage start
Positions come from the site map only to get the fiducials into view; everything a beam is placed
by is seen. SIM_TRUTH (TruthMonitor) is read for the report only.

When something goes wrong, within what the procedure allows: a beam the vision check does not
find seated is lifted, aligned again and placed again (up to `build.place_attempts` placements);
anything else ends the build (the caller stops the rovers) and the record says which beam, which
step and why.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import rcc

from ..alignment import Procedure
from ..alignment.actions import Crab, Drive, Turn
from ..mission.outcome import ALIGNMENT, PLACEMENT, SUCCESS, MissionFailure
from ..mission.sequence import Mission
from ..mission.state_publisher import StatePublisher
from ..mission.team_client import TeamClient
from ..mission.truth import TruthMonitor
from .build_record import BeamRecord, BuildRecord, restore_row, yaw_of
from .formation_relief import AFTER_TURN, FormationRelief, WristWatch
from .dead_reckoning import advanced
from .rack_frame import Anchor, RackFrame
from .route_follow import after_drive, final_turn, leg
from .plan import BeamPlan, plan_build
from .rack_return import RackReturn
from .route import ArmsTo, Pose2, Router, Step
from .site_map import SiteMap

Cmd = rcc.command_t
PLACE_ATTEMPTS = 3   # placements of one beam before the build gives up on it
ALIGN_ATTEMPTS = 3   # approaches of one alignment (storage, or phases 1 and 2) before it gives up
STORAGE_BACK_OFF_M = 0.4     # m: about the storage alignment's start, clear of the next stored beam
STRUCTURE_BACK_OFF_M = 0.6   # m: phase 2's range back to near phase 1's start (ours)


class Build(RackReturn, FormationRelief):
    """The build's sequence on a team client (one Mission per beam for its steps)."""

    def __init__(self, client: TeamClient, settings: dict, truth: TruthMonitor, publisher: StatePublisher,
                 site: SiteMap, procedure: Procedure = Procedure.DESCRIBED, progress=print,
                 place_attempts: int = PLACE_ATTEMPTS, place_bias_m: dict[int, float] | None = None):
        """place_bias_m: fault injection, beam -> m: phase 2's goal of that beam moved this far in
        range (+: short of the wall) on every placement, as an error in the camera-to-arm
        calibration would (§3.1); the vision check must find it and the placement again undo it."""
        self.client = client
        self.cfg = settings
        self.truth = truth
        self.publisher = publisher
        self.site = site
        self.procedure = procedure
        self.progress = progress
        self.place_attempts = place_attempts
        self.place_bias_m = dict(place_bias_m or {})
        self.router = Router(site, settings)
        self.watch = WristWatch(client.link)
        self.limits = (settings["safety"]["max_torque_z_nm"], settings["safety"]["max_force_y_n"])
        self._recovering = False
        self.track: Pose2 | None = None   # the team centre, map frame, while a route is followed
        self.unladen_speed_mps = settings["mission"]["unladen_speed_cmps"] / 100.0  # route legs, no beam
        self.rack = RackFrame(settings["formation"]["leader"])
        client.recover = self._recover
        client.on_result = self._trace
        self.record = BuildRecord()
        self.current: BeamRecord | None = None
        self.mission: Mission | None = None

    @property
    def leader(self) -> str:
        return self.mission.leader if self.mission is not None else self.cfg["formation"]["leader"]

    @property
    def step(self) -> str:
        return self.mission.step if self.mission is not None else "start"

    def where(self, reason: str) -> str:
        """`reason` prefixed with the beam and the step it happened in."""
        row = self.current
        return reason if row is None else f"beam {row.beam} (wall {row.wall}, course {row.course}), {self.step}: {reason}"

    def run(self, beams: int | None = None, placed: dict[int, dict] | None = None, team_at: str = "",
            stop_after: int | None = None, rack_anchor: dict | None = None,
            site_truth: dict | None = None) -> BuildRecord:
        """Every beam of the plan in order; a MissionFailure ends the build (the beam's row says why).
        A resumed build (`placed`: beam -> its row from the stopped run, `team_at`: where that run
        left the team) takes up the first beam not placed; from a wall's approach it first returns
        to the rack. `stop_after`: pause once beam `stop_after` is placed and the team is back at
        the rack (the record's stopped_after). `rack_anchor`, `site_truth`: the stopped run's
        (rack_frame.py; the rack's truth is read only while every beam is on it)."""
        plans = plan_build(self.site, self.cfg, beams, self.router, check=False)
        placed = placed or {}
        if rack_anchor is not None:
            self.rack.anchor = Anchor.of_row(rack_anchor)
        self.record.planned = len(plans)
        self.record.beams = [BeamRecord(p.task.beam, p.task.wall, p.task.course, p.task.stored_index) for p in plans]
        self.record.paths = [{"beam": p.task.beam, "carry": _path(p.carry), "back": _path(p.back)} for p in plans]
        for row in self.record.beams:
            if row.beam in placed:
                restore_row(row, placed[row.beam])
        self.record.site_truth = dict(site_truth or {})
        self._note_site()
        self.client.set_leader(self.cfg["formation"]["leader"])
        self.client.carrying = False
        todo = [k for k, row in enumerate(self.record.beams) if row.beam not in placed]
        if todo and todo[0] > 0 and team_at == "wall approach":
            self._return_from(plans[todo[0] - 1].task, plans[todo[0]].task.stored_index)
        for k, (plan, row) in enumerate(zip(plans, self.record.beams)):
            if row.beam in placed:
                continue
            if stop_after is not None and k > 0 and self.record.beams[k - 1].beam == stop_after:
                self.record.stopped_after = stop_after
                break
            self.current = row
            self.record.team_at = ""
            self.progress(f"[build] beam {row.beam}/{len(plans)}: stored beam {row.stored_index} -> "
                          f"wall {row.wall} course {row.course}")
            start_s = self.client.counts.simulated_s
            try:
                self._one_beam(plan, row, plans[k + 1].task.stored_index if k + 1 < len(plans) else None)
            except MissionFailure as failure:
                row.outcome, row.reason, row.step = failure.kind, failure.reason, self.step
                row.simulated_s = self.client.counts.simulated_s - start_s
                raise
            row.simulated_s = self.client.counts.simulated_s - start_s
            self.progress(f"[build] beam {row.beam} placed on wall {row.wall} course {row.course}: "
                          + ", ".join(f"{r} {e * 1000:.1f} mm" for r, e in row.alignment_error_m.items())
                          + f" at the grasp points (truth), {row.simulated_s:.0f} s simulated")
        return self.record

    # -- one beam -------------------------------------------------------------------------------
    def _one_beam(self, plan: BeamPlan, row: BeamRecord, next_index: int | None) -> None:
        task = plan.task
        self.mission = Mission(self.client, self.cfg, self.truth, self.publisher, self.procedure,
                               progress=self.progress, wall=task.wall, course=task.course)
        self.mission.on_step_end = self._note_contacts
        self.mission.place_correction_m = (self.place_bias_m.get(task.beam, 0.0), 0.0)
        m = self.mission
        m.grasp(self._again_on_alignment_failure(m.storage, self._back_from_storage))
        if task.wall == 0:   # the front wall's carry and return measure where it stands (rack_frame.py)
            self.rack.grasped(self.site, task.stored_index)
        self._follow("carry", self._carry_route(plan))
        self._place_until_seated(row)
        row.outcome, row.reason, row.step = SUCCESS, "placed, seated by the vision check", "return"
        if next_index is not None:
            self._return(task, next_index)
            self.record.team_at = "storage start"
        else:
            self._back_off(task.wall)
            self.record.team_at = "wall approach"

    def _carry_route(self, plan: BeamPlan) -> list[Step]:
        """The beam's carry: the map's, or, once a front-wall carry has measured where the
        structure stands against the rack (rack_frame.py, the anchor), planned from that."""
        seen = self.rack.structure_seen(self.site, self.cfg["alignment"]["phase1_standoff_m"])
        if seen is None:
            return plan.carry
        s = self.site.structure
        self.progress(f"[carry] planned from the structure as the front wall's carry saw it: "
                      f"{(seen.x_m - s.x_m) * 100:+.1f} cm, {(seen.y_m - s.y_m) * 100:+.1f} cm, "
                      f"{math.degrees(seen.yaw_rad - s.yaw_rad):+.2f} deg off the map")
        return Router(replace(self.site, structure=seen), self.cfg).carry(plan.task)

    def _place_until_seated(self, row: BeamRecord) -> None:
        m = self.mission
        for attempt in range(1, self.place_attempts + 1):
            row.attempts = attempt
            aligned = self._again_on_alignment_failure(m.align_structure, self._back_from_structure)
            m.place(aligned)
            try:
                m.verify(aligned)
            except MissionFailure as failure:
                self._copy(row)
                if failure.kind != PLACEMENT or attempt == self.place_attempts:
                    raise
                self._correct_placement(m.record.seat_check)
                self.progress(f"[build] beam {row.beam} not seated ({failure.reason}); lift it and place again "
                              f"(attempt {attempt + 1} of {self.place_attempts}), phase 2's goal moved "
                              f"{m.place_correction_m[0] * 100:+.1f} cm in range, {m.place_correction_m[1] * 100:+.1f} cm along")
                self._regrasp()
                continue
            self._copy(row)
            return

    def _again_on_alignment_failure(self, align, back_off):
        """align() again after back_off() when it fails as an alignment (no convergence, a rover
        that loses sight at the end of its approach): at most ALIGN_ATTEMPTS in all."""
        for attempt in range(1, ALIGN_ATTEMPTS + 1):
            try:
                return align()
            except MissionFailure as failure:
                if failure.kind != ALIGNMENT or attempt == ALIGN_ATTEMPTS:
                    raise
                self.progress(f"[build] {failure.reason}; back off and approach again "
                              f"(attempt {attempt + 1} of {ALIGN_ATTEMPTS})")
                self.current.realignments += 1
                back_off()

    def _back_from_storage(self) -> None:
        """Without a beam: back STORAGE_BACK_OFF_M along the rack, each rover squared up again."""
        self.client.act(Drive(-STORAGE_BACK_OFF_M))
        self._square_up("storage")

    def _back_from_structure(self) -> None:
        """With the beam held: back to phase 1's start at the wall."""
        self.client.act(Drive(-STRUCTURE_BACK_OFF_M))

    def close(self) -> None:
        self.watch.close()
        self.record.rack_anchor = self.rack.anchor.row() if self.rack.anchor is not None else None
        self.client.recover = None
        self.client.on_result = None
        self.record.placed_poses = [
            {"name": name, "x_m": body[0][0], "y_m": body[0][1], "z_m": body[0][2],
             "yaw_rad": yaw_of(body[1]), "seated": bool(body[2])}
            for name, body in self.truth.beams("free")]

    def _note_site(self) -> None:
        """The rack and the structure where SIM_TRUTH stands them, once each (report only)."""
        if {"storage", "structure"} <= self.record.site_truth.keys():
            return
        for k, pose in self.truth.site(self.site.stored_count).items():
            self.record.site_truth.setdefault(k, pose)

    def _trace(self, result) -> None:
        self._note_site()
        command = self.client.last_command
        self.rack.moved(command, result)
        if self.track is not None and command is not None:
            self.track = advanced(self.track, command, result, self.rack.leader)
        bodies = self.truth.bodies()
        a, b = bodies.get("srr/chassis"), bodies.get("srr2k/chassis")
        if a is not None and b is not None:
            self.record.trace.append([round(result.utime * 1e-6, 2), self.current.beam if self.current else 0,
                                      round(a[0][0], 3), round(a[0][1], 3), round(b[0][0], 3), round(b[0][1], 3)])

    # -- a formation stop's recovery ------------------------------------------------------------------
    def _note_contacts(self, step: str) -> None:
        """The contact episodes SIM_TRUTH lists that are new since the last step (report only)."""
        total, latest = self.truth.contacts()
        known = {(c["body"], c["other"], c["start_s"]) for c in self.record.contacts}
        for c in latest:
            if (c["body"], c["other"], c["start_s"]) not in known:
                self.record.contacts.append({**c, "beam": self.current.beam if self.current else 0, "step": step})
                self.progress(f"[contact] {c['body']} touched {c['other']} at {c['start_s']:.1f} s "
                              f"(peak {c['peak_force_n']:.0f} N) in {step}")
        self.record.contact_episodes = total

    def _correct_placement(self, checks: dict) -> None:
        """Phase 2's goal for the next placement moved by the placement error the vision check saw
        (both rovers' mean): the range shift (the new course's face this much nearer than the
        course below's: place it that much farther, a smaller standoff) and the along-wall error
        against the planned offset."""
        m = self.mission
        seen = [c for c in checks.values()]
        if not seen:
            return
        dx = sum(c["range_shift_m"] for c in seen) / len(seen)
        dy = sum(c["lateral_shift_m"] for c in seen) / len(seen) - m.course_offset_m
        r, a = m.place_correction_m
        m.place_correction_m = (r + dx, a - dy)

    def _copy(self, row: BeamRecord) -> None:
        r = self.mission.record
        row.alignment_error_m = dict(r.alignment_error_m)
        row.alignment_error_detail_m = dict(r.alignment_error_detail)
        row.iterations = {k: r.iterations.get(k, 0) for k in ("storage", "phase1", "phase2")}
        row.seated_by_vision, row.seat_check = r.seated_by_vision, dict(r.seat_check)

    def _regrasp(self) -> None:
        """The released beam lifted again: arms out over it, down to its observed height, grip,
        lift clear of the cones, back off to phase 1's start."""
        m, cfg = self.mission, self.cfg["mission"]
        m._begin("regrasp")
        views, _raw = self.client.observe("structure")
        seen = [r for r, v in views.items() if v.sees]
        height = sum(views[r].height_z_m - m.team.rovers[r].grasp_height_m for r in seen) / len(seen) if seen else 0.0
        self.client.arm("extend the arms over the released beam", cfg["place_extension_m"], height)
        result = self.client.execute(Cmd.KIND_GRIP, "grip the released beam")
        if result.status != 0:
            raise MissionFailure(PLACEMENT, f"regrasp of the released beam: {result.reason}")
        self.client.carrying = True
        self.client.arm("lift it clear of the cones", cfg["place_extension_m"], height + cfg["lift_clear_m"])
        self.client.arm("arms back to the carry pose", 0.0, cfg["lift_clear_m"])
        self.progress(f"[regrasp] {self.client.capture_references()}")
        back = self.cfg["alignment"]["phase1_standoff_m"] - cfg["place_extension_m"]
        self.client.motion(Cmd.KIND_DRIVE, f"back off {back:.2f} m to phase 1", distance_m=-back)
        self.client.arm("arms to the carry pose", 0.0, 0.0)
        m._end()

    def _follow(self, name: str, steps: list[Step]) -> None:
        """A route's steps in order (the map's legs: drives, crabs, team turns, arm moves), each
        motion re-aimed from the team's dead-reckoned pose (route_follow.py)."""
        self.mission._begin(name)
        self.track = steps[0].start if steps else None
        try:
            for st in steps:
                if isinstance(st.action, ArmsTo):
                    self.client.arm(st.action.describe(), 0.0, st.action.lift_m)
                    continue
                self._move(leg(st, self.track))
                if isinstance(st.action, Drive):
                    self._move(after_drive(st, self.track, self.router.p.crab_max_m))
            if steps:
                self._move(final_turn(steps, self.track))
        finally:
            self.track = None
        self.mission._end()

    def _move(self, action: Drive | Crab | Turn | None) -> None:
        if action is None:
            return
        self.client.act(action, self.unladen_speed_mps)   # a carried leg keeps the base speed
        if isinstance(action, Turn) and self.client.carrying:
            # A team turn leaves the formation strained (the follower's arc is not the
            # leader's); relieved before the next leg accelerates onto it.
            self._relieve(AFTER_TURN)


@dataclass
class BuildResult:
    outcome: str
    reason: str
    record: BuildRecord
    simulated_s: float
    commands: dict
    seated_by_truth: int


def run_build(link, settings: dict, site: SiteMap, procedure: Procedure, *, beams: int | None = None,
              world_seed: int | None = None, progress=None) -> BuildResult:
    """A whole build on a link that answers (a campaign's trial): the world reset to world_seed
    first when given; the outcome ERROR only for the harness (a refused command, a lost executive)."""
    from ..mission.runner import quiet

    truth = TruthMonitor(link.lc, link.inbox)
    publisher = StatePublisher(link)
    client = TeamClient.from_settings(link, settings)
    build = Build(client, settings, truth, publisher, site, procedure, progress=progress or quiet)
    outcome, reason = SUCCESS, ""
    try:
        if world_seed is not None:
            client.execute(Cmd.KIND_RESET_WORLD, "reset the world", world_seed=world_seed)
        build.run(beams)
        reason = f"{build.record.placed} of {build.record.planned} beams placed"
    except MissionFailure as failure:
        outcome, reason = failure.kind, build.where(failure.reason)
    finally:
        seated = truth.seated_placed_beams()
        build.close()
        truth.close()
        client.close()
    return BuildResult(outcome, reason, build.record, client.counts.simulated_s, dict(vars(client.counts)), seated)


def _path(steps: list[Step]) -> list[tuple[float, float]]:
    out: list[tuple[float, float]] = []
    for st in steps:
        for p in (st.start, st.end):
            xy = (round(p.x_m, 4), round(p.y_m, 4))
            if not out or out[-1] != xy:
                out.append(xy)
    return out


__all__ = ["Build", "BuildRecord", "BeamRecord", "BuildResult", "PLACE_ATTEMPTS", "Pose2", "run_build"]
