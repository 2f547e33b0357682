"""Clearances of a route: the area each of the team's parts (footprint.py) sweeps in each motion
against the site's obstacles whose height bands overlap the part's within `vertical_margin_m`.
A drive or crab translates a convex part, so its swept area is exactly the convex hull of its
start and end placements; a turn about the team centre is judged at its placements every
`step_rad` (2°: between two, a point 1.6 m out strays 0.25 mm beyond them, below any margin here).
Obstacles:

  walls         every wall's beams up to the planned top course (each course's offset), from
                the ground to the top course's top face
  supports      the rack's two supports, ground to support_height_m
  stored beams  the beams still in the rack, on the supports

A band test, not a 3D solid test: a part and an obstacle whose bands do not overlap (the carried
beam above the walls and stored beams, the rovers' bodies below the stored beams' ends) do not
count. Distances are shapely's polygon distances (0 when they overlap).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from shapely import affinity
from shapely.geometry import MultiPolygon, Polygon, box
from shapely.ops import unary_union

from ..alignment.actions import Crab, Drive, Turn
from .footprint import Part, team_parts
from .order import COURSES_PER_BUILD
from .route import Pose2, Step
from .site_map import WALLS, SiteMap


@dataclass(frozen=True)
class Obstacle:
    name: str
    shape: Polygon
    z_low_m: float
    z_high_m: float


@dataclass(frozen=True)
class Closest:
    clearance_m: float
    part: str
    obstacle: str
    pose: Pose2


def _rect(cx: float, cy: float, yaw: float, half_x: float, half_y: float) -> Polygon:
    p = box(-half_x, -half_y, half_x, half_y)
    return affinity.translate(affinity.rotate(p, yaw, origin=(0, 0), use_radians=True), cx, cy)


def obstacles(site: SiteMap, stored: range | list[int]) -> list[Obstacle]:
    """The walls (to the planned top course), the supports and the stored beams `stored`."""
    top = site.courses_built + COURSES_PER_BUILD
    out = []
    for wall in WALLS:
        for course in range(top):
            x, y, _ = site.slot(wall, course)
            out.append(Obstacle(f"wall{wall}/course{course}",
                                _rect(x, y, site.wall_heading_rad(wall), site.beam_width_m / 2, site.beam_length_m / 2),
                                0.0, top * site.beam_height_m))
    rack = site.storage
    for k, side in enumerate((1.0, -1.0)):
        cx, cy = rack.to_world(0.0, side * site.support_y_m)
        out.append(Obstacle(f"rack/support{k}", _rect(cx, cy, rack.yaw_rad, site.rack_half_length_m(), 0.05),
                            0.0, site.support_height_m))
    for i in stored:
        cx, cy = site.stored_beam_x(i)
        out.append(Obstacle(f"stored{i}", _rect(cx, cy, rack.yaw_rad, site.beam_width_m / 2, site.beam_length_m / 2),
                            site.support_height_m, site.support_height_m + site.beam_height_m))
    return out


def placed(part: Part, pose: Pose2) -> Polygon:
    g = affinity.rotate(part.shape, pose.heading_rad, origin=(0, 0), use_radians=True)
    return affinity.translate(g, pose.x_m, pose.y_m)


def placements(part: Part, step: Step, step_rad: float = math.radians(2.0)) -> list[Polygon]:
    """Polygons covering the area `part` sweeps during `step`: the convex hull of its start and
    end placements for a translation, its placements every step_rad for a turn."""
    a, s, e = step.action, step.start, step.end
    if isinstance(a, Turn):
        n = max(1, math.ceil(abs(a.angle_rad) / step_rad))
        return [placed(part, Pose2(s.x_m, s.y_m, s.heading_rad + a.angle_rad * k / n)) for k in range(n + 1)]
    if isinstance(a, (Drive, Crab)):
        return [MultiPolygon([placed(part, s), placed(part, e)]).convex_hull]
    return [placed(part, s)]


def route_clearance(steps: list[Step], settings: dict, obstacles_now: list[Obstacle],
                    vertical_margin_m: float = 0.02) -> Closest:
    """The least clearance of any part to any obstacle in its band over the whole route."""
    best = Closest(math.inf, "", "", Pose2(0, 0, 0))
    unions: dict[tuple[str, ...], object] = {}
    for step in steps:
        for part in team_parts(settings, carrying=step.carrying, lift_m=step.lift_m):
            near = [o for o in obstacles_now
                    if part.z_low_m < o.z_high_m + vertical_margin_m and o.z_low_m < part.z_high_m + vertical_margin_m]
            if not near:
                continue
            key = tuple(o.name for o in near)
            if key not in unions:
                unions[key] = unary_union([o.shape for o in near])
            for area in placements(part, step):
                d = area.distance(unions[key])
                if d < best.clearance_m:
                    ob = min(near, key=lambda o: area.distance(o.shape))
                    best = Closest(d, part.name, ob.name, step.start)
    return best
