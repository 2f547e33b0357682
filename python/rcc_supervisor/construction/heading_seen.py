"""The structure's heading relative to the rack as the team measured it, for the return's dead
reckoning (construction/rack_return.py).

Contract: the site map places the rack and the structure each within ±2° (site_map.py), so their
relative heading is known to ±4° only: over the return's 8-10 m reverse along the rack that is up
to 0.6 m across it, past the 0.42 m between the tyres and the rack's supports. The team measures
the relative heading on every carry instead. At the grasp it faces the rack's +x (the storage
alignment squares it to the stored beam, Eq. 2); at the end of phases 1 and 2 it faces wall w's
normal (squared to that wall's fiducials). The team turns it made in between (each
motion_result_t.achieved_angle_rad) are the wall's normal less the rack's heading, so

    structure yaw (map frame) = rack yaw (map) + Σ turns − w·π/2.

The estimate is the circular mean over the front wall's carries (no turns on the way: only the
alignments' small turns) when there is one, else over every wall's. The map's positions stay as
surveyed (±10 cm each).
"""

from __future__ import annotations

import math
from dataclasses import replace

from .site_map import SiteMap


class HeadingSeen:
    def __init__(self) -> None:
        self.turned_rad = 0.0                         # team yaw since the last grasp
        self.seen: list[tuple[int, float]] = []       # (wall, structure yaw in the map frame)

    def grasped(self) -> None:
        self.turned_rad = 0.0

    def turned(self, angle_rad: float) -> None:
        if math.isfinite(angle_rad):
            self.turned_rad += angle_rad

    def aligned_at(self, site: SiteMap, wall: int) -> float:
        """The team stands square to wall `wall` with the beam it grasped: one measurement (rad)."""
        yaw = site.storage.yaw_rad + self.turned_rad - wall * math.pi / 2.0
        yaw = math.atan2(math.sin(yaw), math.cos(yaw))
        self.seen.append((wall, yaw))
        return yaw

    def structure_yaw_rad(self) -> float | None:
        front = [y for w, y in self.seen if w == 0]
        values = front or [y for _w, y in self.seen]
        if not values:
            return None
        return math.atan2(sum(math.sin(y) for y in values), sum(math.cos(y) for y in values))

    def site(self, site: SiteMap) -> SiteMap:
        """`site` with the structure turned to the measured heading (as surveyed without one)."""
        yaw = self.structure_yaw_rad()
        return site if yaw is None else replace(site, structure=replace(site.structure, yaw_rad=yaw))
