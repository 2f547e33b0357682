"""A planned route's legs re-aimed, one at a time, from where the team is dead-reckoned to be.

Law: each step of a route (route.py) keeps its planned end pose; the motion that reaches it is
computed from the team's dead-reckoned pose (dead_reckoning.py, in the map frame from the
route's start) when the step begins: a turn turns to the step's end heading, a drive drives the
distance to its end point along the team's heading, a crab crabs across it. After a drive whose
end point lies more than LATERAL_FIX_M across the team's heading (a drive that slipped round: a
carried 4.6 m drive out of the rack turned the team 4.2° at campaign seed 10101 trial 9) the
team crabs onto it; at the route's end the team turns to the planned heading when it is more
than HEADING_FIX_RAD off. A planned route replayed open loop instead carries every turn's and
every drive's heading error into the next leg: that trial's carry to the right wall reached its
last leg 12° off and drove the leader's wrist past its limit beside the structure.
"""

from __future__ import annotations

import math

from ..alignment.actions import Crab, Drive, Turn
from .route import EPS_M, EPS_RAD, Pose2, Step, wrap

LATERAL_FIX_M = 0.08                  # a drive's end point farther across is crabbed onto
HEADING_FIX_RAD = math.radians(1.0)   # the route's end heading: a larger error is turned away


def leg(step: Step, here: Pose2) -> Drive | Crab | Turn | None:
    """The motion that takes the team from `here` to the step's end (None: already there)."""
    a = step.action
    if isinstance(a, Turn):
        d = wrap(step.end.heading_rad - here.heading_rad)
        return Turn(d) if abs(d) > EPS_RAD else None
    along, left = here.local(step.end.x_m, step.end.y_m)
    if isinstance(a, Drive):
        return Drive(along) if abs(along) > EPS_M else None
    if isinstance(a, Crab):
        return Crab(left) if abs(left) > EPS_M else None
    raise TypeError(f"not a motion step: {a!r}")


def after_drive(step: Step, here: Pose2, crab_max_m: float) -> Crab | None:
    """After a drive step: the crab onto its end point when it lies beyond LATERAL_FIX_M across
    (at most crab_max_m; a larger miss is left to the next legs, which aim from here)."""
    _along, left = here.local(step.end.x_m, step.end.y_m)
    if abs(left) <= LATERAL_FIX_M:
        return None
    return Crab(math.copysign(min(abs(left), crab_max_m), left))


def final_turn(steps: list[Step], here: Pose2) -> Turn | None:
    """At the route's end: the turn to its planned heading when more than HEADING_FIX_RAD off."""
    d = wrap(steps[-1].end.heading_rad - here.heading_rad)
    return Turn(d) if abs(d) > HEADING_FIX_RAD else None
