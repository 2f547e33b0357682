"""Each rover's URDF (viewers/robot_description.py): parsed back with yourdfpy, its geometry is the
configuration's nominal geometry, its frames are the ones /tf carries with the same parents, its
moving joints' /tf transforms rebuild SIM_TRUTH's gripper pose, and the MCAP export holds both
URDFs where its layout's URDF layers look for them."""

from __future__ import annotations

import io
import json
import math

import numpy as np
import pytest
import yourdfpy
from mcap.reader import make_reader
from mcap_protobuf.decoder import DecoderFactory

import rcc
from rcc_supervisor.settings import load_settings
from rcc_supervisor.viewers import frames, mcap_export, robot_description
from rcc_supervisor.viewers.run_log import RunLog
from small_log import write_small_log

ROVERS = ("srr", "srr2k")


def parse(text: str) -> yourdfpy.URDF:
    return yourdfpy.URDF.load(io.StringIO(text), build_scene_graph=True, load_meshes=False)


def matrix(t, q) -> np.ndarray:
    m = np.eye(4)
    m[:3, :3] = robot_description._rotation(q)
    m[:3, 3] = t
    return m


@pytest.fixture(scope="module")
def config() -> dict:
    return load_settings([], []).values


@pytest.mark.parametrize("rover", ROVERS)
def test_the_urdf_parses_with_the_configured_chassis_wheels_and_cameras(config, rover):
    model = parse(robot_description.urdf(config, rover))
    c = config["world"][rover]
    assert model.base_link == f"{rover}/chassis"
    box = model.link_map[f"{rover}/chassis"].visuals[0].geometry.box
    assert list(box.size) == pytest.approx([c["chassis_length_m"], c["chassis_width_m"], c["chassis_height_m"]])
    for tag, sx, sy in (("fl", 1, 1), ("fr", 1, -1), ("rl", -1, 1), ("rr", -1, -1)):
        wheel = model.get_transform(f"{rover}/wheel_{tag}", f"{rover}/chassis")
        assert wheel[:3, 3] == pytest.approx([sx * c["wheelbase_m"] / 2, sy * c["track_m"] / 2, -c["chassis_above_axle_m"]])
        visual = model.link_map[f"{rover}/wheel_{tag}"].visuals[0]
        assert visual.geometry.cylinder.radius == pytest.approx(c["wheel_radius_m"])
        assert (visual.origin[:3, :3] @ [0, 0, 1]) == pytest.approx([0, -1, 0], abs=1e-9)   # rolls about y
    # The cameras: exactly where frames.py (and so /tf) puts them, C . chassis_from_camera.
    for parent, child, t, q in frames.camera_transforms(config):
        if child.startswith(rover + "/"):
            assert model.get_transform(child, parent) == pytest.approx(matrix(t, q), abs=1e-8), child
    mount = model.get_transform(f"{rover}/camera_mount", f"{rover}/chassis")
    cam = config["cameras"][rover]
    assert mount[:3, 3] == pytest.approx([cam["mount_x_m"], cam["mount_y_m"], cam["mount_z_m"]])
    assert math.atan2(-mount[2, 0], mount[0, 0]) == pytest.approx(cam["mount_pitch_rad"])   # looks down


@pytest.mark.parametrize("rover", ROVERS)
def test_at_zero_joints_the_grasp_point_is_the_carry_pose_and_the_joints_are_the_servos(config, rover):
    model = parse(robot_description.urdf(config, rover))
    c, wrist = config["world"][rover], config["world"]["wrist"]
    # With the chassis at its nominal height above the sand, the grasp point in the carry pose is
    # arm_reach_m ahead, gripper_offset_y_m left and carry_height_m above the sand.
    chassis_height_m = c["wheel_radius_m"] + c["chassis_above_axle_m"]
    grasp = model.get_transform(f"{rover}/grasp_point", f"{rover}/chassis")[:3, 3]
    assert grasp == pytest.approx([c["arm_reach_m"], c["gripper_offset_y_m"], c["carry_height_m"] - chassis_height_m])
    sensor = model.get_transform(f"{rover}/wrist_ft", f"{rover}/gripper")[:3, 3]
    assert sensor == pytest.approx([0, 0, 0])
    assert (grasp - model.get_transform(f"{rover}/wrist_ft", f"{rover}/chassis")[:3, 3])[0] == pytest.approx(
        wrist["sensor_to_grasp_m"])
    joints = model.joint_map
    extend, lift, twist = (joints[f"{rover}/{n}"] for n in ("arm_extend", "arm_lift", "wrist_twist"))
    assert (extend.type, list(extend.axis), extend.limit.lower, extend.limit.upper) == (
        "prismatic", [1, 0, 0], c["extend_min_m"], c["extend_max_m"])
    assert (lift.type, list(lift.axis), lift.limit.lower, lift.limit.upper) == (
        "prismatic", [0, 0, 1], c["lift_min_m"], c["lift_max_m"])
    assert (twist.type, list(twist.axis)) == ("revolute", [0, 0, 1])
    # Moving the lift servo by 0.1 m raises the gripper by 0.1 m.
    model.update_cfg({f"{rover}/arm_lift": 0.1})
    raised = model.get_transform(f"{rover}/grasp_point", f"{rover}/chassis")[:3, 3]
    assert raised - grasp == pytest.approx([0, 0, 0.1])


def truth_sample() -> rcc.sim_truth_t:
    """Both rovers yawed, pitched and rolled a little, each gripper extended, lifted and twisted."""
    m = rcc.sim_truth_t()
    m.utime = 12_000_000

    def q_of(roll, pitch, yaw):
        return frames.quaternion_wxyz(robot_description._rotation_rpy(roll, pitch, yaw))

    bodies = [("srr/chassis", (1.0, 0.6, 0.13), q_of(0.01, -0.02, 0.3)),
              ("srr/gripper", (1.42, 0.75, 0.41), q_of(0.012, -0.018, 0.34)),
              ("srr2k/chassis", (1.1, -0.7, 0.16), q_of(0.0, 0.03, 0.31)),
              ("srr2k/gripper", (1.6, -0.45, 0.40), q_of(0.0, 0.03, 0.27)),
              ("beam0/carried", (1.5, 0.0, 0.4), q_of(0, 0, 0.3))]
    m.n_bodies = len(bodies)
    m.body_names = [b[0] for b in bodies]
    m.position_m = [list(b[1]) for b in bodies]
    m.quaternion_wxyz = [list(b[2]) for b in bodies]
    return m


def test_tf_carries_every_urdf_frame_with_the_urdfs_parent_and_rebuilds_the_truth_gripper(config):
    truth = truth_sample()
    tf = mcap_export.truth_transforms(truth, config, robot_description.fixed_transforms(config))
    placed = {child: (parent, t, q) for parent, child, t, q in tf}
    assert len(placed) == len(tf), "a frame with two parents"
    for rover in ROVERS:
        model = parse(robot_description.urdf(config, rover))
        assert placed[model.base_link][0] == "world"
        for joint in model.joint_map.values():   # every URDF joint is in /tf, under the same parent
            assert placed[joint.child][0] == joint.parent, joint.name
        assert {c for c, (p, *_r) in placed.items() if p != "world" and c.startswith(rover + "/")} == (
            {j.child for j in model.joint_map.values()})

        def in_world(frame):
            parent, t, q = placed[frame]
            return matrix(t, q) if parent == "world" else in_world(parent) @ matrix(t, q)

        index = list(truth.body_names).index(f"{rover}/gripper")
        truth_pose = matrix(truth.position_m[index], truth.quaternion_wxyz[index])
        assert in_world(f"{rover}/gripper") == pytest.approx(truth_pose, abs=1e-9)
        # The joints say what the servos did: the slide along the chassis x, the twist about z.
        chassis = in_world(f"{rover}/chassis")
        relative = np.linalg.inv(chassis) @ truth_pose
        assert placed[f"{rover}/arm_slide"][1][0] == pytest.approx(relative[0, 3])
        w, _x, _y, z = placed[f"{rover}/arm_extension"][2]
        assert 2 * math.atan2(z, w) == pytest.approx(math.atan2(relative[1, 0], relative[0, 0]))
    # Images' frames still reach the world.
    assert placed["srr2k/camera_right"][0] == "srr2k/chassis"


def test_the_mcap_holds_each_rovers_urdf_and_the_layout_loads_it_from_there(config, tmp_path):
    log = RunLog.load(write_small_log(tmp_path / "small.lcmlog"))
    out = tmp_path / "run.mcap"
    counts = mcap_export.export_mcap(log, out)
    described, schemas, parents = {}, {}, {}
    with open(out, "rb") as f:
        for schema, channel, message in make_reader(f).iter_messages(
                topics=["/srr/robot_description", "/srr2k/robot_description"]):
            schemas[channel.topic] = schema.name
            described[channel.topic] = json.loads(message.data)["data"]
    with open(out, "rb") as f:
        for _s, _c, _m, tf in make_reader(f, decoder_factories=[DecoderFactory()]).iter_decoded_messages(topics=["/tf"]):
            parents.update({t.child_frame_id: t.parent_frame_id for t in tf.transforms})
    for rover in ROVERS:
        topic = f"/{rover}/robot_description"
        assert counts[topic] == 1 and schemas[topic] == "std_msgs/msg/String"
        assert described[topic] == robot_description.urdf(log.config, rover)
        model = parse(described[topic])
        assert model.base_link == f"{rover}/chassis" and parents[model.base_link] == "world"
        assert {j.child: j.parent for j in model.joint_map.values()}.items() <= parents.items()   # /tf's frames
    layout = json.loads((tmp_path / "run.layout.json").read_text())
    layers = [layer for panel in _panels(layout) for layer in (panel.get("layers") or {}).values()]
    urdf_layers = {layer["topic"]: layer for layer in layers if layer.get("layerId") == "foxglove.Urdf"}
    assert set(urdf_layers) == {"/srr/robot_description", "/srr2k/robot_description"}
    assert all(layer["sourceType"] == "topic" and layer["controlMode"] == "transforms" for layer in urdf_layers.values())


def _panels(node):
    """Every panel config in a layout's JSON (any nesting)."""
    if isinstance(node, dict):
        if "layers" in node or "topics" in node:
            yield node
        for value in node.values():
            yield from _panels(value)
    elif isinstance(node, list):
        for value in node:
            yield from _panels(value)
