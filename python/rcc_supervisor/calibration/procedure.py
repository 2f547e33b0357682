"""`rcc calibrate`'s procedure for one rover: show the held beam end in each pose of the plan, observe
it with the rover's own stereo pipeline, fit the camera-to-arm correction (camera_arm.py).

What the rover's side uses: its configured camera (calib_* set to identity: the calibration
replaces any earlier one), its configured vision with the carried-beam filter lifted (the held end
is the target here, not clutter above the structure), its nominal arm and beam (config/world.toml).
The images come from `rig` (rig.SimulatedRig in simulation; the rover's cameras on a real team).
"""

from __future__ import annotations

import copy

import numpy as np

from .camera_arm import (CALIB_KEYS, ArmPose, Calibration, HeldEnd, chassis_from_held_beam, estimate, fiducials_m,
                         pose_plan)

ATTEMPTS_PER_POSE = 3   # observations per pose before the pose is skipped (vision.max_attempts' figure)
HELD_TARGET_ABOVE_Z_M = 10.0  # vision.model.ignore_above_z_m for the calibration: nothing held is filtered


def _core():
    from rcc_supervisor import _core  # noqa: PLC0415

    return _core


def believed_beam(values: dict):
    """The beam model of config/world.toml's [world.beam] (the vision's model)."""
    beam = _core().BeamGeometry()
    for key, value in values["world"]["beam"].items():
        setattr(beam, key, value)
    return beam


def observer_for(config, rover: str, beam):
    """The rover's stereo pipeline as the calibration runs it (see the module doc)."""
    core = _core()
    camera = copy.copy(config.cameras.of(rover))
    for key in CALIB_KEYS:
        setattr(camera, key, 0.0)
    vision = copy.copy(config.vision)
    vision.model.ignore_above_z_m = HELD_TARGET_ABOVE_Z_M
    return core.StereoObserver(camera, vision, beam)


def observe_pose(observer, rig, pose: ArmPose, attempts: int = ATTEMPTS_PER_POSE):
    """Points (3 x 3, outer disc first) of a valid view of the held end, or None."""
    nearest = _core().EndSelection.NEAREST
    for _ in range(attempts):
        left, right = rig.show(pose)
        obs = observer.observe(left, right, nearest)
        if obs.valid and obs.left_end == rig.held.left_end:
            return np.array([np.asarray(p) for p in obs.points_m])
    return None


def calibrate_rover(config, values: dict, rover: str, rig, poses: list[ArmPose] | None = None) -> Calibration:
    """The estimate of `rover` from the views `rig` gives in `poses` (default: the 9-pose plan)."""
    poses = pose_plan() if poses is None else poses
    beam = believed_beam(values)
    held = HeldEnd.from_config(values, rover)
    observer = observer_for(config, rover, beam)
    observed, known = [], []
    for pose in poses:
        points = observe_pose(observer, rig, pose)
        if points is None:
            continue
        observed.append(points)
        known.append(fiducials_m(beam, chassis_from_held_beam(held.grasp_point_m(pose), beam.grasp_spacing_m(),
                                                              held.left_end), held.left_end))
    return estimate(rover, observed, known, len(poses))
