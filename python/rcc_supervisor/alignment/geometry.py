"""Eq. 1-3 of §3.2.1 and the team geometry they need, with the signs written down once.

Signs (every case is tested in tests/python/test_alignment_rules.py):
  - Rover frame x forward, y left; turns counter-clockwise positive (z up), about the beam's
    midpoint (the executive's KIND_TURN).
  - Eq. 1, per rover r:  D_x = X - X_D(r),  D_y = (P - G(r))·v + offset.  P = (X, Y, Z): the
    observed grasp point of the rover's own end of the target beam (its front face; Z the
    fiducials' height). G(r) = (arm reach, M_Y(r), z_G): the held grasp point, at the carry
    pose's height, or, for a target whose next step lowers the arms (the grip at the storage,
    the placement), at the height they lower it to: the lift moves along the chassis' z, so a
    rolled rover's gripper moves sideways as it lowers. v = (0, u_y, u_z)/|(0, u_y, u_z)|, u the
    observed target beam's unit axis toward its +y end: v is the rover's y axis turned level
    about its x axis by the rover's roll against the (level) target beam. With the rover level,
    v = (0, 1, 0) and D_y is the paper's Y - M_Y; rolled by φ, the paper's D_y misses by the
    height of G over P times sin φ (phase 1: 0.37 m; at 1.9°, 12 mm). Yaw is left to Eq. 2/3:
    the team drives along its own heading, so the rover-frame Y is the crab that the following
    drive keeps - with a beam held, along the team's heading, the mean of both chassis' yaws
    (in_team_heading: a chassis yawed δ against that mean reads its D_y off by (X - reach)·sin δ).
    X_D(r) = arm reach of r + the target's standoff (the rovers' reaches differ, so one X_D for
    both would leave the beam askew). M_Y(r): r's gripper offset, + left of its centre line.
    offset: where the rover's gripper must end relative to the observed grasp point, along the
    target beam (+ left): 0 in phase 1, the course's alternate offset in phase 2. D_x > 0: drive
    forward; D_y > 0: crab left.
  - Eq. 2: A = -atan2(ΔX_T, ΔY_T), ΔX_T = range_left - range_right of the rover's fiducial groups:
    the left group farther means the target is turned clockwise in view, and the team turns
    clockwise (A < 0) to square up.
  - Eq. 3: A = atan2(ΔX, ΔY_G), ΔX = D_x(right rover) - D_x(left rover), ΔY_G the distance between
    the beam's grasp points: the left rover farther (D_x larger) gives A < 0, a clockwise turn, in
    which the left (farther) rover drives forward and the right (closer) one backward.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from .view import RoverView

ROVERS = ("srr", "srr2k")


@dataclass(frozen=True)
class RoverGeometry:
    """What a rover knows of its own arm (world.<rover>: the nominal design values)."""

    arm_reach_m: float         # grasp point ahead of the chassis centre in the carry pose
    gripper_offset_y_m: float  # M_Y: gripper left of the chassis centre line
    grasp_height_m: float      # grasp point above the chassis centre in the carry pose


@dataclass(frozen=True)
class TeamGeometry:
    rovers: dict[str, RoverGeometry]
    grasp_spacing_m: float     # ΔY_G of Eq. 3: between the beam's grasp points
    left_rover: str = "srr"    # SRR holds the beam's left (+y) end (world.srr)

    @property
    def right_rover(self) -> str:
        return "srr2k" if self.left_rover == "srr" else "srr"

    @staticmethod
    def from_config(config: dict) -> TeamGeometry:
        world = config["world"]
        beam = world["beam"]
        rovers = {name: RoverGeometry(world[name]["arm_reach_m"], world[name]["gripper_offset_y_m"],
                                      world[name]["carry_height_m"] - world[name]["wheel_radius_m"]
                                      - world[name]["chassis_above_axle_m"])
                  for name in ROVERS}
        return TeamGeometry(rovers, beam["length_m"] - 2.0 * beam["grasp_inset_m"])


@dataclass(frozen=True)
class AlignmentTarget:
    """What the team aligns with, and where each gripper must end relative to it."""

    name: str                  # "structure" or "storage" (the observe command's target)
    standoff_m: float          # X_D(r) = arm reach of r + standoff_m
    lateral_offset_m: float = 0.0  # the gripper at Y + offset (+ along the target beam's +y)
    tolerance_m: float | None = None  # this target's phase-end tolerance; None: alignment.tolerance_m
    # z_G of Eq. 1 as the height above the target's point P when the step after the alignment
    # acts (the grip at the storage: 0; the placement: the beam's height + the release
    # clearance); None: the carry pose, as the rover stands.
    held_above_target_m: float | None = None
    # Views whose range errors differ by more than this see two different beams (the storage's
    # beams lie parallel, spacing apart: half of it); the farther is set aside. None: one beam.
    same_beam_range_m: float | None = None
    # The team carries a beam between its grippers (the structure's phases; not the storage, where
    # each gripper must reach its own grasp point). The beam is rigid and each wrist's slide along
    # it is the same spring (world.wrist.lateral_stiffness_n_per_m), so the beam's ends go where
    # the midpoint of the grippers goes along it: the lateral error that counts is the average of
    # the two rovers' D_y, and their difference is the formation's spacing error, which the slides
    # take up (half each) and no team crab changes.
    carries_beam: bool = False
    # No beam ties the rovers (the storage, before the grip): each aligns by itself (its own
    # turn, crab and drive: AlignmentMachine), so neither the spacing between the two lateral
    # corrections nor the two headings are left as the team found them. With a beam held (both
    # structure phases) only team motions and independent drives are allowed.
    free_rovers: bool = False

    def desired_range_m(self, rover: RoverGeometry) -> float:
        return rover.arm_reach_m + self.standoff_m


def levelled(view: RoverView, y_m: float, z_m: float) -> tuple[float, float]:
    """A rover-frame (y, z) turned level about the rover's x axis: (along the target beam, up).
    The target beam lies level, so its fitted axis u gives the rover's roll: along = (y, z)·v,
    up = (y, z)·n, v = (u_y, u_z)/|.|, n = (-u_z, u_y)/|.|. Pitch stays in (the fit of one beam's
    front face does not show it)."""
    _u_x, u_y, u_z = view.direction
    h = math.hypot(u_y, u_z)  # > 0: RoverView holds u_y > 0
    return ((y_m * u_y + z_m * u_z) / h, (z_m * u_y - y_m * u_z) / h)


def correction(view: RoverView, rover: RoverGeometry, target: AlignmentTarget) -> tuple[float, float]:
    """Eq. 1: (D_x, D_y), the drive and the crab that bring this rover's gripper to its goal."""
    if not view.sees:
        raise ValueError(f"{view.rover} does not see the target: no Eq. 1 correction")
    g_z = rover.grasp_height_m if target.held_above_target_m is None else view.height_z_m + target.held_above_target_m
    lateral, _up = levelled(view, view.lateral_y_m - rover.gripper_offset_y_m, view.height_z_m - g_z)
    return (view.range_x_m - target.desired_range_m(rover), lateral + target.lateral_offset_m)


def chassis_yaw_rad(view: RoverView) -> float:
    """The rover's yaw against the target beam (+: counter-clockwise), from its Eq. 2 heading:
    atan2(ΔX_T, ΔY_T) = -A."""
    return -eq2_turn_rad(view)


def in_team_heading(views: dict[str, RoverView], team: TeamGeometry,
                    corrections: dict[str, tuple[float, float]]) -> dict[str, tuple[float, float]]:
    """With a beam held, each rover's lateral correction read along the team's heading, the mean
    of the two chassis' yaws against the target (Eq. 2): the rigid beam carries both rovers
    along one line, so a chassis twisted by δ against that mean under the held beam does not
    drive along its own heading, and its rover-frame D_y misses where its gripper meets the
    target's face by (X - reach)·sin δ. Rotated by δ: D_y' = D_y·cos δ + (X - reach)·sin δ.
    The mean's own yaw stays in (the team drives along it: the shared part of the rover-frame Y
    is the crab the next drive keeps), so the average is unchanged for equal reaches; D_x stays
    the rover's own range (Eq. 3 turns on it). Both rovers must see the target."""
    yaws = {r: chassis_yaw_rad(views[r]) for r in ROVERS}
    mean = 0.5 * sum(yaws.values())
    out = {}
    for r in ROVERS:
        d_x, d_y = corrections[r]
        delta = yaws[r] - mean
        ahead = views[r].range_x_m - team.rovers[r].arm_reach_m
        out[r] = (d_x, d_y * math.cos(delta) + ahead * math.sin(delta))
    return out


def level_along_up_m(view: RoverView) -> tuple[float, float]:
    """The observed point P = (Y, Z) levelled as Eq. 1 measures D_y: (along the target beam, up)."""
    if not view.sees:
        raise ValueError(f"{view.rover} does not see the target: no levelled point")
    return levelled(view, view.lateral_y_m, view.height_z_m)


def beam_lateral_error_m(corrections: dict[str, tuple[float, float]]) -> float:
    """A carried beam's lateral error: the average of both rovers' Eq. 1 D_y (equal slides)."""
    return 0.5 * sum(d_y for _d_x, d_y in corrections.values())


def spacing_error_m(corrections: dict[str, tuple[float, float]], left_rover: str, right_rover: str) -> float:
    """The formation's spacing error along the beam: D_y(left) - D_y(right). > 0: the grippers
    stand closer together than the beam's grasp points (each must move outward), the slides
    compressed by half of it each."""
    return corrections[left_rover][1] - corrections[right_rover][1]


def eq2_turn_rad(view: RoverView) -> float:
    """Eq. 2: the turn that squares this rover up with the target, from its local heading."""
    if not view.sees:
        raise ValueError(f"{view.rover} does not see the target: no local heading")
    return -math.atan2(view.delta_x_t_m, view.delta_y_t_m)


def eq3_turn_rad(left_range_error_m: float, right_range_error_m: float, grasp_spacing_m: float) -> float:
    """Eq. 3: the team turn that brings both grasp points to the same range."""
    if grasp_spacing_m <= 0.0:
        raise ValueError(f"grasp_spacing_m = {grasp_spacing_m}: accepted > 0")
    return math.atan2(right_range_error_m - left_range_error_m, grasp_spacing_m)


def shortest_drive_m(range_errors_m: list[float]) -> float:
    """The team drive that overshoots neither rover (§3.2.1: "the shortest drive"): the smaller of
    two same-signed ranges; zero when they disagree in sign (any drive would overshoot one)."""
    if all(d > 0 for d in range_errors_m) or all(d < 0 for d in range_errors_m):
        return min(range_errors_m, key=abs)
    return 0.0
