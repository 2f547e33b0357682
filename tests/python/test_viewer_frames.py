"""The frames and intrinsics the viewers add to a run (viewers/frames.py): each camera where the
vision code believes it is (C · chassis_from_camera of rcc/core/stereo_camera.h), in the optical
convention Foxglove and Rerun expect, and its pinhole model at a downscaled image's size."""

from __future__ import annotations

import math

import numpy as np
import pytest

from rcc_supervisor.settings import load_settings
from rcc_supervisor.viewers import frames


def rotation(q) -> np.ndarray:
    w, x, y, z = q
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
                     [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
                     [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]])


def test_each_camera_looks_forward_and_down_by_its_mount_pitch_from_its_side_of_the_rig():
    values = load_settings([], ["cameras.srr2k.calib_yaw_rad=0.1"]).values
    placed = {child: (parent, np.array(t), rotation(q)) for parent, child, t, q in frames.camera_transforms(values)}
    pitch = values["cameras"]["srr"]["mount_pitch_rad"]
    parent, t, r = placed["srr/camera_left"]
    assert parent == "srr/chassis"
    assert r[:, 2] == pytest.approx([math.cos(pitch), 0.0, -math.sin(pitch)])   # optical axis: forward, down
    assert r[:, 0] == pytest.approx([0.0, -1.0, 0.0])                           # image x: to the rover's right
    assert t == pytest.approx([0.15, 0.10, 0.45])                               # mount, + half the baseline
    assert placed["srr/camera_right"][1] == pytest.approx([0.15, -0.10, 0.45])
    # SRR2K's calibration turns its believed cameras by calib_yaw about the chassis z
    r2k = placed["srr2k/camera_left"][2]
    assert math.atan2(r2k[1, 2], r2k[0, 2]) == pytest.approx(0.1)


def test_intrinsics_scale_with_the_images_downscaling():
    values = load_settings([], []).values
    full, quarter = frames.intrinsics(values, "srr", 1024), frames.intrinsics(values, "srr", 256)
    assert (full["width"], full["height"], quarter["width"], quarter["height"]) == (1024, 768, 256, 192)
    assert quarter["K"][0] * 4 == full["K"][0] == 760.0
    # a 4x4 block's centre: full-image pixel 4k + 1.5 is quarter-image pixel k
    assert quarter["K"][2] == pytest.approx((full["K"][2] - 1.5) / 4)
    assert quarter["D"] == full["D"] == [-0.06, 0.01, 0.0, 0.0, 0.0]
