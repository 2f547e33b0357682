"""Recovering a formation stop with the beam held (§3.2.2: a rover whose wrist stays beyond its
threshold stops the team; the stop latches until the owner's KIND_RESET_LATCH).

A stopped wrist does not relax by itself: the beam is rigid, the wheels are stopped, so the twist
and the lateral slide that tripped the monitor stay. The relief move takes them out:
  1. KIND_RESET_LATCH (the owner's, authenticated);
  2. the wrists read from RCC_ROVER_STATUS_* (the executive's, authenticated by the link's inbox):
     the excess e = max over both rovers of |T_Z − T_Z0| / limit_T and |F_Y − F_Y0| / limit_F;
  3. while e > RELIEVED (half the limits): the follower drives on its own by PROBE_M the way that
     untwists the most twisted wrist (the sign convention of correction_sign.h), both wrists'
     slopes of T_Z − T_Z0 against that drive are read, and the follower drives the least-squares
     step that brings both toward their references (clamped to MAX_STEP_M); at most MAX_STEPS;
  4. then the rest of the interrupted motion as a new motion (the two-step resume: reset, then
     a new command, never the old one).
The independent drive is the only motion the executive allows with a beam held besides team
motions (docs/messages.md); a lateral excess left after it ends the build (reported).
"""

from __future__ import annotations

import math
import time

import rcc

from .. import _channels as channels

from ..alignment.actions import IndependentDrive

Cmd = rcc.command_t
Result = rcc.motion_result_t
OTHER = {"srr": "srr2k", "srr2k": "srr"}
RIGHT_ROVER = "srr2k"   # at −y of the other along the beam (SRR holds the beam's +y end)
MAX_RECOVERIES = 3   # formation stops recovered per beam before the build gives up
AFTER_TURN = 0.5     # of the stop limits: a carried turn's strain above this is relieved (ours)
STATUS = {"srr": channels.RCC_ROVER_STATUS_SRR, "srr2k": channels.RCC_ROVER_STATUS_SRR2K}
PROBE_M = 0.01        # m, the follower's probing drive
MAX_STEP_M = 0.08     # m, the largest relief step
MAX_STEPS = 4
RELIEVED = 0.5        # of the stop thresholds: the wrists are relieved under this
SAFE_FRACTION = 0.85  # of the T_Z limit: no relief step is aimed past it on either wrist
SETTLE_S = 1.5        # s of wall time at most for both statuses


class WristWatch:
    """The newest status of each rover (authentic, this executive's), for the wrench."""

    def __init__(self, link):
        self.link = link
        self.latest: dict[str, rcc.rover_status_t] = {}
        self._subs = [link.subscribe(ch, self._on_status) for ch in STATUS.values()]

    def close(self) -> None:
        for s in self._subs:
            self.link.lc.unsubscribe(s)
        self._subs = []

    def _on_status(self, channel: str, data: bytes) -> None:
        status = self.link.inbox.open(channel, rcc.rover_status_t, data)
        if status is not None and status.rover in STATUS:
            self.latest[status.rover] = status

    def excess(self, limits: tuple[float, float]) -> tuple[float, dict[str, tuple[float, float]]]:
        """(the largest |T_Z| / limit_T or |F_Y| / limit_F of both rovers, as the safety monitor
        judges them; per rover (T_Z − T_Z0, F_Y − F_Y0), the formation's own error)."""
        out, worst = {}, (math.inf if len(self.latest) < 2 else 0.0)
        for rover, s in self.latest.items():
            out[rover] = (s.avg_torque_nm[2] - s.reference_torque_z_nm, s.avg_force_n[1] - s.reference_force_y_n)
            worst = max(worst, abs(s.avg_torque_nm[2]) / limits[0], abs(s.avg_force_n[1]) / limits[1])
        return worst, out

    def fresh(self, seconds: float = SETTLE_S) -> None:
        """The statuses of the move just ended taken in (the executive publishes them while a
        motion runs and once stopped, not while idle: the newest is the move's end)."""
        self.link.spin(0.05)
        deadline = time.monotonic() + seconds
        while time.monotonic() < deadline and len(self.latest) < 2:
            self.link.spin(0.02)


def remaining(kind: int, fields: dict, result, leader: str) -> dict | None:
    """The rest of an interrupted team motion as a new command's fields; None: nothing left."""
    if kind in (Cmd.KIND_DRIVE, Cmd.KIND_CRAB):
        # achieved_m counts along the commanded direction (a reverse drive's is positive)
        done = math.copysign(result.srr_achieved_m if leader == "srr" else result.srr2k_achieved_m,
                             fields["distance_m"])
        left = fields["distance_m"] - done
        return None if abs(left) < 0.002 or left * fields["distance_m"] < 0 else {**fields, "distance_m": left}
    if kind == Cmd.KIND_TURN:
        left = fields["angle_rad"] - result.achieved_angle_rad
        return None if abs(left) < 0.002 or left * fields["angle_rad"] < 0 else {**fields, "angle_rad": left}
    return dict(fields)


class FormationRelief:
    """A mixin of Build (construction/build_run.py): the recovery of a formation stop and the
    relief after a carried turn; uses the build's client, watch, limits, current row and progress."""

    def _recover(self, kind: int, what: str, fields: dict, stopped) -> object | None:  # noqa: C901
        """Reset the latch, relieve the wrists, then the rest of the motion (formation_relief.py);
        None (the stop stands) when the relief cannot bring the wrists under their limits."""
        row = self.current
        if self._recovering or row is None or row.recoveries >= MAX_RECOVERIES:
            return None
        self._recovering = True   # a relief move that stops again is not relieved in turn
        row.recoveries += 1
        try:
            self.progress(f"[relief] {what}: {stopped.reason}; reset the latch and relieve the wrists")
            reset = self.client.execute(Cmd.KIND_RESET_LATCH, "reset the latched stop")
            if reset.status != Result.STATUS_DONE or not self._relieve(relief=True):
                return None
        finally:
            self._recovering = False
        rest = remaining(kind, fields, stopped, self.leader)
        if rest is None:
            return reset
        # The rest as a new command; a stop in it is recovered again (MAX_RECOVERIES per beam).
        return self.client.motion(kind, f"{what} (the rest, after the relief)", **rest)

    def _relieve(self, target: float = RELIEVED, relief: bool = False) -> bool:
        """The follower's independent drives until the wrists are under `target` of their limits
        (or MAX_STEPS). An along-track drive of the follower twists both wrists alike (the
        beam is rigid); their difference is the lateral force's l·F_Y, which no drive removes.
        Each step probes PROBE_M, reads both slopes of T_Z − T_Z0 and drives the least-squares
        step that brings both toward their references. True when the wrists end under the limits."""
        follower = OTHER[self.leader]
        self.watch.fresh()
        worst, per = self.watch.excess(self.limits)
        if worst <= target:
            return True
        for _ in range(MAX_STEPS):
            if worst <= target or len(per) < 2:
                break
            self.progress(f"[relief] wrists at {worst:.2f} of their limits: " + ", ".join(
                f"{r} T_Z-T_Z0 {t:+.2f} N·m, F_Y-F_Y0 {f:+.1f} N" for r, (t, f) in per.items()))
            before = {r: v[0] for r, v in per.items()}
            # The probe goes the way that untwists the most twisted wrist: the follower driving
            # ahead twists both wrists counter-clockwise (T_Z > 0) when it is on the leader's
            # right, clockwise on its left (cpp/core/include/rcc/core/correction_sign.h).
            worst_rover = max(self.watch.latest, key=lambda r: abs(self.watch.latest[r].avg_torque_nm[2]))
            ahead_sign = 1.0 if follower == RIGHT_ROVER else -1.0
            probe = -ahead_sign * math.copysign(PROBE_M, self.watch.latest[worst_rover].avg_torque_nm[2])
            self._own_drive(follower, probe, relief)
            self.watch.fresh()
            worst, per = self.watch.excess(self.limits)
            slopes = {r: (per[r][0] - before[r]) / probe for r in per}
            norm = sum(a * a for a in slopes.values())
            if not math.isfinite(norm) or norm < 1e-6:
                break
            step = -sum(per[r][0] * slopes[r] for r in per) / norm
            step = max(-MAX_STEP_M, min(MAX_STEP_M, step))
            # No wrist predicted past SAFE_FRACTION of its limit (the step that suits both on
            # average may twist one too far): halved until none is.
            now = {r: self.watch.latest[r].avg_torque_nm[2] for r in per}
            for _ in range(6):
                if all(abs(now[r] + slopes[r] * step) <= SAFE_FRACTION * self.limits[0] for r in per):
                    break
                step /= 2.0
            if abs(step) < 0.001:
                break
            self._own_drive(follower, step, relief)
            self.watch.fresh()
            worst, per = self.watch.excess(self.limits)
        self.progress(f"[relief] wrists at {worst:.2f} of their limits")
        return worst < 1.0

    def _own_drive(self, rover: str, distance_m: float, relief: bool) -> None:
        """The follower's own drive; `relief`: a relief move (command_t.relief: the stop
        thresholds from the wrench at its start, so a wrist left beyond its limit may come back)."""
        d = _own_drive(rover, distance_m)
        self.client.motion(Cmd.KIND_INDEPENDENT_DRIVE, d.describe() + (" (relief)" if relief else ""),
                           srr_distance_m=d.srr_distance_m, srr2k_distance_m=d.srr2k_distance_m,
                           **({"relief": True} if relief else {}))


def _own_drive(rover: str, distance_m: float) -> IndependentDrive:
    return IndependentDrive(distance_m if rover == "srr" else 0.0, distance_m if rover == "srr2k" else 0.0)
