"""The camera frames a run's images name, which SIM_TRUTH does not carry, and each camera's
intrinsics, for the viewers (MCAP /tf and CameraCalibration, the Rerun recording, the live
Foxglove view). The rest of each rover's frames (arm, wrist sensor, wheels) are its URDF's
(robot_description.py), which places the cameras with camera_transforms.

  <rover>/camera_left, <rover>/camera_right  child of <rover>/chassis: the OpenCV optical frame
      (z along the optical axis, x right, y down) where the software believes it is, the
      camera-to-arm correction C applied: C · chassis_from_camera (rcc/core/stereo_camera.h,
      through _core so the two cannot differ). Images (image_t) are in these frames.
Each transform is (parent, child, translation (m), quaternion w, x, y, z).
"""

from __future__ import annotations

import math

import numpy as np

from .. import _core

ROVERS = ("srr", "srr2k")
CAMERAS = {"left": _core.StereoSide.LEFT, "right": _core.StereoSide.RIGHT}


def quaternion_wxyz(r: np.ndarray) -> tuple[float, float, float, float]:
    """The unit quaternion (w, x, y, z) of a 3x3 rotation matrix (Shepperd's method)."""
    trace = float(np.trace(r))
    if trace > 0:
        s = 2.0 * math.sqrt(1.0 + trace)
        q = (0.25 * s, (r[2, 1] - r[1, 2]) / s, (r[0, 2] - r[2, 0]) / s, (r[1, 0] - r[0, 1]) / s)
    else:
        i = int(np.argmax(np.diag(r)))
        j, k = (i + 1) % 3, (i + 2) % 3
        s = 2.0 * math.sqrt(1.0 + r[i, i] - r[j, j] - r[k, k])
        v = [0.0, 0.0, 0.0]
        v[i] = 0.25 * s
        v[j] = (r[j, i] + r[i, j]) / s
        v[k] = (r[k, i] + r[i, k]) / s
        q = ((r[k, j] - r[j, k]) / s, *v)
    norm = math.sqrt(sum(c * c for c in q))
    w, x, y, z = (c / norm for c in q)
    return (w, x, y, z) if w >= 0 else (-w, -x, -y, -z)


def stereo_config(config: dict, rover: str) -> _core.StereoCameraConfig:
    """The [cameras.<rover>] section of a configuration dict as the C++ struct."""
    camera = _core.StereoCameraConfig()
    for key, value in config["cameras"][rover].items():
        setattr(camera, key, value)
    return camera


def camera_transforms(config: dict) -> list[tuple[str, str, tuple, tuple]]:
    transforms = []
    for rover in ROVERS:
        camera = stereo_config(config, rover)
        for name, side in CAMERAS.items():
            pose = np.asarray(camera.calibration()) @ np.asarray(camera.chassis_from_camera(side))
            transforms.append((f"{rover}/chassis", f"{rover}/camera_{name}", tuple(float(v) for v in pose[:3, 3]),
                               quaternion_wxyz(pose[:3, :3])))
    return transforms


def intrinsics(config: dict, rover: str, width_px: int) -> dict:
    """The pinhole model of one of the rover's cameras at an image `width_px` wide (a downscaled
    image scales f and c by its factor): width, height, K (row-major 3x3), D (k1, k2, 0, 0, 0,
    OpenCV's plumb_bob), P (row-major 3x4, no stereo offset), R (identity)."""
    c = config["cameras"][rover]
    scale = width_px / float(c["width_px"])
    fx, fy = c["fx_px"] * scale, c["fy_px"] * scale
    # Pixel centres: (u + 0.5) / scale - 0.5 maps a downscaled pixel's centre to the full image's.
    cx, cy = (c["cx_px"] + 0.5) * scale - 0.5, (c["cy_px"] + 0.5) * scale - 0.5
    return {"width": int(width_px), "height": int(round(c["height_px"] * scale)),
            "K": [fx, 0.0, cx, 0.0, fy, cy, 0.0, 0.0, 1.0],
            "D": [float(c["k1"]), float(c["k2"]), 0.0, 0.0, 0.0], "distortion_model": "plumb_bob",
            "P": [fx, 0.0, cx, 0.0, 0.0, fy, cy, 0.0, 0.0, 0.0, 1.0, 0.0],
            "R": [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0]}
