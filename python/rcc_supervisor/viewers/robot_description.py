"""Each rover's robot description (URDF), from the nominal geometry the software believes, and the
/tf transforms of its moving joints from SIM_TRUTH, for the viewers (MCAP, Rerun, live Foxglove).

Links (names are the /tf frames the viewers publish, so a URDF layer finds them):
  <rover>/chassis        root: the chassis box ([world.<rover>] length, width, height)
  <rover>/wheel_<fl|fr|rl|rr>  fixed at (±wheelbase/2, ±track/2, -chassis_above_axle_m): the log
                         carries neither the wheels' spin nor their steering
  <rover>/camera_mount   fixed: the stereo rig at [cameras.<rover>] mount_* (x, y, z, roll,
                         pitch, yaw), a bar one baseline wide
  <rover>/camera_left, <rover>/camera_right  fixed on the chassis at C · chassis_from_camera, the
                         OpenCV optical frames of frames.py (the same numbers /tf carries)
  <rover>/arm_slide      prismatic along the chassis x (the extension servo), from the wrist's
                         nominal place in the carry pose (ARM_ORIGIN: arm_reach_m less the
                         sensor's world.wrist.sensor_to_grasp_m ahead, gripper_offset_y_m left,
                         carry_height_m above the sand less the chassis' nominal height)
  <rover>/arm_extension  revolute about z (the wrist's twist spring, T_Z): the 0.4 m link behind
                         the wrist
  <rover>/gripper        prismatic along z (the lift servo): the wrist body, SIM_TRUTH's gripper
                         pose (the sensor origin, cpp/sim/src/arm.cc)
  <rover>/wrist_ft       fixed at the gripper's origin: the frame of wrench_t
  <rover>/grasp_point    fixed sensor_to_grasp_m ahead of the wrist: where the beam is held
model() is the one table: urdf() writes it as XML, fixed_transforms() gives its fixed joints as
/tf transforms, and arm_transforms(bodies) the three moving joints' transforms from SIM_TRUTH,
exact: the chassis-to-gripper pose split as slide x, twist yaw, then lift with what the joints
cannot express (solver residuals) in the last one. So a viewer's tree is one tree per rover,
world -> <rover>/chassis -> every link, and the URDF's links are its frames. Units: m, rad;
quaternions w, x, y, z.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
import xml.etree.ElementTree as ET

import numpy as np

from . import frames, scene

ROVERS = scene.ROVERS
WHEELS = {"fl": (1, 1), "fr": (1, -1), "rl": (-1, 1), "rr": (-1, -1)}
ARM_LINK_LENGTH_M = 0.4          # cpp/sim/src/world_impl.h kArmLinkLengthM
ARM_LINK_SECTION_M = 0.08        # its square section (cpp/sim/src/arm.cc)
WRIST_SIZE_M = 0.15              # kWristSizeM: the wrist (gripper + sensor) cube
TOPIC_FORMAT = "/{rover}/robot_description"   # the MCAP and live topic of each rover's URDF
STRING_SCHEMA = {"title": "std_msgs/msg/String", "type": "object", "properties": {"data": {"type": "string"}}}


def arm_origin_m(config: dict, rover: str) -> tuple[float, float, float]:
    """The wrist's (sensor origin's) nominal place in the chassis frame in the carry pose."""
    c = config["world"][rover]
    behind_m = float(config["world"]["wrist"]["sensor_to_grasp_m"])
    chassis_height_m = c["wheel_radius_m"] + c["chassis_above_axle_m"]
    return (c["arm_reach_m"] - behind_m, c.get("gripper_offset_y_m", 0.0), c["carry_height_m"] - chassis_height_m)


def _rpy(r: np.ndarray) -> tuple[float, float, float]:
    """URDF's roll, pitch, yaw (fixed axes x, y, z) of a rotation matrix."""
    pitch = math.asin(max(-1.0, min(1.0, -r[2, 0])))
    return math.atan2(r[2, 1], r[2, 2]), pitch, math.atan2(r[1, 0], r[0, 0])


def _rotation_rpy(roll: float, pitch: float, yaw: float) -> np.ndarray:
    """R = Rz(yaw) Ry(pitch) Rx(roll), URDF's convention."""
    cr, sr, cp, sp, cy, sy = math.cos(roll), math.sin(roll), math.cos(pitch), math.sin(pitch), math.cos(yaw), math.sin(yaw)
    return np.array([[cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
                     [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
                     [-sp, cp * sr, cp * cr]])


def _rotation(q) -> np.ndarray:
    w, x, y, z = q
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
                     [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
                     [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]])


def _fmt(values) -> str:
    return " ".join(f"{float(v):.12g}" for v in values)


@dataclass(frozen=True)
class Link:
    name: str
    geometry: tuple | None = None          # ("box", x, y, z) or ("cylinder", radius, length), m
    colour: tuple = (1.0, 1.0, 1.0, 1.0)
    xyz: tuple = (0.0, 0.0, 0.0)           # the visual's origin in the link frame
    rpy: tuple = (0.0, 0.0, 0.0)


@dataclass(frozen=True)
class Joint:
    name: str
    kind: str                              # "fixed", "prismatic" or "revolute"
    parent: str
    child: str
    xyz: tuple = (0.0, 0.0, 0.0)           # the child's origin in the parent frame at joint value 0
    wxyz: tuple = scene.IDENTITY
    axis: tuple | None = None
    limits: tuple | None = None            # lower, upper (m or rad), effort, velocity


def model(config: dict, rover: str) -> tuple[list[Link], list[Joint]]:
    """The rover's links and joints (the module's table) from a configuration dict."""
    c, camera = config["world"][rover], config["cameras"][rover]
    p = rover + "/"
    links = [Link(p + "chassis", ("box", c["chassis_length_m"], c["chassis_width_m"], c["chassis_height_m"]),
                  scene.COLOURS[rover])]
    joints = []
    radius_m = c["wheel_radius_m"]
    for tag, (sx, sy) in WHEELS.items():
        # the cylinder's axis (its z) along the chassis y: rolled a quarter turn
        links.append(Link(f"{p}wheel_{tag}", ("cylinder", radius_m, 1.2 * radius_m), scene.COLOURS["wheel"],
                          rpy=(math.pi / 2, 0.0, 0.0)))
        joints.append(Joint(f"{p}wheel_{tag}_mount", "fixed", p + "chassis", f"{p}wheel_{tag}",
                            xyz=(sx * c["wheelbase_m"] / 2.0, sy * c["track_m"] / 2.0, -c["chassis_above_axle_m"])))
    links.append(Link(p + "camera_mount", ("box", 0.04, camera["baseline_m"] + 0.06, 0.04), scene.COLOURS["arm"]))
    mount = _rotation_rpy(camera["mount_roll_rad"], camera["mount_pitch_rad"], camera["mount_yaw_rad"])
    joints.append(Joint(p + "camera_mount_fixed", "fixed", p + "chassis", p + "camera_mount",
                        xyz=(camera["mount_x_m"], camera["mount_y_m"], camera["mount_z_m"]),
                        wxyz=frames.quaternion_wxyz(mount)))
    for parent, child, t, q in frames.camera_transforms(config):
        if child.startswith(p):
            links.append(Link(child))
            joints.append(Joint(child + "_fixed", "fixed", parent, child, xyz=t, wxyz=q))
    x0, y0, z0 = arm_origin_m(config, rover)
    links += [Link(p + "arm_slide"),
              Link(p + "arm_extension", ("box", ARM_LINK_LENGTH_M, ARM_LINK_SECTION_M, ARM_LINK_SECTION_M),
                   scene.COLOURS["arm"], xyz=(-ARM_LINK_LENGTH_M / 2.0, 0.0, 0.0)),
              Link(p + "gripper", ("box", WRIST_SIZE_M, WRIST_SIZE_M, WRIST_SIZE_M), scene.COLOURS["gripper"]),
              Link(p + "wrist_ft"), Link(p + "grasp_point")]
    joints += [
        Joint(p + "arm_extend", "prismatic", p + "chassis", p + "arm_slide", xyz=(x0, y0, z0), axis=(1, 0, 0),
              limits=(c["extend_min_m"], c["extend_max_m"], 200.0, c["arm_speed_mps"])),
        Joint(p + "wrist_twist", "revolute", p + "arm_slide", p + "arm_extension", axis=(0, 0, 1),
              limits=(-0.5, 0.5, 50.0, 1.0)),
        Joint(p + "arm_lift", "prismatic", p + "arm_extension", p + "gripper", axis=(0, 0, 1),
              limits=(c["lift_min_m"], c["lift_max_m"], 200.0, c["arm_speed_mps"])),
        Joint(p + "wrist_ft_fixed", "fixed", p + "gripper", p + "wrist_ft"),
        Joint(p + "grasp_point_fixed", "fixed", p + "gripper", p + "grasp_point",
              xyz=(float(config["world"]["wrist"]["sensor_to_grasp_m"]), 0.0, 0.0)),
    ]
    return links, joints


def urdf(config: dict, rover: str) -> str:
    """The rover's URDF (an XML string) from a configuration dict (settings.values)."""
    links, joints = model(config, rover)
    robot = ET.Element("robot", name=rover)
    for link in links:
        element = ET.SubElement(robot, "link", name=link.name)
        if link.geometry is None:
            continue
        visual = ET.SubElement(element, "visual")
        ET.SubElement(visual, "origin", xyz=_fmt(link.xyz), rpy=_fmt(link.rpy))
        shape = ET.SubElement(visual, "geometry")
        kind, *size = link.geometry
        if kind == "box":
            ET.SubElement(shape, "box", size=_fmt(size))
        else:
            ET.SubElement(shape, "cylinder", radius=_fmt(size[:1]), length=_fmt(size[1:]))
        material = ET.SubElement(visual, "material", name=f"{link.name}/colour")
        ET.SubElement(material, "color", rgba=_fmt(link.colour))
    for joint in joints:
        element = ET.SubElement(robot, "joint", name=joint.name, type=joint.kind)
        ET.SubElement(element, "parent", link=joint.parent)
        ET.SubElement(element, "child", link=joint.child)
        ET.SubElement(element, "origin", xyz=_fmt(joint.xyz), rpy=_fmt(_rpy(_rotation(joint.wxyz))))
        if joint.axis is not None:
            ET.SubElement(element, "axis", xyz=_fmt(joint.axis))
        if joint.limits is not None:
            lower, upper, effort, velocity = joint.limits
            ET.SubElement(element, "limit", lower=_fmt([lower]), upper=_fmt([upper]), effort=_fmt([effort]),
                          velocity=_fmt([velocity]))
    ET.indent(robot)
    return '<?xml version="1.0"?>\n' + ET.tostring(robot, encoding="unicode") + "\n"


def fixed_transforms(config: dict) -> list[tuple[str, str, tuple, tuple]]:
    """Every fixed joint of both rovers' URDFs as a /tf transform (parent, child, translation,
    wxyz): wheels, camera mount, cameras (frames.camera_transforms), wrist sensor, grasp point."""
    return [(j.parent, j.child, j.xyz, j.wxyz) for rover in ROVERS for j in model(config, rover)[1]
            if j.kind == "fixed"]


def arm_transforms(config: dict, bodies: dict) -> list[tuple[str, str, tuple, tuple]]:
    """The moving joints' transforms (parent, child, translation, wxyz) of every rover whose chassis
    and gripper are in `bodies` (scene.truth_bodies of one SIM_TRUTH sample): chassis -> arm_slide
    -> arm_extension -> gripper, composing to SIM_TRUTH's chassis-to-gripper pose."""
    transforms = []
    for rover in ROVERS:
        chassis, gripper = bodies.get(f"{rover}/chassis"), bodies.get(f"{rover}/gripper")
        if chassis is None or gripper is None:
            continue
        r_c = _rotation(chassis[1])
        relative = r_c.T @ (np.asarray(gripper[0], dtype=float) - np.asarray(chassis[0], dtype=float))
        r_cg = r_c.T @ _rotation(gripper[1])
        x0, y0, z0 = arm_origin_m(config, rover)
        yaw = math.atan2(r_cg[1, 0], r_cg[0, 0])
        r_yaw = _rotation((math.cos(yaw / 2), 0.0, 0.0, math.sin(yaw / 2)))
        rest = r_yaw.T @ (relative - np.array([relative[0], y0, z0]))
        p = rover + "/"
        transforms += [
            (p + "chassis", p + "arm_slide", (float(relative[0]), y0, z0), scene.IDENTITY),
            (p + "arm_slide", p + "arm_extension", (0.0, 0.0, 0.0), (math.cos(yaw / 2), 0.0, 0.0, math.sin(yaw / 2))),
            (p + "arm_extension", p + "gripper", tuple(float(v) for v in rest), frames.quaternion_wxyz(r_yaw.T @ r_cg)),
        ]
    return transforms
