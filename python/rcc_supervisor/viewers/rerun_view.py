"""`rcc view RUN`: a run as a Rerun recording (rerun-sdk), written to RUN/rcc.rrd.

Timeline `sim_time` (simulated seconds). Entities:
  world/terrain, world/structure_pad, world/storage_pad   static boxes and discs
  world/<rover>/chassis, world/<rover>/gripper             Transform3D per SIM_TRUTH sample
  world/<rover>/robot                                      the rover's URDF (robot_description.py,
                                                           Rerun's URDF loader): its links' boxes
                                                           and cylinders in the named frames of its
                                                           links (<rover>/chassis ...)
  frames/<frame>                                           the named frames' transforms: the URDF's
                                                           root on world/<rover>/chassis, its fixed
                                                           joints (static) and its arm joints per
                                                           SIM_TRUTH sample (the MCAP's /tf)
  world/beams/beam<i>                                      every beam's pose and box
  camera/<rover>/<left|right>                              the annotated observation images (PNG)
                                                           in the image plane of a Pinhole (the
                                                           camera's intrinsics at the image's size,
                                                           frames.py) under frame <rover>/camera_<side>,
                                                           so they sit in the 3D view
  observation/<rover>/fiducials                            triangulated fiducial centres (rover frame)
  plots/<rover>/torque_z_nm, force_y_n                     every F/T sample
  plots/<rover>/commanded_mps, actual_mps                  per action tick
  supervisor/log                                           every decision, as a text log
Large series go through send_columns (one call per series), so a 10-minute mission writes in
seconds. The viewer is spawned only on request and only where one can open (a display);
serve_web serves the recording to a browser instead (`rcc view RUN --web`).
"""

from __future__ import annotations

import os
import shutil
import tempfile
from pathlib import Path

import numpy as np
import rerun as rr

import rcc

from . import frames, robot_description, scene
from .run_log import RunLog

TIMELINE = "sim_time"


def _rgba(c) -> list[int]:
    return [int(round(255 * v)) for v in c]


def _log_shape(rec: rr.RecordingStream, path: str, shape: scene.Shape, static: bool = True) -> None:
    """A shape in its own entity: placed by `path`'s transform (body frames) or in the world."""
    q = shape.quaternion
    rotation = rr.Quaternion(xyzw=[q[1], q[2], q[3], q[0]])
    if shape.kind == "cylinder":
        rec.log(path, rr.Cylinders3D(lengths=[shape.size[2]], radii=[shape.size[0] / 2.0], centers=[shape.position],
                                     quaternions=[rotation], colors=[_rgba(shape.colour)], fill_mode="solid"),
                static=static)
    else:
        rec.log(path, rr.Boxes3D(half_sizes=[[s / 2.0 for s in shape.size]], centers=[shape.position],
                                 quaternions=[rotation], colors=[_rgba(shape.colour)], fill_mode="solid"),
                static=static)


def _body_entity(name: str) -> str:
    """SIM_TRUTH body -> entity path: "srr/chassis" -> world/srr/chassis, "beam4/storage" -> world/beams/beam4."""
    if name.startswith("beam"):
        return f"world/beams/{name.split('/')[0]}"
    return f"world/{name}"


def _xyzw(q) -> list[float]:
    return [q[1], q[2], q[3], q[0]]


def log_robots(rec: rr.RecordingStream, config: dict) -> None:
    """Each rover's URDF through Rerun's URDF loader (links' geometry in their named frames), its
    root frame on the chassis entity SIM_TRUTH places, and its fixed joints as static transforms
    (the same numbers as the MCAP's /tf; the loader's own joint transforms are left out so that
    the arm's joints come from SIM_TRUTH alone)."""
    with tempfile.TemporaryDirectory(prefix="rcc-urdf-") as folder:
        for rover in scene.ROVERS:
            path = Path(folder) / f"{rover}.urdf"
            path.write_text(robot_description.urdf(config, rover))
            tree = rr.urdf.UrdfTree.from_file_path(path, entity_path_prefix=f"world/{rover}/robot")
            rec.send_chunks(tree.stream(include_joint_transforms=False))
            rec.log(f"frames/{rover}/chassis", rr.Transform3D(parent_frame=f"tf#/world/{rover}/chassis",
                                                              child_frame=f"{rover}/chassis"), static=True)
    for parent, child, t, q in robot_description.fixed_transforms(config):
        rec.log(f"frames/{child}", rr.Transform3D(translation=t, quaternion=_xyzw(q), parent_frame=parent,
                                                  child_frame=child), static=True)


def camera_pinhole(config: dict, image: rcc.image_t) -> rr.Pinhole:
    """The pinhole of the camera that took `image`, at its size, from frame <rover>/camera_<side>
    (OpenCV's optical frame: x right, y down, z forward) to its image plane."""
    model = frames.intrinsics(config, image.rover, image.width)
    frame = f"{image.rover}/camera_{image.camera}"
    return rr.Pinhole(image_from_camera=np.reshape(model["K"], (3, 3)), resolution=[model["width"], model["height"]],
                      camera_xyz=rr.ViewCoordinates.RDF, parent_frame=frame, child_frame=f"{frame}/image",
                      image_plane_distance=0.4)


def write_recording(log: RunLog, out: Path, application_id: str = "rcc") -> Path:
    out = Path(out)
    rec = rr.RecordingStream(application_id, recording_id=str(log.path.resolve()))
    rec.save(str(out))
    rec.log("world", rr.ViewCoordinates.RIGHT_HAND_Z_UP, static=True)
    world = log.world
    for shape in scene.static_shapes(world):
        _log_shape(rec, f"world/{shape.entity}", shape)
    log_robots(rec, log.config)

    # Body poses: one column per body; the arms' joints: one column per named frame.
    poses: dict[str, tuple[list, list, list]] = {}
    joints: dict[tuple[str, str], tuple[list, list, list]] = {}
    beams_drawn: set[str] = set()
    for event in log.of_type(rcc.sim_truth_t):
        truth = event.message
        t = truth.utime * 1e-6
        bodies = scene.truth_bodies(truth)
        for name, (position, q) in bodies.items():
            entity = _body_entity(name)
            times, translations, quaternions = poses.setdefault(entity, ([], [], []))
            times.append(t)
            translations.append(position)
            quaternions.append([q[1], q[2], q[3], q[0]])
            if name.startswith("beam") and entity not in beams_drawn:
                beams_drawn.add(entity)
                _log_shape(rec, f"{entity}/shape", scene.beam_shape(world, name))
        for parent, child, translation, q in robot_description.arm_transforms(log.config, bodies):
            times, translations, quaternions = joints.setdefault((parent, child), ([], [], []))
            times.append(t)
            translations.append(translation)
            quaternions.append(_xyzw(q))
    for entity, (times, translations, quaternions) in poses.items():
        rec.send_columns(entity, indexes=[rr.TimeColumn(TIMELINE, duration=times)],
                         columns=rr.Transform3D.columns(translation=translations, quaternion=quaternions))
    for (parent, child), (times, translations, quaternions) in joints.items():
        rec.send_columns(f"frames/{child}", indexes=[rr.TimeColumn(TIMELINE, duration=times)],
                         columns=rr.Transform3D.columns(translation=translations, quaternion=quaternions,
                                                        parent_frame=[parent] * len(times),
                                                        child_frame=[child] * len(times)))

    # Time series.
    series: dict[str, tuple[list, list]] = {}

    def add(path: str, t: float, value: float) -> None:
        times, values = series.setdefault(path, ([], []))
        times.append(t)
        values.append(value)

    placed_cameras: set[str] = set()
    for event in log.events:
        m = event.message
        if isinstance(m, rcc.wrench_t):
            for i in range(m.n_samples):
                t = m.sample_utime[i] * 1e-6
                add(f"plots/{m.rover}/torque_z_nm", t, m.torque_nm[i][2])
                add(f"plots/{m.rover}/force_y_n", t, m.force_n[i][1])
        elif isinstance(m, rcc.rover_status_t):
            t = m.utime * 1e-6
            add(f"plots/{m.rover}/commanded_mps", t, m.commanded_velocity_mps)
            add(f"plots/{m.rover}/actual_mps", t, m.actual_velocity_mps)
        elif isinstance(m, rcc.image_t):
            entity = f"camera/{m.rover}/{m.camera}"
            if entity not in placed_cameras:   # each camera's pinhole once: the images keep their size
                placed_cameras.add(entity)
                rec.log(entity, camera_pinhole(log.config, m), rr.CoordinateFrame(f"{m.rover}/camera_{m.camera}/image"),
                        static=True)
            rec.set_time(TIMELINE, duration=m.utime * 1e-6)
            rec.log(entity, rr.EncodedImage(contents=bytes(m.data), media_type="image/png"))
        elif isinstance(m, rcc.fiducial_observation_t) and m.valid and m.n_points > 0:
            rec.set_time(TIMELINE, duration=m.utime * 1e-6)
            rec.log(f"observation/{m.rover}/fiducials", rr.Points3D(m.points_m, radii=[0.012],
                                                                     colors=[_rgba(scene.COLOURS[m.rover])]))
        elif isinstance(m, rcc.supervisor_state_t):
            rec.set_time(TIMELINE, duration=event.sim_utime * 1e-6)
            text = f"[{m.mission_step}] {m.fsm_state}" + (f": {m.last_action}" if m.last_action else "")
            text += f" ({m.message})" if m.message else ""
            text += f" -> {m.outcome}" if m.outcome else ""
            level = rr.TextLogLevel.WARN if m.outcome not in ("", "success") else rr.TextLogLevel.INFO
            rec.log("supervisor/log", rr.TextLog(text, level=level))
    for path, (times, values) in series.items():
        rec.send_columns(path, indexes=[rr.TimeColumn(TIMELINE, duration=times)],
                         columns=rr.Scalars.columns(scalars=values))
    rec.flush()
    rec.disconnect()
    return out


def rerun_binary() -> str:
    """The real `rerun` binary of the rerun-sdk wheel (rerun_cli/rerun), not the venv's Python shim
    in front of it: a signal to the shim would not reach the viewer it starts (an orphan)."""
    import rerun_cli

    binary = Path(rerun_cli.__file__).resolve().parent / "rerun"
    if binary.exists():
        return str(binary)
    found = shutil.which("rerun")
    if found is None:
        raise FileNotFoundError(f"no rerun binary beside {rerun_cli.__file__} nor on PATH")
    return found


def viewer_command() -> str | None:
    """The `rerun` viewer of this environment, or None where no viewer can open (no display)."""
    if not (os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY")):
        return None
    return rerun_binary()


def open_viewer(rrd: Path) -> bool:
    """Opens the Rerun viewer on `rrd` in the background; False where no viewer can open."""
    import subprocess

    command = viewer_command()
    if command is None:
        return False
    subprocess.Popen([command, str(rrd)], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                     start_new_session=True)
    return True


def web_url(web_port: int, grpc_port: int, host: str = "127.0.0.1") -> str:
    """The page that opens the served recording in a browser (Rerun's web viewer, its ?url= the
    gRPC proxy that holds the recording)."""
    return f"http://{host}:{web_port}/?url=rerun%2Bhttp%3A%2F%2F{host}%3A{grpc_port}%2Fproxy"


def serve_web(rrd: Path, web_port: int, grpc_port: int, log_path: Path, host: str = "127.0.0.1"):
    """`rerun --web-viewer` on `rrd`: the web viewer over HTTP on web_port and the recording over
    gRPC on grpc_port, bound to `host`; a child that gets SIGTERM when this process dies
    (processes.py) and runs in its own process group. Its output goes to log_path."""
    import signal
    import subprocess

    from ..processes import _death_signal

    with open(log_path, "w") as log:
        return subprocess.Popen([rerun_binary(), "--web-viewer", "--web-viewer-port", str(web_port), "--port",
                                 str(grpc_port), "--bind", host, str(rrd)],
                                stdin=subprocess.DEVNULL, stdout=log, stderr=subprocess.STDOUT,
                                preexec_fn=_death_signal(signal.SIGTERM), process_group=0)
