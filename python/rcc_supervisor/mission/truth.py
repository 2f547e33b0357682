"""SIM_TRUTH for the report and the checks only: the supervisor never decides from it.

Keeps the latest ground-truth sample and scores a placement: where the carried (or placed) beam's
grasp points are relative to the structure slot the mission aims at, in the slot's frame
(x: range, toward the structure; y: lateral, along the wall)."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

import rcc

from .. import _channels as channels
from ..executive_link import QUEUE_CAPACITY


def _yaw_of(q_wxyz) -> float:
    w, x, y, z = q_wxyz
    return math.atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z))


def _rot(yaw: float) -> np.ndarray:
    c, s = math.cos(yaw), math.sin(yaw)
    return np.array([[c, -s], [s, c]])


@dataclass(frozen=True)
class Slot:
    """The seated pose of a course of one of the structure's walls (world.structure): wall k is
    turned k·90° counter-clockwise from the front wall (0, its outside face toward -x); yaw_rad is
    the heading of a team facing the wall from outside."""

    centre_xy: np.ndarray
    yaw_rad: float
    z_m: float | None = None

    @staticmethod
    def of_wall(world: dict, wall: int, course: int, stands_at: tuple[float, float, float] | None = None) -> Slot:
        """The slot of the structure `world` describes, or, given `stands_at` (x_m, y_m, yaw_rad),
        of the same structure standing there (the world's as built: TruthMonitor.structure_pose)."""
        s = world["structure"]
        x, y, yaw0 = stands_at if stands_at is not None else (s["x_m"], s["y_m"], s["yaw_rad"])
        offset = s["lateral_offset_m"] if course % 2 == 1 else 0.0
        yaw = yaw0 + wall * math.pi / 2.0
        centre = np.array([x, y]) + _rot(yaw) @ np.array([-s["side_m"] / 2.0, offset])
        return Slot(centre, yaw)

    @staticmethod
    def front_wall(world: dict, course: int) -> Slot:
        return Slot.of_wall(world, 0, course)


def structure_pose_of(structure_beams: list[tuple[str, tuple]]) -> tuple[float, float, float] | None:
    """(x_m, y_m, yaw_rad) of the structure whose wall beams these are ("beamN/structure" ->
    (position, quaternion_wxyz, ...)), where the world stands it (the site map plus its drawn
    error): the centre of course 0's four walls (the first four by id: the world builds course 0's
    walls 0..3 first) and wall 0's heading. None with fewer than four."""
    walls = sorted((int(name[4:name.index("/")]), body) for name, body in structure_beams)[:4]
    if len(walls) < 4:
        return None
    centre = np.mean([body[0][:2] for _id, body in walls], axis=0)
    return float(centre[0]), float(centre[1]), _yaw_of(walls[0][1][1])


def storage_pose_of(stored_beams: list[tuple[str, tuple]]) -> tuple[float, float, float] | None:
    """(x_m, y_m, yaw_rad) of the storage rack whose stored beams these are ("beamN/storage" ->
    (position, quaternion_wxyz, ...)), where the world stands it: the centre of the beams (the
    rack holds them symmetrically along its x) and their heading. Exact only while every beam
    is still on the rack, before the build takes one. None without beams."""
    if not stored_beams:
        return None
    centre = np.mean([body[0][:2] for _name, body in stored_beams], axis=0)
    return float(centre[0]), float(centre[1]), _yaw_of(stored_beams[0][1][1])


class TruthMonitor:
    """The newest SIM_TRUTH sample. The handler keeps only the bytes of an authentic one newer
    than the last (`inbox`: the executive's mac, wall_utime above the last taken; anything else
    is dropped and counted there, so that junk or a replay never stands in for the truth); they
    are decoded when `latest` is read (the executive publishes truth every action tick,
    thousands per wall second in --fast, and the mission reads it a few times per trial)."""

    def __init__(self, lc, inbox):
        self.samples = 0
        self.decode_errors = 0
        self._inbox = inbox
        self._raw: bytes | None = None
        self._decoded: rcc.sim_truth_t | None = None
        self._first_raw: bytes | None = None  # the first sample since mark()
        self._subscription = lc.subscribe(channels.SIM_TRUTH, self._on_truth)
        self._subscription.set_queue_capacity(QUEUE_CAPACITY)
        self._lc = lc

    def close(self) -> None:
        self._lc.unsubscribe(self._subscription)

    def _on_truth(self, channel: str, data: bytes) -> None:
        if not self._inbox.check(channel, rcc.sim_truth_t, data, fresh=True):
            return
        self._raw = data
        if self._first_raw is None:
            self._first_raw = data
        self.samples += 1

    def mark(self) -> None:
        """From now on `first_since_mark` is the first sample to arrive (the executive publishes
        one as each motion starts)."""
        self._first_raw = None

    @property
    def first_since_mark(self) -> rcc.sim_truth_t | None:
        return None if self._first_raw is None else self._decode(self._first_raw)

    def _decode(self, raw: bytes) -> rcc.sim_truth_t | None:
        """The sample, or None (counted) when it does not decode."""
        try:
            return rcc.sim_truth_t.decode(raw)
        except Exception:
            self.decode_errors += 1
            return None

    @property
    def latest(self) -> rcc.sim_truth_t | None:
        """The newest sample that decodes (a malformed one is counted and skipped: truth is not
        the mission's concern, and an older good sample stays)."""
        raw, self._raw = self._raw, None
        if raw is not None:
            self._decoded = self._decode(raw) or self._decoded
        return self._decoded

    def bodies(self, sample: rcc.sim_truth_t | None = None) -> dict[str, tuple]:
        """Name -> (position, quaternion, seated) of `sample` (default: the latest)."""
        t = sample if sample is not None else self.latest
        if t is None:
            return {}
        return {t.body_names[i]: (t.position_m[i], t.quaternion_wxyz[i], t.seated[i]) for i in range(t.n_bodies)}

    def beams(self, where: str) -> list[tuple[str, tuple]]:
        return [(name, body) for name, body in self.bodies().items()
                if name.startswith("beam") and name.endswith("/" + where)]

    def structure_pose(self) -> tuple[float, float, float] | None:
        """Where the world stands the structure (structure_pose_of the latest sample's beams)."""
        return structure_pose_of(self.beams("structure"))

    def site(self, stored_count: int) -> dict:
        """Where the world stands the rack and the structure (storage_pose_of, structure_pose_of
        the latest sample's beams), as the summary's `site_truth` rows. The rack only while all
        `stored_count` beams are on it; a pose truth cannot give is left out."""
        stored = self.beams("storage")
        poses = {"storage": storage_pose_of(stored) if len(stored) == stored_count else None,
                 "structure": self.structure_pose()}
        return {k: {"x_m": p[0], "y_m": p[1], "yaw_rad": p[2]} for k, p in poses.items() if p is not None}

    def slot(self, world: dict, wall: int, course: int) -> Slot:
        """The slot of `course` on `wall` as the world stands it (the map's when truth has no
        structure)."""
        return Slot.of_wall(world, wall, course, self.structure_pose())

    def grasp_point_errors(self, slot: Slot, grasp_spacing_m: float, where: str = "carried") -> dict | None:
        """Per rover, the (range, lateral) error of the beam's grasp point from the slot's, m.
        SRR holds the beam's +y end (the carried beam's frame has +y toward SRR)."""
        beams = self.beams(where)
        if not beams:
            return None
        _name, (position, quaternion, _seated) = beams[-1]
        centre = np.array(position[:2])
        beam_rot = _rot(_yaw_of(quaternion))
        slot_rot = _rot(slot.yaw_rad)
        errors = {}
        for rover, side in (("srr", 1.0), ("srr2k", -1.0)):
            beam_point = centre + beam_rot @ np.array([0.0, side * grasp_spacing_m / 2.0])
            slot_point = slot.centre_xy + slot_rot @ np.array([0.0, side * grasp_spacing_m / 2.0])
            range_error, lateral_error = slot_rot.T @ (beam_point - slot_point)
            errors[rover] = {"range_m": float(range_error), "lateral_m": float(lateral_error),
                             "distance_m": float(math.hypot(range_error, lateral_error))}
        return errors

    def contacts(self) -> tuple[int, list[dict]]:
        """(every contact episode of a robot part or a gripped beam with a wall or the rack since
        the world was built, the latest of them as the executive lists them: body, other,
        start_s, peak_force_n); (0, []) before any sample."""
        t = self.latest
        if t is None:
            return 0, []
        rows = []
        for i in range(t.n_contacts):
            body, _, other = t.contact_pairs[i].partition("|")
            rows.append({"body": body, "other": other, "start_s": t.contact_start_s[i],
                         "peak_force_n": t.contact_peak_force_n[i]})
        return t.contact_episodes, rows

    def seated_placed_beams(self) -> int:
        return sum(1 for _name, body in self.beams("free") if body[2])
