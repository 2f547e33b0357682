"""The site map the supervisor starts from: where the storage rack and the structure are, as it
believes them. The map is config world.storage and world.structure; the world stands both at the
map plus a drawn site error (docs/belief.md: up to ±10 cm per axis and ±2° at scale 1), which
the supervisor never reads. A survey error of the belief itself can be drawn too
(`surveyed`: each landmark displaced by up to `position_error_m` along x and y and turned by up
to `heading_error_rad`, uniform, ±10 cm and ±2° by default). Everything the team places by is
seen by the cameras (phases 1 and 2 against the wall's fiducials, the storage alignment against
the stored beam's): the map only brings the team to where the fiducials are in view.

Layout (as config/world.toml describes it): stored beams along the rack's x at `spacing_m`,
each along the rack's y, on two supports `support_gap_m` inboard of the cones; four walls about
the structure's centre, wall k turned k·90° counter-clockwise from the front wall (wall 0, facing
-x, at x − side/2), course c offset along its wall by `lateral_offset_m` on odd courses.
"""

from __future__ import annotations

import math
import random
from dataclasses import dataclass, replace

DEFAULT_POSITION_ERROR_M = 0.10
DEFAULT_HEADING_ERROR_RAD = math.radians(2.0)
WALLS = (0, 1, 2, 3)


@dataclass(frozen=True)
class Landmark:
    x_m: float
    y_m: float
    yaw_rad: float

    def to_world(self, lx: float, ly: float) -> tuple[float, float]:
        c, s = math.cos(self.yaw_rad), math.sin(self.yaw_rad)
        return self.x_m + c * lx - s * ly, self.y_m + s * lx + c * ly


@dataclass(frozen=True)
class SiteMap:
    storage: Landmark
    structure: Landmark
    stored_count: int
    spacing_m: float
    support_height_m: float
    support_y_m: float            # each support's centre line from the rack's centre line
    side_m: float
    lateral_offset_m: float
    courses_built: int
    beam_length_m: float
    beam_width_m: float
    beam_height_m: float

    @classmethod
    def from_settings(cls, settings: dict) -> SiteMap:
        """The map as configured (world.storage, world.structure): the supervisor's nominal belief."""
        w = settings["world"]
        st, s, b = w["storage"], w["structure"], w["beam"]
        return cls(storage=Landmark(float(st["x_m"]), float(st["y_m"]), float(st["yaw_rad"])),
                   structure=Landmark(float(s["x_m"]), float(s["y_m"]), float(s["yaw_rad"])),
                   stored_count=int(st["count"]), spacing_m=float(st["spacing_m"]),
                   support_height_m=float(st["support_height_m"]),
                   support_y_m=float(b["length_m"]) / 2 - float(b["cone_inset_m"]) - float(st["support_gap_m"]),
                   side_m=float(s["side_m"]), lateral_offset_m=float(s["lateral_offset_m"]),
                   courses_built=int(s["courses_built"]), beam_length_m=float(b["length_m"]),
                   beam_width_m=float(b["width_m"]), beam_height_m=float(b["height_m"]))

    def surveyed(self, seed: int, position_error_m: float = DEFAULT_POSITION_ERROR_M,
                 heading_error_rad: float = DEFAULT_HEADING_ERROR_RAD) -> SiteMap:
        """This map with each landmark displaced and turned by a seeded survey error (uniform
        within ±position_error_m per axis and ±heading_error_rad)."""
        if not (position_error_m >= 0 and heading_error_rad >= 0):
            raise ValueError(f"survey error bounds must be >= 0, got {position_error_m} m, {heading_error_rad} rad")
        rng = random.Random(seed)

        def moved(m: Landmark) -> Landmark:
            return Landmark(m.x_m + rng.uniform(-position_error_m, position_error_m),
                            m.y_m + rng.uniform(-position_error_m, position_error_m),
                            m.yaw_rad + rng.uniform(-heading_error_rad, heading_error_rad))
        return replace(self, storage=moved(self.storage), structure=moved(self.structure))

    # -- the rack ---------------------------------------------------------------------------------
    def stored_beam_x(self, index: int) -> tuple[float, float]:
        """World (x, y) of stored beam `index`, 0 the one nearest -x (the first the team reaches)."""
        if not 0 <= index < self.stored_count:
            raise ValueError(f"stored beam {index}: the rack holds {self.stored_count} (0..{self.stored_count - 1})")
        return self.storage.to_world((index - (self.stored_count - 1) / 2.0) * self.spacing_m, 0.0)

    def rack_half_length_m(self) -> float:
        """Half the supports' length along the rack's x (the beams' span plus 5 cm each end)."""
        return (max(self.stored_count, 1) * self.spacing_m + 0.1) / 2.0

    # -- the walls --------------------------------------------------------------------------------
    def course_offset_m(self, course: int) -> float:
        return self.lateral_offset_m if course % 2 == 1 else 0.0

    def wall_heading_rad(self, wall: int) -> float:
        """The heading of a team facing wall `wall` from outside (toward the structure's centre)."""
        if wall not in WALLS:
            raise ValueError(f"wall {wall}: walls are 0 (front), 1 (right), 2 (back), 3 (left)")
        return self.structure.yaw_rad + wall * math.pi / 2.0

    def slot(self, wall: int, course: int) -> tuple[float, float, float]:
        """(x, y, z) of the centre of the beam of `course` on `wall` when seated; z above the
        structure's base."""
        psi = self.wall_heading_rad(wall) - self.structure.yaw_rad
        lx, ly = -self.side_m / 2.0, self.course_offset_m(course)
        c, s = math.cos(psi), math.sin(psi)
        x, y = self.structure.to_world(c * lx - s * ly, s * lx + c * ly)
        return x, y, self.beam_height_m * (course + 0.5)
