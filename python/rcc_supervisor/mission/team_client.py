"""The mission's hands and eyes: the executive's commands over LCM (rcc_supervisor.executive_link),
as team motions, arm moves and observations, each waited for to its one result.

A refused command or a missing answer is a harness error; a safety stop is a formation failure;
an observation returns each rover's RoverView (valid, model-checked, or not visible). Counts of
commands sent, acknowledged and answered are kept for the summary.

An observation is taken only when it is the executive's (its mac, the link's inbox) and answers
an observe command this session sent (session, seq); anything else on the observation channels is
dropped and counted per channel (`link.inbox`), so that a forged observation, however early,
decides nothing. A lost one is asked for again (the observe command re-sent: the executive
publishes the same observations again, never observes twice).
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field

import rcc

from .. import _channels as channels
from ..alignment import Action, Crab, Drive, IndependentCrab, IndependentDrive, IndependentTurn, RoverView, Turn
from ..executive_link import ExecutiveLink, NoExecutive
from .outcome import ERROR, FORMATION, MissionFailure

Cmd = rcc.command_t
Result = rcc.motion_result_t
TARGETS = {"structure": Cmd.TARGET_STRUCTURE, "storage": Cmd.TARGET_STORAGE}
# UDP may drop a command, its ack or its result: a command with no ack after ACK_RESEND_S, or no
# result after RESULT_RESEND_S, is re-sent as the same bytes (the executive answers a re-send
# from its last exchange and never executes it twice).
ACK_RESEND_S = 0.5
RESULT_RESEND_S = 2.0
OBSERVATION_WAIT_S = 10.0   # s after the observe's result for both observations (re-asked every ACK_RESEND_S)
HEAD_START_FRACTION = 0.5   # of a short move, the most the follower covers before the leader starts (ours)
OBSERVATION_CHANNELS = {"srr": channels.RCC_OBSERVATION_SRR, "srr2k": channels.RCC_OBSERVATION_SRR2K}


@dataclass
class CommandCounts:
    sent: int = 0
    acknowledged: int = 0
    accepted: int = 0
    answered: int = 0
    simulated_s: float = 0.0   # simulated time of all the answered commands (their duration_s)


@dataclass
class TeamClient:
    link: ExecutiveLink
    # From the configuration (from_settings): alignment.observe_repeats, mission.leader_delay_s (the
    # mission's head start; formation.leader_delay_s, the paper's 2 s, is the executive's own
    # default and what Tables I and II send), control.drive/crab.base_speed_cmps. The leader's
    # start delay gives the follower's velocity law a head start (§3.2.2: forces must not build
    # up before it can compensate). A move shorter than the follower covers in that delay would
    # end before the leader starts, a whole move's lead on the wrist (a 5 cm search step at
    # 2.6 cm/s tripped 4 N·m): its delay is capped so that the head start is at most
    # HEAD_START_FRACTION of the move.
    observe_repeats: int
    leader_delay_s: float
    drive_speed_mps: float
    crab_speed_mps: float
    observe_images: int = 0     # command_t.IMAGES_*: annotated images of each observation into the log
    motion_timeout_s: float = 900.0
    counts: CommandCounts = field(default_factory=CommandCounts)
    # Holding a beam: team drives and crabs run the follower's velocity law with the leader's
    # start delay (§3.2.2). Without one there is nothing for the wrist to sense: both rovers run
    # the same profile on their own odometry and start together.
    carrying: bool = True
    # A formation stop's recovery (the build's, construction/formation_relief.py):
    # (kind, what, fields, result) -> the recovered motion's result, or None to fail as before.
    recover: object = None
    on_result: object = None   # called with each command's result (the build's trace of the team)
    # The step the results count for (the mission sets it as each step begins), and per step the
    # largest |T_Z| (N·m) and |F_Y| (N) of each rover's averaged wrench over its motions
    # (motion_result_t.peak_*; index 0 SRR, 1 SRR2K).
    step: str = ""
    peaks: dict = field(default_factory=dict)
    _observations: dict = field(default_factory=dict)
    _last_exchange: object = None
    _subscriptions: list = field(default_factory=list)

    @classmethod
    def from_settings(cls, link: ExecutiveLink, values: dict, **kwargs) -> TeamClient:
        """The client with the configuration's observation repeats, leader delay and speeds."""
        control = values["control"]
        return cls(link, observe_repeats=values["alignment"]["observe_repeats"],
                   leader_delay_s=values["mission"]["leader_delay_s"],
                   drive_speed_mps=control["drive"]["base_speed_cmps"] / 100.0,
                   crab_speed_mps=control["crab"]["base_speed_cmps"] / 100.0, **kwargs)

    def __post_init__(self) -> None:
        self._subscriptions = [self.link.subscribe(channel, self._on_observation)
                               for channel in OBSERVATION_CHANNELS.values()]

    def close(self) -> None:
        """Unsubscribe from the observations. A link outlives its clients (a campaign worker runs
        every trial on one link): a client left subscribed would go on decoding and keeping every
        later observation, two more handlers and all they hold for each trial."""
        for subscription in self._subscriptions:
            self.link.lc.unsubscribe(subscription)
        self._subscriptions = []
        self._observations.clear()

    def _on_observation(self, channel: str, data: bytes) -> None:
        o = self.link.inbox.open(channel, rcc.fiducial_observation_t, data)
        if o is None:  # malformed or forged: counted by the inbox, never taken
            return
        if o.session_id != self.link.session_id:
            return  # another session's
        asked = self.link.exchange(o.seq)
        if asked is None or asked.command.kind != Cmd.KIND_OBSERVE or o.rover not in OBSERVATION_CHANNELS:
            self.link.inbox.count(channel, "unbound")
            return
        self._observations.setdefault((o.seq, o.rover), o)

    # -- one command, to its one result ----------------------------------------------------------
    def execute(self, kind: int, what: str, **fields) -> rcc.motion_result_t:
        self.counts.sent += 1
        try:
            exchange = self.link.request(kind, timeout_s=5.0, resend_after_s=ACK_RESEND_S, **fields)
        except NoExecutive as error:
            raise MissionFailure(ERROR, f"{what}: {error}") from error
        self.counts.acknowledged += 1
        if not exchange.ack.accepted:
            raise MissionFailure(ERROR, f"{what} refused by the executive: {exchange.ack.reason}")
        self.counts.accepted += 1
        try:
            result = self.link.wait_result(exchange, self.motion_timeout_s, resend_after_s=RESULT_RESEND_S)
        except (TimeoutError, NoExecutive) as error:  # NoExecutive: ExecutiveLost (watch_executive)
            raise MissionFailure(ERROR, f"{what}: {error}") from error
        self.counts.answered += 1
        self.counts.simulated_s += result.duration_s
        self._last_exchange = exchange
        self._note_peaks(result)
        if self.on_result is not None:
            self.on_result(result)
        return result

    def _note_peaks(self, result: rcc.motion_result_t) -> None:
        entry = self.peaks.setdefault(self.step, {"torque_z_nm": [0.0, 0.0], "force_y_n": [0.0, 0.0]})
        for i in range(2):
            entry["torque_z_nm"][i] = max(entry["torque_z_nm"][i], float(result.peak_torque_z_nm[i]))
            entry["force_y_n"][i] = max(entry["force_y_n"][i], float(result.peak_force_y_n[i]))

    @property
    def last_command(self) -> rcc.command_t | None:
        """The command of the last result execute() returned (on_result sees it beside it)."""
        return self._last_exchange.command if self._last_exchange is not None else None

    def motion(self, kind: int, what: str, **fields) -> rcc.motion_result_t:
        """A team motion or arm move; a safety stop is a formation failure, any other failure an
        error (watchdog, timeout, plant fault: the harness, not the formation)."""
        asked = dict(fields)
        coupling = {} if self.carrying else {"velocity_control": False, "leader_delay_s": 0.0}
        if self.carrying and kind in (Cmd.KIND_DRIVE, Cmd.KIND_CRAB) and "leader_delay_s" not in fields:
            speed = self.drive_speed_mps if kind == Cmd.KIND_DRIVE else self.crab_speed_mps
            head_start_s = HEAD_START_FRACTION * abs(fields.get("distance_m", 0.0)) / speed
            coupling = {"leader_delay_s": min(self.leader_delay_s, head_start_s)}
        fields = {"velocity_control": True, **fields, **coupling}
        result = self.execute(kind, what, **fields)
        if result.status == Result.STATUS_DONE:
            return result
        if result.reason_code == Result.REASON_SAFETY_STOP:
            if self.recover is not None and self.carrying:
                recovered = self.recover(kind, what, asked, result)
                if recovered is not None:
                    return recovered
            raise MissionFailure(FORMATION, f"{what}: {result.reason}")
        raise MissionFailure(ERROR, f"{what} failed: {result.reason}")

    def act(self, action: Action, speed_mps: float | None = None) -> rcc.motion_result_t:
        """One action; `speed_mps` (team drives, crabs and turns with no beam held) replaces the
        configured base speed."""
        speed = {} if speed_mps is None or self.carrying else {"speed_mps": speed_mps}
        if isinstance(action, Drive):
            return self.motion(Cmd.KIND_DRIVE, action.describe(), distance_m=action.distance_m, **speed)
        if isinstance(action, Crab):
            return self.motion(Cmd.KIND_CRAB, action.describe(), distance_m=action.distance_m, **speed)
        if isinstance(action, Turn):
            return self.motion(Cmd.KIND_TURN, action.describe(), angle_rad=action.angle_rad, **speed)
        if isinstance(action, (IndependentDrive, IndependentCrab)):
            kind = Cmd.KIND_INDEPENDENT_DRIVE if isinstance(action, IndependentDrive) else Cmd.KIND_INDEPENDENT_CRAB
            return self.motion(kind, action.describe(),
                               srr_distance_m=action.srr_distance_m, srr2k_distance_m=action.srr2k_distance_m)
        if isinstance(action, IndependentTurn):
            return self.motion(Cmd.KIND_INDEPENDENT_TURN, action.describe(),
                               srr_angle_rad=action.srr_angle_rad, srr2k_angle_rad=action.srr2k_angle_rad)
        raise TypeError(f"not an alignment action: {action!r}")

    def arm(self, what: str, reach_m: float, height_m: float, rover: str = "") -> rcc.motion_result_t:
        return self.motion(Cmd.KIND_ARM, what, arm_reach_m=reach_m, arm_height_m=height_m, rover=rover)

    def set_leader(self, leader: str) -> None:
        result = self.execute(Cmd.KIND_SET_ROLES, f"set roles ({leader} leads)", leader=leader)
        if result.status != Result.STATUS_DONE:
            raise MissionFailure(ERROR, f"set roles failed: {result.reason}")

    def capture_references(self) -> str:
        result = self.execute(Cmd.KIND_CAPTURE_REFERENCES, "capture formation references")
        if result.status != Result.STATUS_DONE:
            raise MissionFailure(ERROR, f"capture references failed: {result.reason}")
        return result.reason

    def observe(self, target: str) -> tuple[dict[str, RoverView], dict[str, rcc.fiducial_observation_t]]:
        """Both rovers observe `target`; "not visible" is an answer, not a failure."""
        result = self.execute(Cmd.KIND_OBSERVE, f"observe the {target}", observe_target=TARGETS[target],
                              observe_repeats=self.observe_repeats, observe_images=self.observe_images)
        seq = result.seq
        arrived = lambda: all((seq, r) in self._observations for r in OBSERVATION_CHANNELS)  # noqa: E731
        deadline = time.monotonic() + OBSERVATION_WAIT_S
        next_resend = time.monotonic() + ACK_RESEND_S
        while time.monotonic() < deadline and not arrived():
            self.link.spin(0.01)
            if not arrived() and time.monotonic() > next_resend:  # lost: the executive sends them again
                self.link.resend(self._last_exchange)
                next_resend += ACK_RESEND_S
        views, raw = {}, {}
        for rover in OBSERVATION_CHANNELS:
            o = self._observations.pop((seq, rover), None)
            if o is None:
                raise MissionFailure(ERROR, f"the observation of {rover} (seq {seq}) never arrived")
            raw[rover] = o
            views[rover] = to_view(o)
        return views, raw


def to_view(o: rcc.fiducial_observation_t) -> RoverView:
    if not o.valid:
        return RoverView.blind(o.rover, o.reason or "not visible")
    z = sum(p[2] for p in o.points_m) / len(o.points_m) if o.n_points else math.nan
    try:
        return RoverView(o.rover, True, o.range_x_m, o.lateral_y_m, o.delta_x_t_m, o.delta_y_t_m, z,
                         tuple(o.line_direction))
    except ValueError as error:  # a valid flag on a malformed fit: not a view to align from
        return RoverView.blind(o.rover, f"observation rejected: {error}")
