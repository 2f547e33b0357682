"""One rover's observation as the alignment uses it: valid and model-checked, or not visible.

Frame: the rover's (x forward, y left, z up), at the grasp point of the rover's own end of the
target beam (fiducial_observation_t; docs/alignment.md). `direction` is the fitted target beam's
unit axis toward its +y end in that frame: its x part is the rover's yaw against the beam, its z
part the rover's roll against it (the structure's courses and the stored beams lie level).
"""

from __future__ import annotations

import math
from dataclasses import dataclass


@dataclass(frozen=True)
class RoverView:
    rover: str                    # "srr" or "srr2k"
    sees: bool                    # a valid, model-checked fit (False: "not visible")
    range_x_m: float = math.nan   # X of Eq. 1
    lateral_y_m: float = math.nan  # Y of Eq. 1
    delta_x_t_m: float = math.nan  # ΔX_T of Eq. 2: range_left - range_right of the fiducial groups
    delta_y_t_m: float = math.nan  # ΔY_T of Eq. 2: their known lateral distance
    height_z_m: float = math.nan  # the fiducials' mean height (the beam's mid-height), rover frame
    direction: tuple[float, float, float] = (math.nan, math.nan, math.nan)  # target beam's axis, +y end
    reason: str = ""              # why not visible

    def __post_init__(self) -> None:
        if self.rover not in ("srr", "srr2k"):
            raise ValueError(f"rover = {self.rover!r}: accepted 'srr' or 'srr2k'")
        if self.sees:
            for name in ("range_x_m", "lateral_y_m", "delta_x_t_m", "delta_y_t_m", "height_z_m"):
                value = getattr(self, name)
                if not math.isfinite(value):
                    raise ValueError(f"{self.rover}: a valid observation with {name} = {value}")
            if self.delta_y_t_m <= 0.0:
                raise ValueError(f"{self.rover}: delta_y_t_m = {self.delta_y_t_m}: accepted > 0")
            norm = math.sqrt(sum(c * c for c in self.direction)) if len(self.direction) == 3 else math.nan
            if not (abs(norm - 1.0) < 1e-6 and self.direction[1] > 0.0):
                raise ValueError(f"{self.rover}: direction = {tuple(self.direction)}: accepted a unit vector "
                                 "with y > 0 (the target beam's axis toward its +y end, facing it)")

    @staticmethod
    def blind(rover: str, reason: str = "not visible") -> RoverView:
        return RoverView(rover=rover, sees=False, reason=reason)

    def summary(self) -> str:
        if not self.sees:
            return f"{self.rover}: not visible ({self.reason})"
        return (f"{self.rover}: X {self.range_x_m:.3f} m, Y {self.lateral_y_m:+.3f} m, "
                f"local heading {math.degrees(math.atan2(self.delta_x_t_m, self.delta_y_t_m)):+.2f} deg")
