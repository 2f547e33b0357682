"""The build's way back to the rack after a placement, by the cameras (construction/build_run.py):
back off to the wall's approach, round the ring to the front wall's approach, relocalize there by
the front wall's fiducials, then a straight reverse along the rack's axis to the next stored
beam's storage start, each rover squared up to it. The crab and the reverse are resolved in the
rack's frame from where the front wall's carry measured that wall to stand (rack_frame.py), not
the map's. A mixin of Build: it uses the build's client, mission, router, site, record, rack and
progress.

Why: team turns with no beam let each rover's heading drift on its own wheels; a return round the
rack (3-4 such turns) arrived 0.3 m to the side with the headings 6° and 11° off (seed 7, exact
map: docs/build.md). Seen again at the front wall, the team reverses 5-7.5 m from a pose it knows
to a few millimetres and a fraction of a degree.
"""

from __future__ import annotations

import math

import rcc

from ..alignment.actions import Crab, Drive, IndependentCrab, IndependentDrive, IndependentTurn, Turn
from ..alignment.geometry import AlignmentTarget, correction, eq2_turn_rad
from ..mission.outcome import ALIGNMENT, SUCCESS, MissionFailure
from ..mission.sequence import Mission
from .rack_frame import relocalization_pose, to_rack
from .route import wrap

Cmd = rcc.command_t
RELOCALIZE_TRIES = 10            # observations at the front wall to square up and stand in place: an
                                 # independent crab turns a rover by up to 1° (campaign seed 9191, trial 2:
                                 # at 6 the observations alternated a turn and a crab to the end)
RELOCALIZE_LATERAL_M = 0.015     # each gripper this near its place along the wall (a vision fit's noise at 2 m: ~5 mm)
RELOCALIZE_RANGE_M = 0.03        # and in range
SQUARE_TRIES = 3                 # independent turns to square up before an alignment with free rovers
SQUARE_RAD = math.radians(1.0)   # each rover's Eq. 2 angle this small is square
REVERSE_MIN_TURN_RAD = math.radians(0.3)   # a smaller turn onto the rack's axis is not made


class RackReturn:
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
        self.rack.relocalized(top)
        turn, along, lateral = self._reverse_legs(top, next_index)
        self.client.arm(f"arms up {lift * 100:.0f} cm over the stored beams", 0.0, lift)
        if abs(turn) > REVERSE_MIN_TURN_RAD:
            self.client.act(Turn(turn), self.unladen_speed_mps)
        if abs(lateral) > 0.005:
            self.client.act(Crab(lateral), self.unladen_speed_mps)
        self.client.act(Drive(along), self.unladen_speed_mps)
        self.client.arm("arms to the carry pose", 0.0, 0.0)
        m._end()
        # With no beam between them the two rovers' headings drift apart on the reverse (each on
        # its own wheels): each squares up to the stored beam before the storage alignment.
        self._square_up("storage")

    def _reverse_legs(self, top: int, next_index: int) -> tuple[float, float, float]:
        """(turn onto the rack's axis, drive, crab) from the relocalization pose against the front
        wall's course `top` to stored beam `next_index`'s storage start: in the rack frame from
        the anchor (rack_frame.py), else (no front-wall carry seen: a resumed build) by the map."""
        here = relocalization_pose(self.site, top, self.cfg["alignment"]["phase1_standoff_m"])
        goal = self.router.storage_start(next_index)
        by_map = (0.0, *here.local(goal.x_m, goal.y_m))
        seen = self.rack.here(self.site, top)
        if seen is None:
            self.progress(f"[rack] by the map: drive {by_map[1]:+.3f} m, crab {by_map[2]:+.3f} m")
            return by_map
        gx, gy = to_rack(self.site, goal.x_m, goal.y_m)
        legs = (wrap(-seen.heading_rad), gx - seen.x_m, gy - seen.y_m)
        self.progress(f"[rack] from the front wall as the carry measured it: turn {math.degrees(legs[0]):+.2f} deg, "
                      f"drive {legs[1]:+.3f} m, crab {legs[2]:+.3f} m (the map: drive {by_map[1]:+.3f} m, "
                      f"crab {by_map[2]:+.3f} m)")
        return legs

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
                self._act_own(IndependentTurn, turns["srr"], turns["srr2k"], 0.001)
                continue
            if all(abs(c[1]) <= RELOCALIZE_LATERAL_M and abs(c[0]) <= RELOCALIZE_RANGE_M for c in corr.values()):
                break
            self._act_own(IndependentCrab, corr["srr"][1], corr["srr2k"][1], 0.001)
            self._act_own(IndependentDrive, corr["srr"][0], corr["srr2k"][0], 0.001)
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
        are within SQUARE_RAD (no beam between them); then each crabs its own Eq. 1 lateral
        correction to the stored beam when either is over RELOCALIZE_LATERAL_M. A reverse with no
        beam lets the two rovers' spacing drift (each heading on its own wheels: 2° over 8 m is
        0.28 m), and the storage alignment moves the team by one rover's view while the other
        does not see its end of the beam."""
        self.mission._begin("square")
        for _ in range(SQUARE_TRIES):
            views = self._see(name)
            turns = {r: eq2_turn_rad(v) for r, v in views.items()}
            self.progress(f"[square] Eq. 2 angles to the {name}: "
                          + ", ".join(f"{r} {math.degrees(a):+.2f} deg" for r, a in turns.items()))
            if all(abs(a) <= SQUARE_RAD for a in turns.values()):
                break
            self._act_own(IndependentTurn, turns["srr"], turns["srr2k"], 0.001)
        else:
            views = self._see(name)   # after the last turn
        if name == "storage":
            target = self.mission.storage_target()
            crabs = {r: correction(v, self.mission.team.rovers[r], target)[1] for r, v in views.items()}
            if any(abs(c) > RELOCALIZE_LATERAL_M for c in crabs.values()):
                self.progress("[square] each rover crabs to its end of the stored beam: "
                              + ", ".join(f"{r} {c:+.3f} m" for r, c in crabs.items()))
                self._act_own(IndependentCrab, crabs["srr"], crabs["srr2k"], 0.001)
        self.mission._end()

    def _act_own(self, kind, srr: float, srr2k: float, least: float) -> None:
        """An independent motion of each rover its own amount; one under `least` (the executive's
        smallest, 1 mm or 1 mrad) is not made, and none at all when both are under it."""
        srr, srr2k = (v if abs(v) >= least else 0.0 for v in (srr, srr2k))
        if srr or srr2k:
            self.client.act(kind(srr, srr2k))

    def _back_off(self, wall: int) -> None:
        """From the placing range back to the wall's approach (the return route's start)."""
        distance = self.router.p.approach_m - self.cfg["mission"]["place_extension_m"]
        self.mission._begin("depart")
        self.client.motion(Cmd.KIND_DRIVE, f"back off {distance:.2f} m to the approach", distance_m=-distance,
                           speed_mps=self.unladen_speed_mps)
        self.mission._end()
