"""The camera-to-arm calibration's estimate (§3.1: "the vision is calibrated relative to the arm to
offset any kinematic errors in the arm control"). Pure: numbers in, numbers out; only what the
rover believes (its nominal arm and beam, config/world.toml) and what its cameras report.

Law. The rover holds a beam end in its gripper and moves its arm through a plan of poses (lift,
extend) relative to the carry pose. At each pose its believed kinematics put the held end's three
fiducial centres at p_known (chassis frame: grasp point at (reach + extend, M_Y, z_G + lift), the
fiducials on the beam's front face, beam model). Its stereo pipeline, through the configured mount
with calib_* at identity, reports them at p_obs. The least-squares rigid transform (Kabsch, no
scale)

    C = argmin_C  sum_i |C p_obs,i - p_known,i|^2

maps what the cameras see into the frame the arm is commanded in; written as the camera's calib_*
(translation, then roll/pitch/yaw of R = Rz(yaw) Ry(pitch) Rx(roll); rcc/core/stereo_camera.h),
the estimator reports every later point as C · p. It absorbs the camera mount's error and the
arm's constant kinematic error (a grasp point off by δ reads every target δ nearer, so the arm,
commanded by its nominal kinematics, ends where the target is). It does not absorb a stereo scale
error (baseline): that stays in the residual.

Residual: the RMS and the worst of |C p_obs - p_known| over the plan's points.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ..rotations import rot_x, rot_y, rot_z

CALIB_KEYS = ("calib_x_m", "calib_y_m", "calib_z_m", "calib_roll_rad", "calib_pitch_rad", "calib_yaw_rad")



def transform_from_offsets(offsets) -> np.ndarray:
    """4x4 of (x, y, z, roll, pitch, yaw): Trans · Rz(yaw) Ry(pitch) Rx(roll)."""
    x, y, z, roll, pitch, yaw = offsets
    t = np.eye(4)
    t[:3, :3] = rot_z(yaw) @ rot_y(pitch) @ rot_x(roll)
    t[:3, 3] = [x, y, z]
    return t


def offsets_from_transform(t: np.ndarray) -> tuple[float, ...]:
    r = t[:3, :3]
    pitch = -math.asin(max(-1.0, min(1.0, float(r[2, 0]))))
    roll = math.atan2(float(r[2, 1]), float(r[2, 2]))
    yaw = math.atan2(float(r[1, 0]), float(r[0, 0]))
    return (float(t[0, 3]), float(t[1, 3]), float(t[2, 3]), roll, pitch, yaw)


def fit_rigid(observed: np.ndarray, known: np.ndarray) -> np.ndarray:
    """Kabsch: the rigid 4x4 C minimising sum |C observed_i - known_i|^2 (N x 3 arrays)."""
    if observed.shape != known.shape or observed.shape[0] < 3:
        raise ValueError("need at least three point pairs of equal count")
    mo, mk = observed.mean(axis=0), known.mean(axis=0)
    h = (observed - mo).T @ (known - mk)
    u, s, vt = np.linalg.svd(h)
    if s[1] < 1e-9 * max(s[0], 1e-300):
        raise ValueError("the points are collinear: vary the arm's lift and extension")
    d = np.sign(np.linalg.det(vt.T @ u.T))
    r = vt.T @ np.diag([1.0, 1.0, d]) @ u.T
    c = np.eye(4)
    c[:3, :3] = r
    c[:3, 3] = mk - r @ mo
    return c


def apply(c: np.ndarray, points: np.ndarray) -> np.ndarray:
    return points @ c[:3, :3].T + c[:3, 3]


@dataclass(frozen=True)
class ArmPose:
    """Arm targets relative to the carry pose (the executive's KIND_ARM): m."""

    lift_m: float
    extend_m: float


# The plan: three lifts by three extensions, the held end 0.35-0.7 m ahead of the cameras and from
# 0.3 m below them to 0.1 m below their height: all in view of both rovers' rigs (33° down).
LIFTS_M = (-0.25, -0.10, 0.05)
EXTENDS_M = (0.0, 0.15, 0.30)


def pose_plan(count: int = 9) -> list[ArmPose]:
    """`count` poses of the 3 x 3 grid (LIFTS_M x EXTENDS_M), corners first so that any count >= 3
    spans both directions (3: three corners; 4: all four; 9: the whole grid)."""
    grid = [ArmPose(lift, ext) for lift in LIFTS_M for ext in EXTENDS_M]
    order = [0, 8, 2, 6, 4, 1, 7, 3, 5]  # corners, centre, edges
    if not 3 <= count <= len(grid):
        raise ValueError(f"count = {count}: accepted 3..{len(grid)}")
    return [grid[i] for i in order[:count]]


@dataclass(frozen=True)
class HeldEnd:
    """What the rover believes of its own arm and the beam end it holds (config/world.toml)."""

    arm_reach_m: float         # grasp point ahead of the chassis centre, carry pose
    gripper_offset_y_m: float  # M_Y: + left of the centre line
    grasp_height_m: float      # grasp point above the chassis centre, carry pose
    left_end: bool             # the beam end it holds: SRR the left (+y), SRR2K the right

    @staticmethod
    def from_config(config: dict, rover: str) -> HeldEnd:
        world = config["world"]
        r = world[rover]
        return HeldEnd(r["arm_reach_m"], r["gripper_offset_y_m"],
                       r["carry_height_m"] - r["wheel_radius_m"] - r["chassis_above_axle_m"],
                       left_end=rover == "srr")

    def grasp_point_m(self, pose: ArmPose) -> np.ndarray:
        return np.array([self.arm_reach_m + pose.extend_m, self.gripper_offset_y_m,
                         self.grasp_height_m + pose.lift_m])


def chassis_from_held_beam(grasp_point_m: np.ndarray, grasp_spacing_m: float, left_end: bool) -> np.ndarray:
    """The held beam's pose in the chassis frame: level, its long axis along the rover's y, the
    grasp point (on its centre line, grasp_spacing/2 from its middle) at grasp_point_m."""
    t = np.eye(4)
    side = 0.5 * grasp_spacing_m if left_end else -0.5 * grasp_spacing_m
    t[:3, 3] = grasp_point_m - np.array([0.0, side, 0.0])
    return t


def fiducials_m(beam, chassis_from_beam: np.ndarray, left_end: bool) -> np.ndarray:
    """The end's three fiducial centres in the chassis frame, outer disc first (Observation.points_m's
    order)."""
    order = sorted(range(3), key=lambda i: beam.fiducial_position(left_end, i)[1] * (-1.0 if left_end else 1.0))
    return np.array([(chassis_from_beam @ np.append(beam.fiducial_position(left_end, i), 1.0))[:3] for i in order])


@dataclass
class Calibration:
    """One rover's estimate: the offsets (CALIB_KEYS order) and what the fit leaves."""

    rover: str
    offsets: tuple[float, ...]
    poses_shown: int
    poses_used: int                  # poses whose view was valid
    rms_m: float                     # RMS of |C p_obs - p_known|
    worst_m: float
    before_rms_m: float              # the same with calib_* at identity
    pose_residuals_m: list[float] = field(default_factory=list)  # per used pose, RMS over its 3 points

    @property
    def transform(self) -> np.ndarray:
        return transform_from_offsets(self.offsets)


def estimate(rover: str, observed: list[np.ndarray], known: list[np.ndarray], poses_shown: int) -> Calibration:
    """The fit over the valid views (each a 3 x 3 array of points, observed and believed)."""
    if len(observed) < 2:
        raise ValueError(f"{rover}: {len(observed)} of {poses_shown} poses gave a valid view: at least 2 needed "
                         "(6 points off one line)")
    obs, kno = np.vstack(observed), np.vstack(known)
    c = fit_rigid(obs, kno)
    err = np.linalg.norm(apply(c, obs) - kno, axis=1)
    per_pose = [float(np.sqrt(np.mean(err[3 * i:3 * i + 3] ** 2))) for i in range(len(observed))]
    before = np.linalg.norm(obs - kno, axis=1)
    return Calibration(rover, offsets_from_transform(c), poses_shown, len(observed), float(np.sqrt(np.mean(err ** 2))),
                       float(err.max()), float(np.sqrt(np.mean(before ** 2))), per_pose)


def transform_error_at(c_est: np.ndarray, c_true: np.ndarray, points_m: np.ndarray) -> float:
    """The worst distance between the two corrections' images of `points_m` (N x 3): what an error
    in the calibration moves a target seen there."""
    return float(np.linalg.norm(apply(c_est, points_m) - apply(c_true, points_m), axis=1).max())
