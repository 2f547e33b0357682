"""The 3D scene of a run, independent of any viewer: what to draw and where, from SIM_TRUTH and the
run's [world] configuration. Foxglove (mcap_export), Rerun (rerun_view) and the top-down animation
all draw from these shapes, so the three views agree.

SIM_TRUTH gives the poses of the rover chassis, grippers and beams (world frame, x east, y north,
z up, quaternions w,x,y,z). The rest is placed from the configuration: each rover's four wheels in
its chassis frame, the arm as a bar from the chassis front to the gripper, the flat sand pit, and
the pads under the structure and the storage. Beams lie along their own y axis.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

ROVERS = ("srr", "srr2k")
COLOURS = {                       # RGBA, 0..1
    "srr": (0.12, 0.47, 0.71, 1.0),
    "srr2k": (0.84, 0.15, 0.16, 1.0),
    "wheel": (0.15, 0.15, 0.15, 1.0),
    "arm": (0.55, 0.55, 0.55, 1.0),
    "gripper": (0.95, 0.75, 0.10, 1.0),
    "beam/carried": (0.95, 0.60, 0.10, 1.0),
    "beam/free": (0.98, 0.88, 0.50, 1.0),
    "beam/structure": (0.55, 0.33, 0.16, 1.0),
    "beam/storage": (0.45, 0.60, 0.30, 1.0),
    "terrain": (0.87, 0.80, 0.62, 1.0),
    "pad": (0.80, 0.72, 0.55, 1.0),
}
IDENTITY = (1.0, 0.0, 0.0, 0.0)


@dataclass(frozen=True)
class Shape:
    """A box (size x, y, z) or a cylinder (size: diameter, diameter, height; axis along its own z),
    at `position` with `quaternion` (w, x, y, z) in `frame` ("world" or a SIM_TRUTH body)."""

    entity: str        # e.g. "srr/chassis", "srr/wheel_fl", "beam4"
    kind: str          # "box" or "cylinder"
    frame: str
    position: tuple
    quaternion: tuple
    size: tuple
    colour: tuple


def quat_multiply(a, b):
    aw, ax, ay, az = a
    bw, bx, by, bz = b
    return (aw * bw - ax * bx - ay * by - az * bz, aw * bx + ax * bw + ay * bz - az * by,
            aw * by - ax * bz + ay * bw + az * bx, aw * bz + ax * by - ay * bx + az * bw)


def rotate(q, v) -> np.ndarray:
    w, x, y, z = q
    r = np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
                  [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
                  [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]])
    return r @ np.asarray(v, dtype=float)


def yaw_of(q) -> float:
    w, x, y, z = q
    return math.atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z))


def beam_role(body_name: str) -> str:
    """"beam4/storage" -> "storage"; the part after the slash says where the beam is."""
    return body_name.split("/", 1)[1] if "/" in body_name else "free"


def truth_bodies(truth) -> dict[str, tuple[tuple, tuple]]:
    """body name -> (position, quaternion wxyz) of one sim_truth_t."""
    return {truth.body_names[i]: (tuple(truth.position_m[i]), tuple(truth.quaternion_wxyz[i]))
            for i in range(truth.n_bodies)}


def static_shapes(world: dict) -> list[Shape]:
    """Shapes that never move: the sand pit and the pads under the structure and the storage."""
    t = world["terrain"]
    shapes = [Shape("terrain", "box", "world", (0.0, 0.0, -0.01), IDENTITY, (t["size_m"], t["size_m"], 0.02),
                    COLOURS["terrain"])]
    for name, place in (("structure_pad", world["structure"]), ("storage_pad", world["storage"])):
        d = 2.0 * t["pad_radius_m"]
        shapes.append(Shape(name, "cylinder", "world", (place["x_m"], place["y_m"], 0.001), IDENTITY,
                            (d, d, 0.002), COLOURS["pad"]))
    return shapes


_WHEEL_AXIS = (math.cos(math.pi / 4), math.sin(math.pi / 4), 0.0, 0.0)   # cylinder z -> chassis y


def rover_shapes(world: dict, rover: str) -> list[Shape]:
    """A rover's chassis box and four wheels, in its chassis frame ("<rover>/chassis"), and its
    gripper in the gripper frame."""
    c = world[rover]
    frame = f"{rover}/chassis"
    shapes = [Shape(f"{rover}/chassis", "box", frame, (0.0, 0.0, 0.0), IDENTITY,
                    (c["chassis_length_m"], c["chassis_width_m"], c["chassis_height_m"]), COLOURS[rover])]
    d = 2.0 * c["wheel_radius_m"]
    for tag, sx, sy in (("fl", 1, 1), ("fr", 1, -1), ("rl", -1, 1), ("rr", -1, -1)):
        position = (sx * c["wheelbase_m"] / 2.0, sy * c["track_m"] / 2.0, -c["chassis_above_axle_m"])
        shapes.append(Shape(f"{rover}/wheel_{tag}", "cylinder", frame, position, _WHEEL_AXIS,
                            (d, d, 0.6 * d), COLOURS["wheel"]))
    shapes.append(Shape(f"{rover}/gripper", "box", f"{rover}/gripper", (0.0, 0.0, 0.0), IDENTITY,
                        (0.06, 0.08, 0.08), COLOURS["gripper"]))
    return shapes


def arm_segment(world: dict, rover: str, bodies: dict) -> tuple[np.ndarray, np.ndarray] | None:
    """The arm as a bar from the chassis's front top edge to the gripper, in the world frame."""
    if f"{rover}/chassis" not in bodies or f"{rover}/gripper" not in bodies:
        return None
    c = world[rover]
    position, q = bodies[f"{rover}/chassis"]
    base_local = (c["chassis_length_m"] / 2.0, c.get("gripper_offset_y_m", 0.0), c["chassis_height_m"] / 2.0)
    base = np.asarray(position) + rotate(q, base_local)
    return base, np.asarray(bodies[f"{rover}/gripper"][0])


def beam_shape(world: dict, body_name: str) -> Shape:
    b = world["beam"]
    role = beam_role(body_name)
    return Shape(body_name.split("/")[0], "box", body_name, (0.0, 0.0, 0.0), IDENTITY,
                 (b["width_m"], b["length_m"], b["height_m"]), COLOURS.get(f"beam/{role}", COLOURS["beam/free"]))


def shapes_in_world(shape: Shape, bodies: dict) -> tuple[np.ndarray, tuple] | None:
    """World position and quaternion of a shape, given the body poses of one truth sample."""
    if shape.frame == "world":
        return np.asarray(shape.position), shape.quaternion
    if shape.frame not in bodies:
        return None
    position, q = bodies[shape.frame]
    return np.asarray(position) + rotate(q, shape.position), quat_multiply(q, shape.quaternion)


def footprint(shape: Shape, bodies: dict) -> np.ndarray | None:
    """The shape's outline seen from above (4 corners, world x-y; a cylinder: its box)."""
    placed = shapes_in_world(shape, bodies)
    if placed is None:
        return None
    centre, q = placed
    hx, hy = shape.size[0] / 2.0, shape.size[1] / 2.0
    if shape.kind == "cylinder" and shape.quaternion != IDENTITY:   # a wheel: height along chassis y
        hx, hy = shape.size[0] / 2.0, shape.size[2] / 2.0
        q = bodies[shape.frame][1] if shape.frame in bodies else q
    corners = [(hx, hy, 0.0), (hx, -hy, 0.0), (-hx, -hy, 0.0), (-hx, hy, 0.0)]
    return np.array([(centre + rotate(q, corner))[:2] for corner in corners])
