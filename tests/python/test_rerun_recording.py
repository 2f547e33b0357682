"""The Rerun recording of a run (viewers/rerun_view.py) read back with Rerun's own reader: each
camera's images sit in 3D, in the image plane of a Pinhole with the camera's intrinsics at the
image's size under the camera's frame; every named frame (the URDF links' and the cameras')
reaches the chassis entity SIM_TRUTH moves; the URDFs' geometry is drawn in their links' frames."""

from __future__ import annotations

import collections

import numpy as np
import pytest
import rerun as rr

from rcc_supervisor.viewers import frames, rerun_view, robot_description
from rcc_supervisor.viewers.run_log import RunLog
from small_log import write_small_log

ROVERS = ("srr", "srr2k")


@pytest.fixture(scope="module")
def recording(tmp_path_factory):
    folder = tmp_path_factory.mktemp("rerun")
    log = RunLog.load(write_small_log(folder / "small.lcmlog", images=True))
    rrd = rerun_view.write_recording(log, folder / "rcc.rrd")
    components: dict[str, dict[str, list]] = collections.defaultdict(lambda: collections.defaultdict(list))
    for chunk in rr.chunk.RrdReader(rrd).stream():
        batch = chunk.to_record_batch()
        for name in batch.schema.names:
            if ":" in name and "blob" not in name:
                components[chunk.entity_path][name] += batch.column(name).to_pylist()
    return log, components


def first(values):
    """A component's first row's first instance."""
    return values[0][0]


def parents(components) -> dict[str, str]:
    """child frame -> parent frame, from every Transform3D and Pinhole with named frames."""
    found = {}
    for entity in components.values():
        for kind in ("Transform3D", "Pinhole"):
            for child, parent in zip(entity.get(f"{kind}:child_frame", []), entity.get(f"{kind}:parent_frame", [])):
                found[child[0]] = parent[0]
    return found


@pytest.mark.parametrize("rover", ROVERS)
@pytest.mark.parametrize("side", ("left", "right"))
def test_each_cameras_images_are_in_a_pinhole_with_its_intrinsics_under_its_frame(recording, rover, side):
    log, components = recording
    camera = components[f"/camera/{rover}/{side}"]
    frame = f"{rover}/camera_{side}"
    config = log.config["cameras"][rover]
    # K at the images' 256 px: the configured focal length scaled by the 4x downscaling.
    k = np.reshape(first(camera["Pinhole:image_from_camera"]), (3, 3)).T   # stored column-major
    assert k[0, 0] == pytest.approx(config["fx_px"] / 4) and k[1, 1] == pytest.approx(config["fy_px"] / 4)
    assert k[:2, 2] == pytest.approx([(config["cx_px"] + 0.5) / 4 - 0.5, (config["cy_px"] + 0.5) / 4 - 0.5])
    assert first(camera["Pinhole:resolution"]) == [256.0, 192.0]
    assert first(camera["Pinhole:parent_frame"]) == frame
    # The image is drawn in the pinhole's image plane (its child frame), and both images are there.
    assert first(camera["Pinhole:child_frame"]) == first(camera["CoordinateFrame:frame"]) == f"{frame}/image"
    assert len(camera["EncodedImage:media_type"]) == 2
    # The camera's frame: on the chassis where frames.py puts it (the MCAP's /tf has the same).
    placed = components[f"/frames/{frame}"]
    (parent, _child, t, q), = [x for x in frames.camera_transforms(log.config) if x[1] == frame]
    assert first(placed["Transform3D:parent_frame"]) == parent == f"{rover}/chassis"
    assert first(placed["Transform3D:translation"]) == pytest.approx(t, abs=1e-6)
    assert first(placed["Transform3D:quaternion"]) == pytest.approx([q[1], q[2], q[3], q[0]], abs=1e-6)


def test_every_named_frame_reaches_the_chassis_sim_truth_moves(recording):
    log, components = recording
    tree = parents(components)
    drawn = {first(c["CoordinateFrame:frame"]) for e, c in components.items() if "CoordinateFrame:frame" in c}
    for rover in ROVERS:
        links = {link.name for link in robot_description.model(log.config, rover)[0]}
        for frame in links | {f for f in drawn if f.startswith(rover + "/")}:
            chain = [frame]
            while chain[-1] in tree and len(chain) < 12:
                chain.append(tree[chain[-1]])
            assert chain[-1] == f"tf#/world/{rover}/chassis", (frame, chain)
        # The chassis entity carries one SIM_TRUTH pose per sample, the arm joints one each too.
        truth_samples = len(components[f"/world/{rover}/chassis"]["Transform3D:translation"])
        assert truth_samples == 380
        assert len(components[f"/frames/{rover}/gripper"]["Transform3D:translation"]) == truth_samples


def test_the_urdfs_links_are_drawn_in_their_own_frames(recording):
    log, components = recording
    for rover in ROVERS:
        geometry = {e: c for e, c in components.items() if e.startswith(f"/world/{rover}/robot/") and
                    ("Boxes3D:half_sizes" in c or "Cylinders3D:radii" in c)}
        frames_drawn = {first(c["CoordinateFrame:frame"]) for c in geometry.values()}
        with_visuals = {link.name for link in robot_description.model(log.config, rover)[0] if link.geometry}
        assert frames_drawn == with_visuals
        chassis = next(c for c in geometry.values() if first(c["CoordinateFrame:frame"]) == f"{rover}/chassis")
        w = log.config["world"][rover]
        assert first(chassis["Boxes3D:half_sizes"]) == pytest.approx(
            [w["chassis_length_m"] / 2, w["chassis_width_m"] / 2, w["chassis_height_m"] / 2])
