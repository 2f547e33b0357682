#!/usr/bin/env python3
"""The camera-to-arm calibration (`rcc calibrate`) against the drawn truth over many rovers' builds
(docs/calibration.md, "Camera-to-arm calibration").

For hardware seeds 1..N at [world.errors] scale 1 each rover is calibrated with the plan of
--poses poses (its simulated rig: calibration/rig.py), and the estimate is compared with the exact
correction of its build (the mount's error, the arm's taken back; commands/calibrate.py): per
quantity (x, y, z in mm, roll, pitch, yaw in degrees of C_exact^-1 · C_estimate) the median and the
worst |error|; the fit's residual RMS; and the largest displacement the estimate's error gives a
target at 0.8-1.6 m, with the uncalibrated one beside it.

    .venv/bin/python tools/calibration_builds.py --builds 50 [--poses 9] [--set KEY=VALUE ...]
"""

from __future__ import annotations

import argparse
import math
import tomllib

import numpy as np

from rcc_supervisor import _core
from rcc_supervisor.calibration.camera_arm import HeldEnd, offsets_from_transform, pose_plan, transform_error_at
from rcc_supervisor.calibration.procedure import believed_beam, calibrate_rover
from rcc_supervisor.calibration.rig import Build, SimulatedRig
from rcc_supervisor.commands.calibrate import ROVERS, TARGET_POINTS_M, ideal_correction

QUANTITIES = ("x mm", "y mm", "z mm", "roll deg", "pitch deg", "yaw deg")


def one_build(seed: int, poses: int, overrides: list[str]) -> dict[str, list[float]]:
    config = _core.load_config([], ["world.errors.scale=1", f"world.errors.hardware_seed={seed}", *overrides])
    values = tomllib.loads(config.to_toml())
    out = {}
    for rover in ROVERS:
        build = Build.from_config(config, rover)
        rig = SimulatedRig(build, HeldEnd.from_config(values, rover), config.vision.render, believed_beam(values), seed)
        calibration = calibrate_rover(config, values, rover, rig, pose_plan(poses))
        exact = ideal_correction(build, config.cameras.of(rover))
        d = offsets_from_transform(np.linalg.inv(exact) @ calibration.transform)
        scaled = [d[0] * 1e3, d[1] * 1e3, d[2] * 1e3, *(math.degrees(a) for a in d[3:])]
        out[rover] = [*scaled, calibration.rms_m * 1e3, calibration.poses_used,
                      transform_error_at(calibration.transform, exact, TARGET_POINTS_M) * 1e3,
                      transform_error_at(np.eye(4), exact, TARGET_POINTS_M) * 1e3]
    return out


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--builds", type=int, default=50, help="hardware seeds 1..N")
    parser.add_argument("--poses", type=int, default=9, help="poses of the plan (3-9)")
    parser.add_argument("--set", action="append", default=[], dest="overrides", metavar="KEY=VALUE")
    args = parser.parse_args()
    rows = {rover: [] for rover in ROVERS}
    for seed in range(1, args.builds + 1):
        for rover, row in one_build(seed, args.poses, args.overrides).items():
            rows[rover].append(row)
    print(f"{args.builds} builds, {args.poses}-pose plan: |estimate - exact|, median / worst")
    for rover, table in rows.items():
        a = np.abs(np.array(table))
        parts = [f"{q} {np.median(a[:, i]):.3f} / {a[:, i].max():.3f}" for i, q in enumerate(QUANTITIES)]
        print(f"  {rover}: " + ", ".join(parts))
        print(f"  {rover}: residual RMS {np.median(a[:, 6]):.3f} / {a[:, 6].max():.3f} mm; poses seen, least "
              f"{int(a[:, 7].min())}; a target at 0.8-1.6 m moved {np.median(a[:, 8]):.2f} / {a[:, 8].max():.2f} mm "
              f"(uncalibrated {np.median(a[:, 9]):.2f} / {a[:, 9].max():.2f} mm)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
