"""Records the rovers' per-tick status (RCC_ROVER_STATUS_*) from LCM into arrays, for the
experiments' statistics checks and figures. Runs on the link's LCM instance: call
`link.spin()`/waits as usual and the recorder fills up."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

import rcc

from . import _channels as channels

ROVERS = ("srr", "srr2k")
STATUS_CHANNELS = {"srr": channels.RCC_ROVER_STATUS_SRR, "srr2k": channels.RCC_ROVER_STATUS_SRR2K}


@dataclass
class RoverSeries:
    """One rover's status ticks, in arrival order."""

    time_s: list[float] = field(default_factory=list)
    role: list[int] = field(default_factory=list)
    mode: list[int] = field(default_factory=list)
    commanded_velocity_mps: list[float] = field(default_factory=list)
    actual_velocity_mps: list[float] = field(default_factory=list)
    base_velocity_mps: list[float] = field(default_factory=list)
    torque_z_nm: list[float] = field(default_factory=list)
    force_y_n: list[float] = field(default_factory=list)
    pi_error: list[float] = field(default_factory=list)
    tripped: list[bool] = field(default_factory=list)

    def append(self, status: rcc.rover_status_t) -> None:
        self.time_s.append(status.utime * 1e-6)
        self.role.append(status.role)
        self.mode.append(status.mode)
        self.commanded_velocity_mps.append(status.commanded_velocity_mps)
        self.actual_velocity_mps.append(status.actual_velocity_mps)
        self.base_velocity_mps.append(status.base_velocity_mps)
        self.torque_z_nm.append(status.avg_torque_nm[2])
        self.force_y_n.append(status.avg_force_n[1])
        self.pi_error.append(status.pi_error)
        self.tripped.append(status.safety_state == rcc.rover_status_t.SAFETY_TRIPPED)

    def arrays(self) -> dict[str, np.ndarray]:
        return {name: np.asarray(values) for name, values in self.__dict__.items()}


class StatusRecorder:
    """Keeps only authentic status messages newer than the last on their channel (`inbox`,
    inbox.py: the executive's mac and wall_utime); anything else is dropped and counted there."""

    def __init__(self, lc, inbox, queue_capacity: int = 100_000):
        self.lc = lc
        self.inbox = inbox
        self.series = {rover: RoverSeries() for rover in ROVERS}
        self.decode_errors = 0
        self._raw: dict[str, list[bytes]] = {rover: [] for rover in ROVERS}
        self._subscriptions = []
        for rover, channel in STATUS_CHANNELS.items():
            subscription = lc.subscribe(channel, self._handler(rover))
            subscription.set_queue_capacity(queue_capacity)
            self._subscriptions.append(subscription)

    def _handler(self, rover):
        # Only the bytes are kept on arrival (thousands of ticks per wall second in --fast, while
        # this process also echoes the lockstep's heartbeats); take() decodes them.
        def handle(channel, data):
            if self.inbox.check(channel, rcc.rover_status_t, data, fresh=True):
                self._raw[rover].append(data)
        return handle

    def _decode_pending(self) -> None:
        for rover, pending in self._raw.items():
            for data in pending:
                try:
                    self.series[rover].append(rcc.rover_status_t.decode(data))
                except Exception:  # never let a bad message take the supervisor down
                    self.decode_errors += 1
            pending.clear()

    def take(self) -> dict[str, RoverSeries]:
        """The series recorded so far, in arrival order; the recorder starts afresh."""
        self._decode_pending()
        taken, self.series = self.series, {rover: RoverSeries() for rover in ROVERS}
        return taken

    def close(self) -> None:
        for subscription in self._subscriptions:
            self.lc.unsubscribe(subscription)
        self._subscriptions = []
