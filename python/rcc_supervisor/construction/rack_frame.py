"""Where the front wall stands in the rack's own frame, as the team's motions measured it, for the
return's dead reckoning along the rack (construction/rack_return.py).

Why: the site map places the rack and the structure each within ±10 cm and ±2° (site_map.py).
Resolved in the map, the return's 8-10 m reverse from the front wall to the next stored beam can
end 0.6 m across the rack (2° of the wall's heading over 8.4 m is 0.3 m, 2° of the rack's over its
9 m from the structure as much again), past the 0.42 m between the tyres and the rack's
supports: campaign seeds 7171 and 8181 had a wheel on a support and the storage out of view.

Contract. Rack frame r: x along the rack's axis (toward the structure), y left, origin the rack's
centre; the stored beams' grasp poses in it are exact (the rack's own layout). The team centre
(the grippers' midpoint) is dead-reckoned in r from a grasp, where the storage alignment has just
put it on stored beam j square to it, through every motion the executive reports done or stopped
(dead_reckoning.py: achieved distances and the gyros' heading; campaign seed 10101 trial 9, a
carried 5 m drive turned the team 5.3° with no turn commanded), up to the end of the
relocalization at the front wall that follows the placement on that wall: that pose, with the top course then, is the anchor. A later return, from
any wall, relocalizes at the same place relative to the front wall's top course; from the anchor
it turns onto the rack's axis, crabs onto it and reverses along it. Dead reckoning spans the carry
(5-7 m with the beam held, velocity control), the back-off and the relocalization's small moves.
A resumed build takes the stopped run's anchor from its summary ("rack_anchor"); without one
the return uses the map. The anchor also places the structure against the rack (structure_seen):
the carries after it are planned from where it was seen, not from the map.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from .dead_reckoning import advanced, moved_by
from .route import Pose2, wrap
from .site_map import Landmark, SiteMap


def to_rack(site: SiteMap, x_m: float, y_m: float) -> tuple[float, float]:
    """A map (world) point in the rack frame of `site`'s storage landmark."""
    s = site.storage
    return Pose2(s.x_m, s.y_m, s.yaw_rad).local(x_m, y_m)


def relocalization_pose(site: SiteMap, top_course: int, phase1_standoff_m: float) -> Pose2:
    """The team centre at the relocalization against the front wall's `top_course`, in `site`'s
    frame: that course's slot backed off by half a beam width and phase 1's standoff, facing it."""
    x, y, _z = site.slot(0, top_course)
    h = site.wall_heading_rad(0)
    back_m = site.beam_width_m / 2 + phase1_standoff_m
    return Pose2(x - back_m * math.cos(h), y - back_m * math.sin(h), h)


@dataclass(frozen=True)
class Anchor:
    pose: Pose2      # the team centre at the relocalization pose, rack frame
    top_course: int  # the front wall's top course it was seen against

    def row(self) -> dict:
        """As the run's summary keeps it ("rack_anchor"), for a resume."""
        return {"x_m": self.pose.x_m, "y_m": self.pose.y_m, "heading_rad": self.pose.heading_rad,
                "top_course": self.top_course}

    @staticmethod
    def of_row(row: dict) -> Anchor:
        """From a summary's "rack_anchor"; ValueError naming what is missing or not finite."""
        try:
            values = [float(row[k]) for k in ("x_m", "y_m", "heading_rad")]
            top = int(row["top_course"])
        except (KeyError, TypeError, ValueError) as error:
            raise ValueError(f"rack_anchor {row!r}: needs x_m, y_m, heading_rad and top_course ({error})") from error
        if not all(math.isfinite(v) for v in values):
            raise ValueError(f"rack_anchor {row!r}: not finite")
        return Anchor(Pose2(*values), top)


class RackFrame:
    def __init__(self, leader: str = "srr") -> None:
        self.leader = leader
        self.pose: Pose2 | None = None     # dead-reckoned team centre, rack frame (None: not tracking)
        self.anchor: Anchor | None = None

    def grasped(self, site: SiteMap, stored_index: int) -> None:
        """The team has just gripped stored beam `stored_index`, square to it: track from there."""
        x, y = to_rack(site, *site.stored_beam_x(stored_index))
        self.pose = Pose2(x, y, 0.0)

    def moved(self, command, result) -> None:
        """One motion's result (its command beside it): the pose moved by what was achieved."""
        if self.pose is None or command is None:
            return
        self.pose = advanced(self.pose, command, result, self.leader)

    def relocalized(self, top_course: int) -> None:
        """The team stands at the relocalization pose of the front wall's `top_course`: when it
        was tracked there, that is the anchor (tracking ends)."""
        if self.pose is not None:
            self.anchor = Anchor(self.pose, top_course)
        self.pose = None

    def structure_seen(self, site: SiteMap, phase1_standoff_m: float) -> Landmark | None:
        """The structure's landmark as the front wall's carry measured it against the rack: the
        map's structure placed by the anchor instead of the map's relocalization pose (the
        structure rigid about its front wall), in `site`'s frame through its rack. None without
        an anchor."""
        a = self.anchor
        if a is None:
            return None
        here = relocalization_pose(site, a.top_course, phase1_standoff_m)
        s = site.structure
        along, left = here.local(s.x_m, s.y_m)
        in_rack = moved_by(a.pose, along, left, wrap(s.yaw_rad - here.heading_rad))
        x_m, y_m = site.storage.to_world(in_rack.x_m, in_rack.y_m)
        return Landmark(x_m, y_m, wrap(site.storage.yaw_rad + in_rack.heading_rad))

    def here(self, site: SiteMap, top_course: int) -> Pose2 | None:
        """The relocalization pose against `top_course` in the rack frame: the anchor moved by the
        two courses' offset along the wall (the map's structure geometry, exact within it)."""
        a = self.anchor
        if a is None:
            return None
        x0, y0, _ = site.slot(0, a.top_course)
        x1, y1, _ = site.slot(0, top_course)
        along, lateral = Pose2(x0, y0, site.wall_heading_rad(0)).local(x1, y1)
        return moved_by(a.pose, along, lateral)
