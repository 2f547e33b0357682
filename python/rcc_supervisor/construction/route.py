"""Routes between the rack and the walls, as team motions (drives, crabs, team turns about the
team centre), from the site map's belief.

Waypoints (structure frame s: the map's structure centre and yaw; rack frame r likewise):
  G_j   the grasp pose at stored beam j (team centre on the beam, heading the rack's +x)
  E     the rack's exit on its axis, beyond the rack's +x end by the team's sweep radius (the
        farthest point of its footprint from the team centre) plus `margin_m`: a turn there
        clears the rack
  A_w   wall w's approach: `approach_m` outside the wall's slot on its normal, facing the wall;
        phase 1 of the alignment starts here (its fiducials in view)
  lanes y_s = ±R, x_s = ±R: the square ring about the structure, R = the walls' half extent
        plus the sweep radius plus `margin_m` (at least the approaches' distance), on which a
        turn clears every wall; its corners K
  B     the rack's entry on its axis before its -x end, as E after it
Carry (beam j to wall w): lifted (lift_m) over the rack's other beams, G_j → E, arms to the carry
pose, then E → A_0 (front), E → south lane → A_1 (right), → north lane → A_3 (left), → south
lane → K_se → A_2 (back), and a turn to face the wall. Return (no beam: the arms ride 5 mm above
the stored beams, so the team goes round the rack): A_w → its lane (south for walls 0-2, north
for 3) → along the lane past the rack's -x end → B → the approach pose of the next stored beam.

Legs to motions: a leg is split along the team's heading into a drive and a crab when its
lateral part is at most `crab_max_m`; else the team turns to face it (the smaller turn, never
more than 180°) and drives it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from ..alignment.actions import Crab, Drive, Turn
from .footprint import team_parts
from .order import BeamTask
from .site_map import Landmark, SiteMap

EPS_M = 1e-3         # m: likewise a shorter drive or crab
EPS_RAD = 1e-3       # rad: a smaller turn is not worth making (the executive refuses it)


def wrap(a: float) -> float:
    return math.atan2(math.sin(a), math.cos(a))


@dataclass(frozen=True)
class Pose2:
    x_m: float
    y_m: float
    heading_rad: float

    def local(self, x_m: float, y_m: float) -> tuple[float, float]:
        """(along, left) of the point (x_m, y_m) in this pose's frame."""
        c, s = math.cos(self.heading_rad), math.sin(self.heading_rad)
        dx, dy = x_m - self.x_m, y_m - self.y_m
        return c * dx + s * dy, -s * dx + c * dy


@dataclass(frozen=True)
class ArmsTo:
    """Arms to the carry pose raised by lift_m (the team stands still)."""
    lift_m: float

    def describe(self) -> str:
        return f"arms to carry + {self.lift_m:.3f} m"


@dataclass(frozen=True)
class Step:
    action: Drive | Crab | Turn | ArmsTo
    start: Pose2
    end: Pose2
    carrying: bool
    lift_m: float


@dataclass(frozen=True)
class RouteParams:
    approach_m: float = 2.4      # A_w from the wall: phase-1 standoff (1.4 m) + 1 m of dead-reckoning budget
    storage_standoff_m: float = 1.0  # the storage alignment's start, short of the stored beam's centre
    margin_m: float = 0.3        # turn points' clearance beyond the sweep radius
    crab_max_m: float = 0.5      # lateral legs up to this are crabbed
    lift_m: float = 0.1          # over the rack (mission.lift_clear_m)

    @classmethod
    def from_settings(cls, settings: dict) -> RouteParams:
        return cls(approach_m=float(settings["alignment"]["phase1_standoff_m"]) + 1.0,
                   lift_m=float(settings["mission"]["lift_clear_m"]))


def sweep_radius_m(settings: dict) -> float:
    """The farthest point of the team's footprint (carrying) from the team centre."""
    r = 0.0
    for part in team_parts(settings, carrying=True):
        for x, y in part.shape.exterior.coords:
            r = max(r, math.hypot(x, y))
    return r


class Router:
    def __init__(self, site: SiteMap, settings: dict, params: RouteParams | None = None):
        self.site = site
        self.p = params or RouteParams.from_settings(settings)
        self.sweep_m = sweep_radius_m(settings)
        wall_extent = site.side_m / 2 + site.beam_width_m / 2
        along_extent = site.beam_length_m / 2 + site.lateral_offset_m
        half = max(wall_extent, along_extent)
        self.lane_m = max(math.hypot(half, half) + self.sweep_m + self.p.margin_m, site.side_m / 2 + self.p.approach_m)
        self.rack_end_m = site.rack_half_length_m()

    # -- frames -----------------------------------------------------------------------------------
    def s(self, x: float, y: float) -> tuple[float, float]:
        return self.site.structure.to_world(x, y)

    def r(self, x: float, y: float) -> tuple[float, float]:
        return self.site.storage.to_world(x, y)

    def exit_point(self) -> tuple[float, float]:
        return self.r(self.rack_end_m + self.sweep_m + self.p.margin_m, 0.0)

    def entry_point(self) -> tuple[float, float]:
        return self.r(-(self.rack_end_m + self.sweep_m + self.p.margin_m), 0.0)

    def approach(self, wall: int) -> Pose2:
        h = self.site.wall_heading_rad(wall)
        x0, y0, _ = self.site.slot(wall, 0)
        return Pose2(x0 - self.p.approach_m * math.cos(h), y0 - self.p.approach_m * math.sin(h), h)

    def grasp_pose(self, index: int) -> Pose2:
        x, y = self.site.stored_beam_x(index)
        return Pose2(x, y, self.site.storage.yaw_rad)

    def storage_start(self, index: int) -> Pose2:
        g = self.grasp_pose(index)
        return Pose2(g.x_m - self.p.storage_standoff_m * math.cos(g.heading_rad),
                     g.y_m - self.p.storage_standoff_m * math.sin(g.heading_rad), g.heading_rad)

    def _lx(self, xy: tuple[float, float]) -> float:
        """x of a world point in the structure frame."""
        sx = self.site.structure
        dx, dy = xy[0] - sx.x_m, xy[1] - sx.y_m
        return math.cos(sx.yaw_rad) * dx + math.sin(sx.yaw_rad) * dy

    def _via(self, wall: int, outbound: bool) -> list[tuple[float, float]]:
        """The ring points (structure frame) between the rack's axis and wall `wall`'s approach."""
        R = self.lane_m
        ra = self.site.side_m / 2 + self.p.approach_m
        if outbound:
            lx = self._lx(self.exit_point())
            table = {0: [], 1: [(lx, -R), (0.0, -R)], 3: [(lx, R), (0.0, R)],
                     2: [(lx, -R), (R, -R), (R, 0.0)]}
        else:
            lx = self._lx(self.entry_point())
            table = {0: [(-ra, -R), (lx, -R)], 1: [(0.0, -R), (lx, -R)], 3: [(0.0, R), (lx, R)],
                     2: [(R, 0.0), (R, -R), (lx, -R)]}
        return [self.s(x, y) for x, y in table[wall]]

    # -- routes -----------------------------------------------------------------------------------
    def carry(self, task: BeamTask) -> list[Step]:
        """From the grasp at the task's stored beam, lifted, to its wall's approach, facing it."""
        steps: list[Step] = []
        pose = self._legs(steps, self.grasp_pose(task.stored_index), [self.exit_point()], carrying=True,
                          lift=self.p.lift_m)
        steps.append(Step(ArmsTo(0.0), pose, pose, True, 0.0))
        a = self.approach(task.wall)
        pose = self._legs(steps, pose, self._via(task.wall, outbound=True) + [(a.x_m, a.y_m)], carrying=True, lift=0.0)
        self._turn_to(steps, pose, a.heading_rad, carrying=True, lift=0.0)
        return steps

    def back(self, task: BeamTask, next_index: int | None) -> list[Step]:
        """From the task's wall approach, without a beam, to the storage start of stored beam
        `next_index` (to the rack's entry when None)."""
        b = self.entry_point()
        target = self.storage_start(next_index) if next_index is not None else Pose2(*b, self.site.storage.yaw_rad)
        steps: list[Step] = []
        points = self._via(task.wall, outbound=False) + [b, (target.x_m, target.y_m)]
        pose = self._legs(steps, self.approach(task.wall), points, carrying=False, lift=0.0)
        self._turn_to(steps, pose, target.heading_rad, carrying=False, lift=0.0)
        return steps

    def to_front(self, wall: int) -> list[Step]:
        """From wall `wall`'s approach, without a beam, round the ring to the front wall's
        approach A_0, facing it (nothing for the front wall itself): where the team sees the front
        wall's fiducials again before it reverses into the rack."""
        if wall == 0:
            return []
        R, ra = self.lane_m, self.site.side_m / 2 + self.p.approach_m
        ring = {1: [(-ra, -R)], 3: [(-ra, R)], 2: [(R, -R), (-ra, -R)]}[wall]
        a0 = self.approach(0)
        steps: list[Step] = []
        pose = self._legs(steps, self.approach(wall), [self.s(x, y) for x, y in ring] + [(a0.x_m, a0.y_m)],
                          carrying=False, lift=0.0)
        self._turn_to(steps, pose, a0.heading_rad, carrying=False, lift=0.0)
        return steps

    # -- legs to motions ----------------------------------------------------------------------------
    def _turn_to(self, steps: list[Step], pose: Pose2, heading: float, carrying: bool, lift: float) -> Pose2:
        d = wrap(heading - pose.heading_rad)
        if abs(d) <= EPS_RAD:
            return pose
        end = Pose2(pose.x_m, pose.y_m, wrap(pose.heading_rad + d))
        steps.append(Step(Turn(d), pose, end, carrying, lift))
        return end

    def _legs(self, steps: list[Step], pose: Pose2, points: list[tuple[float, float]], carrying: bool,
              lift: float) -> Pose2:
        for x, y in points:
            dx, dy = x - pose.x_m, y - pose.y_m
            if math.hypot(dx, dy) <= EPS_M:
                continue
            c, s = math.cos(pose.heading_rad), math.sin(pose.heading_rad)
            along, lateral = c * dx + s * dy, -s * dx + c * dy
            if abs(lateral) > self.p.crab_max_m:
                pose = self._turn_to(steps, pose, math.atan2(dy, dx), carrying, lift)
                c, s = math.cos(pose.heading_rad), math.sin(pose.heading_rad)
                along, lateral = c * dx + s * dy, -s * dx + c * dy
            if abs(along) > EPS_M:
                end = Pose2(pose.x_m + c * along, pose.y_m + s * along, pose.heading_rad)
                steps.append(Step(Drive(along), pose, end, carrying, lift))
                pose = end
            if abs(lateral) > EPS_M:
                end = Pose2(pose.x_m - s * lateral, pose.y_m + c * lateral, pose.heading_rad)
                steps.append(Step(Crab(lateral), pose, end, carrying, lift))
                pose = end
        return pose


def plan_summary(steps: list[Step]) -> dict:
    """Counts and lengths of a route's motions."""
    out = {"drive_m": 0.0, "crab_m": 0.0, "turns": 0, "turn_rad": 0.0}
    for st in steps:
        a = st.action
        if isinstance(a, Drive):
            out["drive_m"] += abs(a.distance_m)
        elif isinstance(a, Crab):
            out["crab_m"] += abs(a.distance_m)
        elif isinstance(a, Turn):
            out["turns"] += 1
            out["turn_rad"] += abs(a.angle_rad)
    return out


__all__ = ["ArmsTo", "Landmark", "Pose2", "RouteParams", "Router", "Step", "plan_summary", "wrap"]
