"""The simulated rover that `rcc calibrate` measures: the world's side of the calibration, never
the estimate's. It holds a beam end in its gripper at the arm as built and renders it through its
cameras as built (cpp/sim's draws of [world.errors]: rcc/sim/hardware_errors.h), as the executive's
renderer does in a mission. On a real rover this module is the rover itself: the arm moves, the
cameras grab.

Law (kinematic): at arm pose (lift, extend) the held beam's grasp point is the believed one
(camera_arm.HeldEnd) plus the arm's constant error as built (reach, lateral offset, height); the
beam lies level along the rover's y. The wrist's springs and the beam's weight are not modelled
here (a stiff calibration fixture).

This module and the truth reports are the only supervisor code that reads the world's draws
(tests/python/test_belief_truth.py).
"""

from __future__ import annotations

import tomllib
from dataclasses import dataclass

import numpy as np

from .camera_arm import ArmPose, HeldEnd, chassis_from_held_beam, offsets_from_transform, transform_from_offsets


def _core():
    from rcc_supervisor import _core  # noqa: PLC0415

    return _core


ROVER_IDS = {"srr": "SRR", "srr2k": "SRR2K"}


@dataclass
class Build:
    """One rover as built: its camera (the renderer's) and its arm's constant error (m)."""

    camera: object                  # _core.StereoCameraConfig as built
    arm_error_m: np.ndarray         # (reach, lateral offset, height)
    hardware_seed: int | None = None

    @staticmethod
    def from_config(config, rover: str) -> Build:
        """The build drawn from [world.errors] of a loaded RccConfig (scale 0: the design)."""
        core = _core()
        rover_id = getattr(core.RoverId, ROVER_IDS[rover])
        errors = core.hardware_errors(config).of(rover_id)
        seed = config_values(config)["world"]["errors"]["hardware_seed"]
        return Build(core.camera_as_built(config, rover_id),
                     np.array([errors.arm_reach_m, errors.gripper_offset_y_m, errors.carry_height_m]), seed)

    @staticmethod
    def injected(design_camera, mount_error, arm_error_m=(0.0, 0.0, 0.0), baseline_fraction: float = 0.0) -> Build:
        """A build with a known error: the rig moved by mount_error (x, y, z, roll, pitch, yaw) in
        the chassis frame (as rcc/sim/hardware_errors.h moves it), the arm off by arm_error_m."""
        core = _core()
        real = core.StereoCameraConfig()
        for key in ("width_px", "height_px", "bit_depth", "fx_px", "fy_px", "cx_px", "cy_px", "k1", "k2"):
            setattr(real, key, getattr(design_camera, key))
        real.baseline_m = design_camera.baseline_m * (1.0 + baseline_fraction)
        rig = transform_from_offsets(mount_error) @ np.asarray(design_camera.chassis_from_rig())
        x, y, z, roll, pitch, yaw = offsets_from_transform(rig)
        real.mount_x_m, real.mount_y_m, real.mount_z_m = x, y, z
        real.mount_roll_rad, real.mount_pitch_rad, real.mount_yaw_rad = roll, pitch, yaw
        return Build(real, np.asarray(arm_error_m, dtype=float))


def config_values(config) -> dict:
    return tomllib.loads(config.to_toml())


class SimulatedRig:
    """One rover showing its held beam end to its own cameras."""

    def __init__(self, build: Build, held: HeldEnd, render_config, beam, seed: int):
        core = _core()
        self._core = core
        self.build = build
        self.held = held
        self.beam = beam
        self.renderer = core.StereoRenderer(build.camera, render_config, seed)

    def true_grasp_point_m(self, pose: ArmPose) -> np.ndarray:
        return self.held.grasp_point_m(pose) + self.build.arm_error_m

    def show(self, pose: ArmPose):
        """The stereo pair (left, right) with the arm at `pose`."""
        core = self._core
        chassis_from_beam = chassis_from_held_beam(self.true_grasp_point_m(pose), self.beam.grasp_spacing_m(),
                                                   self.held.left_end)
        scene = core.VisionScene([core.BeamInstance(chassis_from_beam, self.beam)], [])
        return self.renderer.render(np.eye(4), scene)
