"""The team motions the alignment selects (§3.2.1, Fig. 3), in the executive's units and signs:
drive along the rover +x (forward), crab along +y (left), turn counter-clockwise positive about
the beam's midpoint, independent drives each along its own +x, independent crabs each along its
own +y and independent turns each about its own centre (these two only with no beam between the
grippers: the executive refuses them otherwise). Metres and radians."""

from __future__ import annotations

import math
from dataclasses import dataclass


@dataclass(frozen=True)
class Drive:
    distance_m: float

    def describe(self) -> str:
        return f"drive {self.distance_m:+.3f} m"


@dataclass(frozen=True)
class Crab:
    distance_m: float

    def describe(self) -> str:
        return f"crab {self.distance_m:+.3f} m"


@dataclass(frozen=True)
class Turn:
    angle_rad: float

    def describe(self) -> str:
        return f"turn {math.degrees(self.angle_rad):+.2f} deg"


@dataclass(frozen=True)
class _OwnDistances:
    """Each rover's own signed distance along its own axis (the subclass's `motion`)."""

    srr_distance_m: float
    srr2k_distance_m: float
    motion = ""  # a class attribute, not a field

    def describe(self) -> str:
        return (f"independent {self.motion}s srr {self.srr_distance_m:+.3f} m, "
                f"srr2k {self.srr2k_distance_m:+.3f} m")


class IndependentDrive(_OwnDistances):
    motion = "drive"  # along each rover's own +x


class IndependentCrab(_OwnDistances):
    motion = "crab"   # along each rover's own +y


@dataclass(frozen=True)
class IndependentTurn:
    srr_angle_rad: float
    srr2k_angle_rad: float

    def describe(self) -> str:
        return (f"independent turns srr {math.degrees(self.srr_angle_rad):+.2f} deg, "
                f"srr2k {math.degrees(self.srr2k_angle_rad):+.2f} deg")


Action = Drive | Crab | Turn | IndependentDrive | IndependentCrab | IndependentTurn


def describe_actions(actions: tuple[Action, ...] | list[Action]) -> str:
    return "; ".join(a.describe() for a in actions) if actions else "none"
