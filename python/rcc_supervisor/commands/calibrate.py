"""`rcc calibrate`: the camera-to-arm calibration of both rovers (§3.1; calibration/camera_arm.py).

Each rover holds a beam end in its gripper and shows it to its own cameras in the arm poses of the
plan (--poses of calibration.camera_arm.pose_plan's 3 x 3 grid of lifts and extensions); its stereo
pipeline observes the end's three fiducials and the rigid correction calib_* is fitted with its
residual. Writes the calibration file (calibration/store.py) that `rcc run --calibration FILE` and
`rcc build --calibration FILE` read.

In simulation the rovers are calibration.rig's: each one's build drawn from [world.errors] (its
hardware seed), the views rendered through its cameras as built. Being the simulation's harness,
this command also reports the estimate against that build (the truth: the ideal correction is the
mount's error followed by the arm's error taken back), for analysis only; the file holds the
estimate alone.
"""

from __future__ import annotations

import sys
import tomllib
from pathlib import Path

import numpy as np

from ..calibration import store
from ..calibration.camera_arm import HeldEnd, pose_plan, transform_error_at, transform_from_offsets
from ..calibration.procedure import believed_beam, calibrate_rover
from ..calibration.rig import Build, SimulatedRig

ROVERS = ("srr", "srr2k")
# Where the structure's and the storage's beams are seen from (m, rover frame): the points at which
# the report says what the estimate's error moves a target.
TARGET_POINTS_M = np.array([[x, y, -0.3] for x in (0.8, 1.2, 1.6) for y in (-0.2, 0.0, 0.2)])


def ideal_correction(build: Build, design_camera) -> np.ndarray:
    """The correction an exact calibration finds: the rig's error (as built against the design) with
    the arm's error taken back (what the rover's believed arm frame makes of the true points)."""
    as_built = np.asarray(build.camera.chassis_from_rig())
    design = np.asarray(design_camera.chassis_from_rig())
    arm = np.eye(4)
    arm[:3, 3] = -build.arm_error_m
    return arm @ as_built @ np.linalg.inv(design)


def main(args) -> int:
    from rcc_supervisor import _core  # noqa: PLC0415

    config = _core.load_config(list(args.config), list(args.overrides))
    values = tomllib.loads(config.to_toml())
    poses = pose_plan(args.poses)
    results = []
    builds = {}
    for rover in ROVERS:
        build = Build.from_config(config, rover)
        builds[rover] = build
        rig = SimulatedRig(build, HeldEnd.from_config(values, rover), config.vision.render, believed_beam(values),
                           args.seed + ROVERS.index(rover))
        try:
            calibration = calibrate_rover(config, values, rover, rig, poses)
        except ValueError as error:
            print(f"rcc calibrate: {error}", file=sys.stderr)
            return 1
        results.append(calibration)
        truth = ideal_correction(build, config.cameras.of(rover))
        error_m = transform_error_at(calibration.transform, truth, TARGET_POINTS_M)
        uncalibrated_m = transform_error_at(transform_from_offsets((0.0,) * 6), truth, TARGET_POINTS_M)
        print(f"{rover}: {calibration.poses_used} of {calibration.poses_shown} poses seen, residual RMS "
              f"{calibration.rms_m * 1e3:.3f} mm, worst {calibration.worst_m * 1e3:.3f} mm (uncalibrated "
              f"{calibration.before_rms_m * 1e3:.2f} mm); against the build (truth), at 0.8-1.6 m: "
              f"{error_m * 1e3:.2f} mm (uncalibrated {uncalibrated_m * 1e3:.2f} mm)")
    out = Path(args.out)
    store.write(out, results, builds["srr"].hardware_seed)
    print(f"wrote {out}")
    return 0
