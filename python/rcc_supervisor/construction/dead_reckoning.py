"""The team centre's pose dead-reckoned from the executive's motion results, in any planar frame.

Law: a motion moves the team centre (the grippers' midpoint) by its achieved (along, lateral) in
the team's frame, taken along the heading halfway through the motion, and turns it by the mean of
the two rovers' gyro heading changes (motion_result_t.gyro_yaw_change_rad: the slip turns no
wheel measures are in it). Achieved distances are the leader's for a team motion (the follower
keeps formation on it) and the two rovers' mean for an independent one; a turn moves nothing.
Used by the rack frame (rack_frame.py) and by the route follower (route_follow.py).
"""

from __future__ import annotations

import math

import rcc

from .route import Pose2, wrap

Cmd = rcc.command_t


def moved_by(p: Pose2, along_m: float, lateral_m: float, turn_rad: float = 0.0) -> Pose2:
    """`p` moved `along_m` ahead and `lateral_m` to its left in its own frame, then turned."""
    c, s = math.cos(p.heading_rad), math.sin(p.heading_rad)
    return Pose2(p.x_m + c * along_m - s * lateral_m, p.y_m + s * along_m + c * lateral_m, wrap(p.heading_rad + turn_rad))


def achieved(command, result, leader: str) -> tuple[float, float]:
    """(along, lateral) of the team centre in its own frame before the motion (a turn's is none)."""
    k = command.kind
    lead = result.srr_achieved_m if leader == "srr" else result.srr2k_achieved_m
    if k == Cmd.KIND_DRIVE:
        return math.copysign(lead, command.distance_m), 0.0
    if k == Cmd.KIND_CRAB:
        return 0.0, math.copysign(lead, command.distance_m)
    own = (math.copysign(result.srr_achieved_m, command.srr_distance_m) +
           math.copysign(result.srr2k_achieved_m, command.srr2k_distance_m)) / 2.0
    if k == Cmd.KIND_INDEPENDENT_DRIVE:
        return own, 0.0
    if k == Cmd.KIND_INDEPENDENT_CRAB:
        return 0.0, own
    return 0.0, 0.0


def advanced(pose: Pose2, command, result, leader: str) -> Pose2:
    """`pose` after the motion `command` whose result is `result`."""
    along, lateral = achieved(command, result, leader)
    turn = sum(result.gyro_yaw_change_rad) / len(result.gyro_yaw_change_rad)
    halfway = moved_by(pose, 0.0, 0.0, turn / 2.0)
    return moved_by(halfway, along, lateral, turn / 2.0)
