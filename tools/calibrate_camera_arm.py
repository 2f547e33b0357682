#!/usr/bin/env python3
"""Estimate the camera-to-arm calibration offsets of one rover (§3.2.1: "the vision is calibrated
relative to the arm to offset any kinematic errors in the arm control").

Procedure. A known target — a beam with its fiducials — is placed at a set of poses known in the
rover/arm frame (here: held by the arm, or set on surveyed marks; the poses are the `--poses`
grid). At each pose the stereo pipeline observes it; the triangulated fiducial centres p_obs
(rover frame, through the configured mount and the current offsets C0) are paired with the known
centres p_known. The least-squares rigid transform (Kabsch, no scale)

    C = argmin  sum |C p_obs - p_known|^2

absorbs the mount error and any arm kinematic error; the new offsets are C · C0, written as the
[cameras.<rover>] calib_* keys (translation, then roll/pitch/yaw of R = Rz(yaw) Ry(pitch) Rx(roll)).
The poses must not all be collinear: the grid varies range, lateral position, heading and height.

In simulation the "real" camera is the configured one with a mount error (`--simulate-error`,
default: a random error drawn from `--seed`); the tool then reports the error it recovered.

    PYTHONPATH=python:build/dev-vision/pythonpath .venv/bin/python tools/calibrate_camera_arm.py \
        --rover srr --write /tmp/calib.toml

Prints the offsets as TOML, the RMS point error before and after, and the X / Y / heading
errors of fresh observations with the new offsets.
"""

from __future__ import annotations

import argparse
import math
import sys
from dataclasses import dataclass

import numpy as np

CALIB_KEYS = ("calib_x_m", "calib_y_m", "calib_z_m", "calib_roll_rad", "calib_pitch_rad",
              "calib_yaw_rad")


def _core():
    from rcc_supervisor import _core  # noqa: PLC0415

    return _core


def rot_z(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def rot_y(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])


def rot_x(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])


def transform_from_offsets(offsets) -> np.ndarray:
    """4x4 of (x, y, z, roll, pitch, yaw): Trans · Rz(yaw) Ry(pitch) Rx(roll) (stereo_camera.h)."""
    x, y, z, roll, pitch, yaw = offsets
    t = np.eye(4)
    t[:3, :3] = rot_z(yaw) @ rot_y(pitch) @ rot_x(roll)
    t[:3, 3] = [x, y, z]
    return t


def offsets_from_transform(t: np.ndarray) -> tuple:
    r = t[:3, :3]
    pitch = -math.asin(max(-1.0, min(1.0, r[2, 0])))
    roll = math.atan2(r[2, 1], r[2, 2])
    yaw = math.atan2(r[1, 0], r[0, 0])
    return (float(t[0, 3]), float(t[1, 3]), float(t[2, 3]), roll, pitch, yaw)


def fit_rigid(observed: np.ndarray, known: np.ndarray) -> np.ndarray:
    """Kabsch: the rigid 4x4 C minimising sum |C observed_i - known_i|^2 (N x 3 arrays)."""
    if observed.shape != known.shape or observed.shape[0] < 3:
        raise ValueError("need at least three point pairs of equal count")
    mo, mk = observed.mean(axis=0), known.mean(axis=0)
    h = (observed - mo).T @ (known - mk)
    u, s, vt = np.linalg.svd(h)
    if s[1] < 1e-9 * max(s[0], 1e-300):
        raise ValueError("target poses are collinear: vary range, heading and height")
    d = np.sign(np.linalg.det(vt.T @ u.T))
    r = vt.T @ np.diag([1.0, 1.0, d]) @ u.T
    c = np.eye(4)
    c[:3, :3] = r
    c[:3, 3] = mk - r @ mo
    return c


@dataclass
class Pairs:
    observed: np.ndarray  # N x 3, rover frame as the pipeline reports it
    known: np.ndarray     # N x 3, rover frame from the known target pose
    views: int
    attempted: int


def target_poses(ranges=(0.8, 1.1, 1.4), laterals=(-0.25, 0.0, 0.25),
                 headings_deg=(-15.0, 0.0, 15.0), heights=(-0.06, 0.0)):
    """Known target poses (rover frame): the target beam's left-end grasp point at (range,
    lateral, height) with the given heading. Returns chassis_from_beam 4x4 matrices."""
    from rcc_supervisor._core import BeamGeometry  # noqa: PLC0415

    g = BeamGeometry()
    grasp_s = g.length_m / 2.0 - g.grasp_inset_m
    poses = []
    for x in ranges:
        for y in laterals:
            for h in headings_deg:
                for z in heights:
                    # Beam +y axis u = (sin h, cos h, 0): heading atan2(u_x, u_y) = h.
                    r = rot_z(-math.radians(h))
                    t = np.eye(4)
                    t[:3, :3] = r
                    grasp_beam = np.array([-g.width_m / 2.0, grasp_s, 0.0])
                    t[:3, 3] = np.array([x, y, z]) - r @ grasp_beam
                    poses.append(t)
    return poses


def collect(core, renderer, observer, geometry, poses, attempts=3) -> Pairs:
    observed, known = [], []
    views = 0
    for chassis_from_beam in poses:
        scene = core.VisionScene([core.BeamInstance(chassis_from_beam, geometry)], [])
        world_from_chassis = np.eye(4)  # the rover at the world origin; the target relative to it
        for _ in range(attempts):
            left, right = renderer.render(world_from_chassis, scene)
            obs = observer.observe(left, right, core.EndSelection.NEAREST)
            if obs.valid:
                break
        if not obs.valid:
            continue
        views += 1
        order = sorted(range(3), key=lambda i: geometry.fiducial_position(obs.left_end, i)[1]
                       * (-1.0 if obs.left_end else 1.0))  # outer disc first, as points_m
        for k, i in enumerate(order):
            p_known = chassis_from_beam @ np.append(geometry.fiducial_position(obs.left_end, i), 1.0)
            known.append(p_known[:3])
            observed.append(np.asarray(obs.points_m[k]))
    return Pairs(np.array(observed), np.array(known), views, len(poses))


def rms(a: np.ndarray, b: np.ndarray) -> float:
    return float(np.sqrt(np.mean(np.sum((a - b) ** 2, axis=1)))) if len(a) else float("nan")


def apply(c: np.ndarray, points: np.ndarray) -> np.ndarray:
    return points @ c[:3, :3].T + c[:3, 3]


def set_offsets(camera, offsets) -> None:
    for key, value in zip(CALIB_KEYS, offsets):
        setattr(camera, key, float(value))


def mount_error_camera(camera, error):
    """A copy of `camera` whose mount is off by `error` (x, y, z, roll, pitch, yaw) applied in the
    chassis frame: the 'real' rig for the simulation."""
    core = _core()
    real = core.StereoCameraConfig()
    for key in ("width_px", "height_px", "bit_depth", "fx_px", "fy_px", "cx_px", "cy_px", "k1",
                "k2", "baseline_m"):
        setattr(real, key, getattr(camera, key))
    rig = transform_from_offsets(error) @ camera.chassis_from_rig()
    x, y, z, roll, pitch, yaw = offsets_from_transform(rig)
    real.mount_x_m, real.mount_y_m, real.mount_z_m = x, y, z
    real.mount_roll_rad, real.mount_pitch_rad, real.mount_yaw_rad = roll, pitch, yaw
    return real


def calibrate(rover="srr", config_paths=(), simulate_error=None, seed=3, verbose=True):
    """Runs the procedure in simulation; returns (offsets, report dict)."""
    core = _core()
    config = core.load_config(list(config_paths))
    camera = config.cameras.of(rover)
    geometry = core.BeamGeometry()
    rng = np.random.default_rng(seed)
    if simulate_error is None:
        simulate_error = (*rng.uniform(-0.01, 0.01, 3), *np.radians(rng.uniform(-0.5, 0.5, 3)))
    real = mount_error_camera(camera, simulate_error)
    renderer = core.StereoRenderer(real, config.vision.render, seed)
    current = [getattr(camera, k) for k in CALIB_KEYS]
    c0 = transform_from_offsets(current)

    observer = core.StereoObserver(camera, config.vision, geometry)
    pairs = collect(core, renderer, observer, geometry, target_poses())
    if pairs.views < 3:
        raise RuntimeError(f"only {pairs.views} of {pairs.attempted} target views were valid")
    c_fit = fit_rigid(pairs.observed, pairs.known)
    total = c_fit @ c0
    offsets = offsets_from_transform(total)

    # Verify on fresh views (other noise) with the new offsets.
    calibrated = core.StereoCameraConfig()
    for key in ("width_px", "height_px", "bit_depth", "fx_px", "fy_px", "cx_px", "cy_px", "k1",
                "k2", "baseline_m", "mount_x_m", "mount_y_m", "mount_z_m", "mount_roll_rad",
                "mount_pitch_rad", "mount_yaw_rad"):
        setattr(calibrated, key, getattr(camera, key))
    set_offsets(calibrated, offsets)
    check = collect(core, renderer, core.StereoObserver(calibrated, config.vision, geometry),
                    geometry, target_poses(ranges=(0.9, 1.5), laterals=(-0.1, 0.1),
                                           headings_deg=(-10.0, 10.0), heights=(0.0,)))
    before = collect(core, renderer, observer, geometry,
                     target_poses(ranges=(0.9, 1.5), laterals=(-0.1, 0.1),
                                  headings_deg=(-10.0, 10.0), heights=(0.0,)))
    # The ideal correction: real mount · believed mount^-1 (the mount error itself).
    ideal = transform_from_offsets(simulate_error)
    report = {
        "views_used": pairs.views,
        "views_attempted": pairs.attempted,
        "rms_before_m": rms(pairs.observed, pairs.known),
        "rms_fit_m": rms(apply(c_fit, pairs.observed), pairs.known),
        "rms_check_before_m": rms(before.observed, before.known),
        "rms_check_after_m": rms(check.observed, check.known),
        "simulated_error": tuple(float(v) for v in simulate_error),
        # p_obs = C0 B p_cam and p = E B p_cam, so the new offsets C_fit C0 should equal E.
        "recovered_error": offsets_from_transform(total),
        "ideal_translation_error_m": float(np.linalg.norm(total[:3, 3] - ideal[:3, 3])),
    }
    if verbose:
        print(f"# {rover}: {pairs.views}/{pairs.attempted} target views, RMS point error "
              f"{report['rms_before_m'] * 1e3:.2f} mm before, {report['rms_fit_m'] * 1e3:.2f} mm "
              f"after the fit; fresh views {report['rms_check_before_m'] * 1e3:.2f} -> "
              f"{report['rms_check_after_m'] * 1e3:.2f} mm", file=sys.stderr)
    return offsets, report


def to_toml(rover: str, offsets) -> str:
    lines = [f"[cameras.{rover}]  # camera-to-arm offsets from tools/calibrate_camera_arm.py"]
    for key, value in zip(CALIB_KEYS, offsets):
        lines.append(f"{key} = {value:.6f}")
    return "\n".join(lines) + "\n"


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rover", choices=("srr", "srr2k"), default="srr")
    parser.add_argument("--config", action="append", default=[], metavar="FILE")
    parser.add_argument("--simulate-error", type=float, nargs=6, default=None,
                        metavar=("X_M", "Y_M", "Z_M", "ROLL_RAD", "PITCH_RAD", "YAW_RAD"),
                        help="mount error of the simulated real camera (default: random)")
    parser.add_argument("--seed", type=int, default=3)
    parser.add_argument("--write", metavar="FILE", help="write the TOML snippet to FILE")
    args = parser.parse_args(argv)
    offsets, report = calibrate(args.rover, args.config, args.simulate_error, args.seed)
    text = to_toml(args.rover, offsets)
    print(text, end="")
    print("# simulated error  " + " ".join(f"{v:+.5f}" for v in report["simulated_error"]),
          file=sys.stderr)
    print("# recovered error  " + " ".join(f"{v:+.5f}" for v in report["recovered_error"]),
          file=sys.stderr)
    if args.write:
        with open(args.write, "w", encoding="utf-8") as out:
            out.write(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
