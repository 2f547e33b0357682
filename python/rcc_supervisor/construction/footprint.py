"""The team's footprint in its own frame (x forward, y left, origin the team centre: the grasp
points' midpoint), part by part with the height band each occupies, from the world config (the
same numbers the simulator builds its bodies from; cpp/sim/src/rover.cc, arm.cc, collision.cc).

  srr, srr2k   the rover's body: chassis box and wheels (a wheel's tyre kTyreWidthM wide), from
               the ground to the chassis top
  arms         each arm from the chassis front to the wrist, at the carry height
  beam         the carried beam, at the carry height (plus the lift when raised)

The chassis centre sits arm_reach_m behind its grasp point and gripper_offset_y_m outboard of it
(rover.cc); the grasp points are the beam's grasp spacing apart, SRR on the left.
"""

from __future__ import annotations

from dataclasses import dataclass

from shapely.geometry import Polygon, box

TYRE_WIDTH_M = 0.06   # the simulator's tyre (cpp/sim/src/collision.cc, kWheelWidthM)
ARM_WIDTH_M = 0.15    # the wrist cube's side (cpp/sim/src/world_impl.h, kWristSizeM)
WRIST_HALF_M = 0.075


@dataclass(frozen=True)
class Part:
    name: str
    shape: Polygon        # team frame
    z_low_m: float
    z_high_m: float


def _rover_part(name: str, rover: dict, grasp_y: float) -> Part:
    cx = -float(rover["arm_reach_m"])
    cy = grasp_y - float(rover["gripper_offset_y_m"])
    half_x = max(float(rover["chassis_length_m"]) / 2, float(rover["wheelbase_m"]) / 2 + float(rover["wheel_radius_m"]))
    half_y = max(float(rover["chassis_width_m"]) / 2, float(rover["track_m"]) / 2 + TYRE_WIDTH_M / 2)
    top = float(rover["wheel_radius_m"]) + 0.005 + float(rover["chassis_above_axle_m"]) + float(rover["chassis_height_m"]) / 2
    return Part(name, box(cx - half_x, cy - half_y, cx + half_x, cy + half_y), 0.0, top)


def team_parts(settings: dict, carrying: bool, lift_m: float = 0.0) -> list[Part]:
    """The team's parts; with the beam when `carrying`, raised by `lift_m` above the carry pose."""
    w = settings["world"]
    b = w["beam"]
    half_g = (float(b["length_m"]) - 2 * float(b["grasp_inset_m"])) / 2
    srr, srr2k = w["srr"], w["srr2k"]
    parts = [_rover_part("srr", srr, +half_g), _rover_part("srr2k", srr2k, -half_g)]
    carry_z = min(float(srr["carry_height_m"]), float(srr2k["carry_height_m"])) + 0.005 + lift_m
    for name, rover, gy in (("srr/arm", srr, +half_g), ("srr2k/arm", srr2k, -half_g)):
        reach = float(rover["arm_reach_m"])
        chassis_front = -reach + float(rover["chassis_length_m"]) / 2
        parts.append(Part(name, box(chassis_front, gy - ARM_WIDTH_M / 2, WRIST_HALF_M, gy + ARM_WIDTH_M / 2),
                          carry_z - 0.04, carry_z + WRIST_HALF_M))
    if carrying:
        hw, hl, hh = float(b["width_m"]) / 2, float(b["length_m"]) / 2, float(b["height_m"]) / 2
        parts.append(Part("beam", box(-hw, -hl, hw, hl), carry_z - hh, carry_z + hh))
    return parts
