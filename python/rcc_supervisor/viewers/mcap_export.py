"""`rcc log export RUN.lcmlog --out OUT.mcap`: a run for Foxglove.

Every LCM channel of the log becomes an MCAP topic of the same name with one message per LCM
event (JSON, with a JSON Schema generated from the LCM type; byte arrays as base64; NaN and
infinities as null; foreign channels as their raw bytes in base64). Derived topics use Foxglove's
well-known schemas (foxglove-sdk):
  /scene                 foxglove.SceneUpdate     terrain, pads and every beam; one per
                                                  SIM_TRUTH sample (the rovers are their URDFs)
  /<rover>/robot_description  std_msgs/msg/String the rover's URDF (robot_description.py), once,
                                                  for the layout's URDF layers
  /tf                    foxglove.FrameTransforms world -> each chassis and beam (SIM_TRUTH),
                                                  each arm's moving joints from SIM_TRUTH, and
                                                  every fixed joint of the URDFs (cameras,
                                                  wheels, wrist sensors, grasp points)
  /camera/<rover>/<cam>  foxglove.CompressedImage the annotated observation images (PNG), in
                                                  frame <rover>/camera_<cam>
  /camera/<rover>/<cam>/calibration  foxglove.CameraCalibration  that camera's intrinsics at the
                                                  image's size, one per image
  /supervisor/log        foxglove.Log             every decision of the supervisor, as text
and plottable JSON with named schemas (DERIVED_SCHEMAS): /<rover>/wrench (one message per F/T
sample: force, torque), /<rover>/velocity (per action tick: base, commanded, actual, PI terms),
/supervisor/state. Self-test channels (RCC_SELFTEST_*: one process's loop-back probe, named by
its PID; LCM_SELF_TEST, liblcm's own) are not exported.
Log time is simulated time (ns since the world started), so playback runs at simulated speed.
A Foxglove layout (OUT.layout.json) opens the run with the 3D scene, the cameras, the wrench and
velocity plots, the state transitions and the decision log.
"""

from __future__ import annotations

import base64
import math
from pathlib import Path

import foxglove
from foxglove.channels import (
    CameraCalibrationChannel, CompressedImageChannel, FrameTransformsChannel, LogChannel, SceneUpdateChannel,
)
from foxglove.messages import (
    CameraCalibration, Color, CompressedImage, CubePrimitive, CylinderPrimitive, FrameTransform, FrameTransforms, LinePrimitive,
    LinePrimitiveLineType, Log, LogLevel, Point3, Pose, Quaternion, SceneEntity, SceneUpdate, Timestamp, Vector3,
)

import rcc

from . import frames, robot_description, scene
from .foxglove_layout import layout_json
from .run_log import RunLog

LCM_JSON_TYPES = {"boolean": "boolean", "string": "string", "double": "number", "float": "number",
                  "int8_t": "integer", "int16_t": "integer", "int32_t": "integer", "int64_t": "integer"}


FOREIGN_SCHEMA = {"title": "lcm.raw", "type": "object",
                  "properties": {"lcm_base64": {"type": "string", "contentEncoding": "base64"}}}
SELF_TEST_PREFIXES = ("RCC_SELFTEST_", "LCM_SELF_TEST")   # our processes' loop-back probes; liblcm's own
_NUMBER = {"type": ["number", "null"]}
_XYZ = {"type": "object", "properties": {axis: _NUMBER for axis in "xyz"}}
DERIVED_SCHEMAS = {
    "wrench": {"title": "rcc.derived.wrench_sample", "type": "object", "properties": {
        "force_n": _XYZ, "torque_nm": _XYZ, "saturated": {"type": "boolean"}, "sample_index": {"type": "integer"}}},
    "velocity": {"title": "rcc.derived.velocity", "type": "object", "properties": {
        **{k: _NUMBER for k in ("base_mps", "commanded_mps", "actual_mps", "pi_error", "pi_integral",
                                 "pi_output_mps", "odometry_m")},
        "role": {"type": "integer"}, "mode": {"type": "integer"}, "tick": {"type": "integer"}}},
    "state": {"title": "rcc.derived.supervisor_state", "type": "object", "properties": {
        "mission_step": {"type": "string"}, "fsm_state": {"type": "string"}, "leader": {"type": "string"},
        "iteration": {"type": "integer"}, "alignment_phase": {"type": "integer"}, "outcome": {"type": "string"}}},
}


def derived_schema(topic: str) -> dict:
    """The named JSON Schema of a derived topic (/srr/wrench -> rcc.derived.wrench_sample)."""
    return DERIVED_SCHEMAS[topic.rsplit("/", 1)[1]]


def _field_schema(typename: str, dims: list | None) -> dict:
    if typename == "byte" and dims:
        inner: dict = {"type": "string", "contentEncoding": "base64"}
        dims = dims[:-1]
    elif typename in LCM_JSON_TYPES:
        inner = {"type": LCM_JSON_TYPES[typename]}
        if inner["type"] == "number":
            inner = {"type": ["number", "null"]}   # NaN and infinities travel as null
    else:  # a nested LCM type: kept generic
        inner = {"type": "object"}
    for _ in dims or []:
        inner = {"type": "array", "items": inner}
    return inner


def lcm_json_schema(lcm_type) -> dict:
    """A JSON Schema for a generated LCM type, from its field names, types and dimensions."""
    properties = {name: _field_schema(typename, dims)
                  for name, typename, dims in zip(lcm_type.__slots__, lcm_type.__typenames__, lcm_type.__dimensions__)}
    return {"title": f"rcc.{lcm_type.__name__}", "type": "object", "properties": properties}


def _jsonable(value):
    if isinstance(value, float):
        return value if math.isfinite(value) else None
    if isinstance(value, (bytes, bytearray)):
        return base64.b64encode(bytes(value)).decode("ascii")
    if isinstance(value, (list, tuple)):
        return [_jsonable(v) for v in value]
    if hasattr(value, "__slots__"):
        return lcm_to_dict(value)
    return value


def lcm_to_dict(message) -> dict:
    return {name: _jsonable(getattr(message, name)) for name in message.__slots__}


def _ts(utime: int) -> Timestamp:
    return Timestamp(sec=utime // 1_000_000, nsec=(utime % 1_000_000) * 1000)


def _pose(position, q) -> Pose:
    return Pose(position=Vector3(x=float(position[0]), y=float(position[1]), z=float(position[2])),
                orientation=Quaternion(x=float(q[1]), y=float(q[2]), z=float(q[3]), w=float(q[0])))


def _colour(rgba) -> Color:
    return Color(r=rgba[0], g=rgba[1], b=rgba[2], a=rgba[3])


def _primitive(shape: scene.Shape, placed):
    position, q = placed
    if shape.kind == "cylinder":
        return "cylinders", CylinderPrimitive(pose=_pose(position, q), size=Vector3(x=shape.size[0], y=shape.size[1], z=shape.size[2]),
                                              bottom_scale=1.0, top_scale=1.0, color=_colour(shape.colour))
    return "cubes", CubePrimitive(pose=_pose(position, q), size=Vector3(x=shape.size[0], y=shape.size[1], z=shape.size[2]),
                                  color=_colour(shape.colour))


def scene_update(world: dict, truth, static: list[scene.Shape], rovers: dict, arms: bool = True) -> SceneUpdate:
    """All entities of one SIM_TRUTH sample, placed in the world frame: `static`, the `rovers`'
    shapes, every beam, and each arm as a bar when `arms`."""
    bodies = scene.truth_bodies(truth)
    stamp = _ts(truth.utime)
    groups: dict[str, dict[str, list]] = {}
    shapes = list(static)
    for rover in scene.ROVERS:
        shapes += rovers[rover]
    shapes += [scene.beam_shape(world, name) for name in bodies if name.startswith("beam")]
    for shape in shapes:
        placed = scene.shapes_in_world(shape, bodies)
        if placed is None:
            continue
        entity = shape.entity.split("/")[0] if shape.entity.startswith(scene.ROVERS) else shape.entity
        kind, primitive = _primitive(shape, placed)
        groups.setdefault(entity, {}).setdefault(kind, []).append(primitive)
    for rover in scene.ROVERS if arms else ():
        segment = scene.arm_segment(world, rover, bodies)
        if segment is not None:
            line = LinePrimitive(type=LinePrimitiveLineType.LineStrip, pose=_pose((0, 0, 0), scene.IDENTITY),
                                 thickness=0.03, scale_invariant=False,
                                 points=[Point3(x=float(p[0]), y=float(p[1]), z=float(p[2])) for p in segment],
                                 color=_colour(scene.COLOURS["arm"]))
            groups.setdefault(rover, {}).setdefault("lines", []).append(line)
    entities = [SceneEntity(timestamp=stamp, frame_id="world", id=entity, frame_locked=False, **primitives)
                for entity, primitives in groups.items()]
    return SceneUpdate(entities=entities)


def truth_transforms(truth, config: dict, fixed: list[tuple] = ()) -> list[tuple]:
    """/tf's (parent, child, translation, wxyz) for one SIM_TRUTH sample: world -> every body but
    the grippers, each arm's joints down to its gripper (robot_description.arm_transforms), then
    the `fixed` ones."""
    bodies = scene.truth_bodies(truth)
    placed = [("world", name, position, q) for name, (position, q) in bodies.items() if not name.endswith("/gripper")]
    return placed + robot_description.arm_transforms(config, bodies) + list(fixed)


def frame_transforms(truth, config: dict, fixed: list[tuple] = ()) -> FrameTransforms:
    """truth_transforms as Foxglove's FrameTransforms, stamped with the sample's time."""
    stamp = _ts(truth.utime)
    transforms = [FrameTransform(timestamp=stamp, parent_frame_id=parent, child_frame_id=child,
                                 translation=Vector3(x=float(t[0]), y=float(t[1]), z=float(t[2])),
                                 rotation=Quaternion(x=float(q[1]), y=float(q[2]), z=float(q[3]), w=float(q[0])))
                  for parent, child, t, q in truth_transforms(truth, config, fixed)]
    return FrameTransforms(transforms=transforms)


def camera_calibration(config: dict, image) -> CameraCalibration:
    """The intrinsics of the camera that took `image` (an rcc.image_t), at its size (frames.py)."""
    model = frames.intrinsics(config, image.rover, image.width)
    return CameraCalibration(timestamp=_ts(image.utime), frame_id=f"{image.rover}/camera_{image.camera}",
                             width=model["width"], height=model["height"], distortion_model=model["distortion_model"],
                             D=model["D"], K=model["K"], R=model["R"], P=model["P"])


def _supervisor_text(s) -> str:
    text = f"[{s.mission_step}] {s.fsm_state}"
    if s.last_action:
        text += f": {s.last_action}"
    if s.message:
        text += f" ({s.message})"
    if s.outcome:
        text += f" -> {s.outcome}"
    return text


def wrench_sample(message: rcc.wrench_t, i: int) -> dict:
    """Sample i of a wrench_t as /<rover>/wrench's JSON (rcc.derived.wrench_sample)."""
    f, t = message.force_n[i], message.torque_nm[i]
    return {"force_n": {"x": f[0], "y": f[1], "z": f[2]}, "torque_nm": {"x": t[0], "y": t[1], "z": t[2]},
            "saturated": bool(message.saturated[i]), "sample_index": message.first_sample_index + i}


def velocity_payload(m: rcc.rover_status_t) -> dict:
    return {"base_mps": m.base_velocity_mps, "commanded_mps": m.commanded_velocity_mps,
            "actual_mps": m.actual_velocity_mps, "pi_error": m.pi_error, "pi_integral": m.pi_integral,
            "pi_output_mps": m.pi_output_mps, "odometry_m": m.odometry_m, "role": m.role, "mode": m.mode,
            "tick": m.tick}


def state_payload(m: rcc.supervisor_state_t) -> dict:
    return {"mission_step": m.mission_step, "fsm_state": m.fsm_state, "leader": m.leader, "iteration": m.iteration,
            "alignment_phase": m.alignment_phase, "outcome": m.outcome}


def decision_log(m: rcc.supervisor_state_t) -> Log:
    level = LogLevel.Warning if m.outcome not in ("", "success") else LogLevel.Info
    return Log(timestamp=_ts(m.utime), level=level, message=_supervisor_text(m), name="rcc-supervisor", file="", line=0)


def compressed_image(m: rcc.image_t) -> CompressedImage:
    return CompressedImage(timestamp=_ts(m.utime), frame_id=f"{m.rover}/camera_{m.camera}", data=bytes(m.data),
                           format="png")


def export_mcap(log: RunLog, out: Path) -> dict[str, int]:
    """Writes `out` (and its layout beside it); returns topic -> message count."""
    out = Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    context = foxglove.Context()
    writer = foxglove.open_mcap(str(out), allow_overwrite=True, context=context)
    counts: dict[str, int] = {}
    raw_channels: dict[str, foxglove.Channel] = {}
    json_channels: dict[str, foxglove.Channel] = {}
    scene_channel = SceneUpdateChannel("/scene", context=context)
    tf_channel = FrameTransformsChannel("/tf", context=context)
    log_channel = LogChannel("/supervisor/log", context=context)
    image_channels: dict[str, CompressedImageChannel] = {}
    calibration_channels: dict[str, CameraCalibrationChannel] = {}
    fixed = robot_description.fixed_transforms(log.config)
    world = log.world
    static = scene.static_shapes(world)
    no_rovers = {rover: [] for rover in scene.ROVERS}

    def count(topic: str, n: int = 1) -> None:
        counts[topic] = counts.get(topic, 0) + n

    def json_log(topic: str, payload: dict, log_time: int) -> None:
        if topic not in json_channels:
            json_channels[topic] = foxglove.Channel(topic, schema=derived_schema(topic), context=context)
        json_channels[topic].log(payload, log_time=log_time)
        count(topic)

    first_time = log.events[0].sim_utime * 1000 if log.events else 0
    for rover in scene.ROVERS:   # each URDF once, at the log's start
        topic = robot_description.TOPIC_FORMAT.format(rover=rover)
        described = foxglove.Channel(topic, schema=robot_description.STRING_SCHEMA, context=context)
        described.log({"data": robot_description.urdf(log.config, rover)}, log_time=first_time)
        count(topic)

    for event in log.events:
        if event.channel.startswith(SELF_TEST_PREFIXES):
            continue
        log_time = event.sim_utime * 1000
        message = event.message
        channel = raw_channels.get(event.channel)
        if channel is None:
            if message is not None:
                channel = foxglove.Channel(event.channel, schema=lcm_json_schema(type(message)), context=context)
            else:
                channel = foxglove.Channel(event.channel, schema=FOREIGN_SCHEMA, context=context,
                                           metadata={"note": "not an RCC message: the raw LCM bytes"})
            raw_channels[event.channel] = channel
        channel.log(lcm_to_dict(message) if message is not None else
                    {"lcm_base64": base64.b64encode(event.data).decode("ascii")}, log_time=log_time)
        count(event.channel)
        if isinstance(message, rcc.sim_truth_t):
            scene_channel.log(scene_update(world, message, static, no_rovers, arms=False), log_time=log_time)
            tf_channel.log(frame_transforms(message, log.config, fixed), log_time=log_time)
            count("/scene")
            count("/tf")
        elif isinstance(message, rcc.image_t):
            topic = f"/camera/{message.rover}/{message.camera}"
            if topic not in image_channels:
                image_channels[topic] = CompressedImageChannel(topic, context=context)
            image_channels[topic].log(compressed_image(message), log_time=log_time)
            count(topic)
            if topic not in calibration_channels:
                calibration_channels[topic] = CameraCalibrationChannel(f"{topic}/calibration", context=context)
            calibration_channels[topic].log(camera_calibration(log.config, message), log_time=log_time)
            count(f"{topic}/calibration")
        elif isinstance(message, rcc.wrench_t):
            for i in range(message.n_samples):
                json_log(f"/{message.rover}/wrench", wrench_sample(message, i), message.sample_utime[i] * 1000)
        elif isinstance(message, rcc.rover_status_t):
            json_log(f"/{message.rover}/velocity", velocity_payload(message), log_time)
        elif isinstance(message, rcc.supervisor_state_t):
            json_log("/supervisor/state", state_payload(message), log_time)
            log_channel.log(decision_log(message), log_time=log_time)
            count("/supervisor/log")
    writer.write_metadata("rcc", {"source_log": str(log.path), "configuration": log.config_source,
                                  "time": "log time is simulated time, ns since the world started"})
    writer.close()
    layout_path = out.with_suffix(".layout.json")
    layout_path.write_text(layout_json(sorted(image_channels), urdf_topics=[
        robot_description.TOPIC_FORMAT.format(rover=rover) for rover in scene.ROVERS]))
    return counts
