"""The build, beam after beam, with no operator (§3.1: "Robots return to storage and repeat the
process to build the structure").

For each beam of the plan (plan.py: order, carry and return routes from the site map):
  storage   align with the next stored beam from its fiducials (mission/sequence.py), grasp
  carry     the carry route: lifted over the rack to its exit, arms to the carry pose, round the
            structure's ring to the wall's approach, facing it (team drives, crabs and turns
            with the beam held, the formation controller on)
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
from dataclasses import dataclass, field

import rcc

from ..alignment import Procedure
from ..alignment.actions import Crab, Drive, IndependentCrab, IndependentDrive, IndependentTurn, Turn
from ..alignment.geometry import AlignmentTarget, correction, eq2_turn_rad
from ..mission.outcome import ALIGNMENT, PLACEMENT, SUCCESS, MissionFailure
from ..mission.sequence import Mission
from ..mission.state_publisher import StatePublisher
from ..mission.team_client import TeamClient
from ..mission.truth import TruthMonitor
from .formation_relief import MAX_STEPS as MAX_RELIEF_STEPS
from .formation_relief import MAX_STEP_M, PROBE_M, RELIEVED, WristWatch, remaining
from .plan import BeamPlan, plan_build
from .route import ArmsTo, Pose2, Router, Step
from .site_map import SiteMap

Cmd = rcc.command_t
Result = rcc.motion_result_t
OTHER = {"srr": "srr2k", "srr2k": "srr"}
MAX_RECOVERIES = 3   # formation stops recovered per beam before the build gives up
AFTER_TURN = 0.5     # of the stop limits: a carried turn's strain above this is relieved (ours)
PLACE_ATTEMPTS = 3   # placements of one beam before the build gives up on it
RELOCALIZE_TRIES = 6             # observations at the front wall to square up and stand in place
RELOCALIZE_LATERAL_M = 0.015     # each gripper this near its place along the wall (a vision fit's noise at 2 m: ~5 mm)
RELOCALIZE_RANGE_M = 0.03        # and in range
SQUARE_TRIES = 3                 # independent turns to square up before an alignment with free rovers
SQUARE_RAD = math.radians(1.0)   # each rover's Eq. 2 angle this small is square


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

    def row(self) -> dict:
        return {"beam": self.beam, "wall": self.wall, "course": self.course, "stored_index": self.stored_index,
                "outcome": self.outcome, "reason": self.reason, "step": self.step,
                "alignment_error_m": dict(self.alignment_error_m),
                "alignment_error_detail_m": dict(self.alignment_error_detail_m), "iterations": dict(self.iterations),
                "attempts": self.attempts, "simulated_s": self.simulated_s,
                "seated_by_vision": self.seated_by_vision, "seat_check": self.seat_check,
                "recoveries": self.recoveries}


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


class Build:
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
            stop_after: int | None = None) -> BuildRecord:
        """Every beam of the plan in order; a MissionFailure ends the build (the beam's row says why).
        A resumed build (`placed`: beam -> its row from the stopped run, `team_at`: where that run
        left the team) takes up the first beam not placed; from a wall's approach it first returns
        to the rack. `stop_after`: pause once beam `stop_after` is placed and the team is back at
        the rack (the record's stopped_after)."""
        plans = plan_build(self.site, self.cfg, beams, self.router, check=False)
        placed = placed or {}
        self.record.planned = len(plans)
        self.record.beams = [BeamRecord(p.task.beam, p.task.wall, p.task.course, p.task.stored_index) for p in plans]
        self.record.paths = [{"beam": p.task.beam, "carry": _path(p.carry), "back": _path(p.back)} for p in plans]
        for row in self.record.beams:
            if row.beam in placed:
                _restore(row, placed[row.beam])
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
        m.grasp(m.storage())
        self._follow("carry", plan.carry)
        self._place_until_seated(row)
        row.outcome, row.reason, row.step = SUCCESS, "placed, seated by the vision check", "return"
        if next_index is not None:
            self._return(task, next_index)
            self.record.team_at = "storage start"
        else:
            self._back_off(task.wall)
            self.record.team_at = "wall approach"

    def _return_from(self, task, next_index: int) -> None:
        """A resumed build's first move: from the approach of the wall where the stopped run left
        the team, the return to the rack (the team's pose there is seen again at the front wall)."""
        self.mission = Mission(self.client, self.cfg, self.truth, self.publisher, self.procedure,
                               progress=self.progress, wall=task.wall, course=task.course)
        self.mission.on_step_end = self._note_contacts
        self.progress(f"[build] resume: from wall {task.wall}'s approach back to the rack")
        self._follow("return", self.router.to_front(task.wall))
        self._relocalize()
        self._reverse_to(next_index)

    def _return(self, task, next_index: int) -> None:
        """From the placed beam back to the next stored beam's storage start: back off to the
        wall's approach, round the ring to the front wall's approach (team turns with no beam: each
        rover's heading drifts on its own), see the front wall again and align with it (each
        rover squared up by its own Eq. 2 angle, then phase 1 with free rovers), raise the arms
        over the stored beams, crab onto the rack's axis and reverse along it to the storage
        start, arms back to the carry pose. Only the last leg is dead reckoning, straight, from
        a pose seen."""
        self._back_off(task.wall)
        self._follow("return", self.router.to_front(task.wall))
        self._relocalize()
        self._reverse_to(next_index)

    def _reverse_to(self, next_index: int) -> None:
        """From phase 1's standoff at the front wall, arms up, crab onto the rack's axis and reverse
        along it to stored beam `next_index`'s storage start; arms down; square up to it."""
        m, lift = self.mission, self.router.p.lift_m
        m._begin("rack")
        top = max(b.course for b in self.record.beams if b.wall == 0 and b.outcome == SUCCESS)
        x, y, _z = self.site.slot(0, top)
        h = self.site.wall_heading_rad(0)
        back_m = self.site.beam_width_m / 2 + self.cfg["alignment"]["phase1_standoff_m"]
        here = Pose2(x - back_m * math.cos(h), y - back_m * math.sin(h), h)
        goal = self.router.storage_start(next_index)
        c, s = math.cos(h), math.sin(h)
        dx, dy = goal.x_m - here.x_m, goal.y_m - here.y_m
        along, lateral = c * dx + s * dy, -s * dx + c * dy
        self.client.arm(f"arms up {lift * 100:.0f} cm over the stored beams", 0.0, lift)
        if abs(lateral) > 0.005:
            self.client.act(Crab(lateral))
        self.client.act(Drive(along))
        self.client.arm("arms to the carry pose", 0.0, 0.0)
        m._end()
        # With no beam between them the two rovers' headings drift apart on the reverse (each on
        # its own wheels): each squares up to the stored beam before the storage alignment.
        self._square_up("storage")

    def _relocalize(self) -> None:
        """Against the front wall's top course: the team crabs and drives by both rovers' mean
        Eq. 1 correction to phase 1's standoff (from the approach's 2.4 m a single rover's
        heading is seen to about a degree only, and with no beam between them the two rovers'
        spacing is their own), then each rover squares up by its own Eq. 2 angle, then phase 1
        with free rovers (each its own crab and drive)."""
        a = self.cfg["alignment"]
        free = AlignmentTarget("structure", a["phase1_standoff_m"], tolerance_m=a["phase1_tolerance_m"], free_rovers=True)
        self.mission._begin("relocalize")
        for _ in range(3):
            views, _raw = self.client.observe("structure")
            seen = {r: v for r, v in views.items() if v.sees}
            if not seen:   # the map's approach left the wall out of view: step ahead and look again
                self.progress("[relocalize] neither rover sees the front wall: drive 0.3 m and look again")
                self.client.act(Drive(0.3))
                continue
            corr = {r: correction(v, self.mission.team.rovers[r], free) for r, v in seen.items()}
            drive = sum(c[0] for c in corr.values()) / len(corr)
            crab = sum(c[1] for c in corr.values()) / len(corr)
            self.progress(f"[relocalize] team correction to the front wall ({', '.join(seen)} sees): "
                          f"drive {drive:+.3f} m, crab {crab:+.3f} m")
            if len(seen) == 2 and abs(drive) < 0.05 and abs(crab) < 0.05:
                break
            if abs(crab) >= 0.005:
                self.client.act(Crab(crab))
            if abs(drive) >= 0.005:
                self.client.act(Drive(drive))
        for _ in range(RELOCALIZE_TRIES):
            views = self._see("structure")
            turns = {r: eq2_turn_rad(v) for r, v in views.items()}
            corr = {r: correction(v, self.mission.team.rovers[r], free) for r, v in views.items()}
            self.progress("[relocalize] " + ", ".join(
                f"{r}: Eq. 2 {math.degrees(turns[r]):+.2f} deg, drive {corr[r][0]:+.3f} m, crab {corr[r][1]:+.3f} m"
                for r in corr))
            if any(abs(t) > SQUARE_RAD for t in turns.values()):
                self.client.act(IndependentTurn(turns["srr"], turns["srr2k"]))
                continue
            if all(abs(c[1]) <= RELOCALIZE_LATERAL_M and abs(c[0]) <= RELOCALIZE_RANGE_M for c in corr.values()):
                break
            self.client.act(IndependentCrab(corr["srr"][1], corr["srr2k"][1]))
            self.client.act(IndependentDrive(corr["srr"][0], corr["srr2k"][0]))
        else:
            raise MissionFailure(ALIGNMENT, f"relocalize: not square and in place at the front wall after "
                                 f"{RELOCALIZE_TRIES} observations")
        self.mission._end()

    def _see(self, name: str) -> dict:
        views, _raw = self.client.observe(name)
        blind = [r for r, v in views.items() if not v.sees]
        if blind:
            raise MissionFailure(ALIGNMENT, f"{self.step}: {', '.join(blind)} does not see the {name} "
                                 f"({'; '.join(views[r].reason for r in blind)})")
        return views

    def _square_up(self, name: str) -> None:
        """Each rover turns about its own centre by its own Eq. 2 angle to `name`'s beam until both
        are within SQUARE_RAD (no beam between them)."""
        self.mission._begin("square")
        for _ in range(SQUARE_TRIES):
            views = self._see(name)
            turns = {r: eq2_turn_rad(v) for r, v in views.items()}
            self.progress(f"[square] Eq. 2 angles to the {name}: "
                          + ", ".join(f"{r} {math.degrees(a):+.2f} deg" for r, a in turns.items()))
            if all(abs(a) <= SQUARE_RAD for a in turns.values()):
                break
            self.client.act(IndependentTurn(turns["srr"], turns["srr2k"]))
        self.mission._end()

    def _place_until_seated(self, row: BeamRecord) -> None:
        m = self.mission
        for attempt in range(1, self.place_attempts + 1):
            row.attempts = attempt
            aligned = m.align_structure()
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

    def close(self) -> None:
        self.watch.close()
        self.client.recover = None
        self.client.on_result = None
        self.record.placed_poses = [
            {"name": name, "x_m": body[0][0], "y_m": body[0][1], "z_m": body[0][2],
             "yaw_rad": _yaw(body[1]), "seated": bool(body[2])}
            for name, body in self.truth.beams("free")]

    def _trace(self, result) -> None:
        bodies = self.truth.bodies()
        a, b = bodies.get("srr/chassis"), bodies.get("srr2k/chassis")
        if a is not None and b is not None:
            self.record.trace.append([round(result.utime * 1e-6, 2), self.current.beam if self.current else 0,
                                      round(a[0][0], 3), round(a[0][1], 3), round(b[0][0], 3), round(b[0][1], 3)])

    # -- a formation stop's recovery ------------------------------------------------------------------
    def _recover(self, kind: int, what: str, fields: dict, stopped) -> object | None:
        """Reset the latch, relieve the wrists, then the rest of the motion (formation_relief.py);
        None (the stop stands) when the relief cannot bring the wrists under their limits."""
        row = self.current
        if self._recovering or row is None or row.recoveries >= MAX_RECOVERIES:
            return None
        self._recovering = True
        row.recoveries += 1
        try:
            self.progress(f"[relief] {what}: {stopped.reason}; reset the latch and relieve the wrists")
            reset = self.client.execute(Cmd.KIND_RESET_LATCH, "reset the latched stop")
            if reset.status != Result.STATUS_DONE:
                return None
            if not self._relieve(relief=True):
                return None
            rest = remaining(kind, fields, stopped, self.leader)
            if rest is None:
                return reset
            return self.client.motion(kind, f"{what} (the rest, after the relief)", **rest)
        finally:
            self._recovering = False

    def _relieve(self, target: float = RELIEVED, relief: bool = False) -> bool:
        """The follower's independent drives until the wrists are under `target` of their limits
        (or MAX_RELIEF_STEPS). An along-track drive of the follower twists both wrists alike (the
        beam is rigid); their difference is the lateral force's l·F_Y, which no drive removes.
        Each step probes PROBE_M, reads both slopes of T_Z − T_Z0 and drives the least-squares
        step that brings both toward their references. True when the wrists end under the limits."""
        follower = OTHER[self.leader]
        self.watch.fresh()
        worst, per = self.watch.excess(self.limits)
        if worst <= target:
            return True
        for _ in range(MAX_RELIEF_STEPS):
            if worst <= target or len(per) < 2:
                break
            self.progress(f"[relief] wrists at {worst:.2f} of their limits: " + ", ".join(
                f"{r} T_Z-T_Z0 {t:+.2f} N·m, F_Y-F_Y0 {f:+.1f} N" for r, (t, f) in per.items()))
            before = {r: v[0] for r, v in per.items()}
            self._own_drive(follower, PROBE_M, relief)
            self.watch.fresh()
            worst, per = self.watch.excess(self.limits)
            slopes = {r: (per[r][0] - before[r]) / PROBE_M for r in per}
            norm = sum(a * a for a in slopes.values())
            if not math.isfinite(norm) or norm < 1e-6:
                break
            step = -sum(per[r][0] * slopes[r] for r in per) / norm
            step = max(-MAX_STEP_M, min(MAX_STEP_M, step))
            if abs(step) < 0.001:
                break
            self._own_drive(follower, step, relief)
            self.watch.fresh()
            worst, per = self.watch.excess(self.limits)
        self.progress(f"[relief] wrists at {worst:.2f} of their limits")
        return worst < 1.0

    def _own_drive(self, rover: str, distance_m: float, relief: bool) -> None:
        """The follower's own drive; `relief`: a relief move (command_t.relief: the stop
        thresholds from the wrench at its start, so a wrist left beyond its limit may come back)."""
        d = _own_drive(rover, distance_m)
        self.client.motion(Cmd.KIND_INDEPENDENT_DRIVE, d.describe() + (" (relief)" if relief else ""),
                           srr_distance_m=d.srr_distance_m, srr2k_distance_m=d.srr2k_distance_m,
                           **({"relief": True} if relief else {}))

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
        # With no beam between them the two rovers' headings drift apart on the reverse (each on
        # its own wheels): each squares up to the stored beam before the storage alignment.
        self._square_up("storage")

    def _back_off(self, wall: int) -> None:
        """From the placing range back to the wall's approach (the return route's start)."""
        distance = self.router.p.approach_m - self.cfg["mission"]["place_extension_m"]
        self.mission._begin("depart")
        self.client.motion(Cmd.KIND_DRIVE, f"back off {distance:.2f} m to the approach", distance_m=-distance)
        self.mission._end()

    def _follow(self, name: str, steps: list[Step]) -> None:
        """A route's motions in order (the map's legs: drives, crabs, team turns, arm moves)."""
        self.mission._begin(name)
        for st in steps:
            a = st.action
            if isinstance(a, ArmsTo):
                self.client.arm(a.describe(), 0.0, a.lift_m)
            elif isinstance(a, (Drive, Crab, Turn)):
                self.client.act(a)
                if isinstance(a, Turn) and self.client.carrying:
                    # A team turn leaves the formation strained (the follower's arc is not the
                    # leader's); relieved before the next leg accelerates onto it.
                    self._relieve(AFTER_TURN)
            else:
                raise TypeError(f"not a route step: {a!r}")
        self.mission._end()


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


def _yaw(q_wxyz) -> float:
    w, x, y, z = q_wxyz
    return math.atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z))


def _restore(row: BeamRecord, saved: dict) -> None:
    """A placed beam's row as the stopped run recorded it."""
    for key in ("outcome", "reason", "step", "alignment_error_m", "alignment_error_detail_m", "iterations", "attempts", "simulated_s",
                "seated_by_vision", "seat_check", "recoveries"):
        if key in saved:
            setattr(row, key, saved[key])


def _own_drive(rover: str, distance_m: float) -> IndependentDrive:
    return IndependentDrive(distance_m if rover == "srr" else 0.0, distance_m if rover == "srr2k" else 0.0)


def _path(steps: list[Step]) -> list[tuple[float, float]]:
    out: list[tuple[float, float]] = []
    for st in steps:
        for p in (st.start, st.end):
            xy = (round(p.x_m, 4), round(p.y_m, 4))
            if not out or out[-1] != xy:
                out.append(xy)
    return out


__all__ = ["Build", "BuildRecord", "BeamRecord", "PLACE_ATTEMPTS", "Pose2"]
