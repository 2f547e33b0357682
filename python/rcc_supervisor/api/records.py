"""What a Team hands back to a script: each rover's per-tick status and its wrist wrench as numpy
arrays (pandas DataFrames with the [pandas] extra), and an observation as a plain record.

Units and frames are the messages' (lcm_types/rover_status_t.lcm, wrench_t.lcm,
fiducial_observation_t.lcm): SI, the wrench on the gripper in the wrist sensor's frame (x forward,
y left, z up when the arm is level), observations in the rover frame at the rover's grasp point.
Times are simulated seconds since the executive started (utime / 1e6).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

import rcc

from .. import _channels as channels

ROVERS = ("srr", "srr2k")
STATUS_CHANNELS = {"srr": channels.RCC_ROVER_STATUS_SRR, "srr2k": channels.RCC_ROVER_STATUS_SRR2K}
WRENCH_CHANNELS = {"srr": channels.RCC_WRENCH_SRR, "srr2k": channels.RCC_WRENCH_SRR2K}
MODE_NAMES = {getattr(rcc.rover_status_t, n): n.removeprefix("MODE_").lower()
              for n in dir(rcc.rover_status_t) if n.startswith("MODE_")}


@dataclass(frozen=True)
class Wrench:
    """One rover's wrist samples, at the F/T rate: time_s (n,), force_n (n, 3), torque_nm (n, 3)."""

    rover: str
    time_s: np.ndarray
    force_n: np.ndarray
    torque_nm: np.ndarray

    def dataframe(self):
        """The samples as a pandas DataFrame (columns time_s, force_x_n ... torque_z_nm); without
        pandas a ModuleNotFoundError naming the [pandas] extra."""
        pd = _pandas("Wrench.dataframe")

        columns = {"time_s": self.time_s}
        for name, values, unit in (("force", self.force_n, "n"), ("torque", self.torque_nm, "nm")):
            for axis, column in zip("xyz", values.T):
                columns[f"{name}_{axis}_{unit}"] = column
        return pd.DataFrame(columns)


@dataclass(frozen=True)
class Observation:
    """One rover's stereo fit of the fiducials (NaN pose fields when not visible)."""

    rover: str
    valid: bool
    reason: str
    range_x_m: float
    lateral_y_m: float
    heading_rad: float
    residual_m: float
    n_points: int
    message: rcc.fiducial_observation_t = field(repr=False)

    @classmethod
    def of(cls, o: rcc.fiducial_observation_t) -> Observation:
        pose = (o.range_x_m, o.lateral_y_m, o.heading_rad, o.residual_m) if o.valid else (math.nan,) * 4
        return cls(o.rover, bool(o.valid), o.reason, *map(float, pose), int(o.n_points), o)


def _pandas(call: str):
    """The pandas module, or a ModuleNotFoundError that says which extra installs it."""
    try:
        import pandas
    except ModuleNotFoundError as missing:
        raise ModuleNotFoundError(f"{call} needs the [pandas] extra (pandas is not installed): "
                                  "pip install 'rcc-supervisor[pandas]'", name="pandas") from missing
    return pandas


def _keep_bytes(store: list[bytes]):
    def handle(_channel: str, data: bytes) -> None:
        store.append(data)
    return handle


class Recorder:
    """Every status tick and wrench sample of both rovers since the Team opened: the bytes are kept
    on arrival (thousands a wall second in --fast) and, when asked for, checked by the link's inbox
    (the executive's mac: inbox.py) and decoded; a message that fails is counted there (and in
    decode_errors), never raised. Freshness is not checked here: the link's other readers take the
    same channels live, and a batch read later would find their newest wall clock ahead of it."""

    def __init__(self, lc, inbox, queue_capacity: int = 100_000):
        self.lc = lc
        self.inbox = inbox
        self.decode_errors = 0
        self._pending = {(kind, r): [] for kind in ("status", "wrench") for r in ROVERS}
        self._status = {r: [] for r in ROVERS}
        self._wrench = {r: [] for r in ROVERS}
        self._subscriptions = []
        for kind, table in (("status", STATUS_CHANNELS), ("wrench", WRENCH_CHANNELS)):
            for rover, channel in table.items():
                subscription = lc.subscribe(channel, _keep_bytes(self._pending[(kind, rover)]))
                subscription.set_queue_capacity(queue_capacity)
                self._subscriptions.append(subscription)

    def _decode(self) -> None:
        for (kind, rover), pending in self._pending.items():
            message_type, into = ((rcc.rover_status_t, self._status) if kind == "status"
                                  else (rcc.wrench_t, self._wrench))
            channel = (STATUS_CHANNELS if kind == "status" else WRENCH_CHANNELS)[rover]
            for data in pending:
                message = self.inbox.open(channel, message_type, data)
                if message is None:  # malformed or forged: counted by the inbox
                    self.decode_errors += 1
                else:
                    into[rover].append(message)
            pending.clear()

    def clear(self) -> None:
        """Forget what was recorded so far."""
        self._decode()
        for store in (*self._status.values(), *self._wrench.values()):
            store.clear()

    def status(self, rover: str) -> dict[str, np.ndarray]:
        """One rover's ticks: time_s, tick, mode (rover_status_t.MODE_*), role, base, commanded and
        actual velocity (m/s), pi_error, force_n (n, 3), torque_nm (n, 3), odometry_m, tripped."""
        self._decode()
        ticks = self._status[_rover(rover)]
        return {
            "time_s": np.array([s.utime * 1e-6 for s in ticks]),
            "tick": np.array([s.tick for s in ticks], dtype=np.int64),
            "mode": np.array([s.mode for s in ticks], dtype=np.int8),
            "role": np.array([s.role for s in ticks], dtype=np.int8),
            "base_velocity_mps": np.array([s.base_velocity_mps for s in ticks]),
            "commanded_velocity_mps": np.array([s.commanded_velocity_mps for s in ticks]),
            "actual_velocity_mps": np.array([s.actual_velocity_mps for s in ticks]),
            "pi_error": np.array([s.pi_error for s in ticks]),
            "force_n": np.array([s.avg_force_n for s in ticks]).reshape(-1, 3),
            "torque_nm": np.array([s.avg_torque_nm for s in ticks]).reshape(-1, 3),
            "odometry_m": np.array([s.odometry_m for s in ticks]),
            "tripped": np.array([s.safety_state == rcc.rover_status_t.SAFETY_TRIPPED for s in ticks], dtype=bool),
        }

    def wrench(self, rover: str) -> Wrench:
        self._decode()
        messages = self._wrench[_rover(rover)]
        times = [t * 1e-6 for m in messages for t in m.sample_utime]
        force = [f for m in messages for f in m.force_n]
        torque = [t for m in messages for t in m.torque_nm]
        return Wrench(rover, np.array(times), np.array(force).reshape(-1, 3), np.array(torque).reshape(-1, 3))

    def close(self) -> None:
        for subscription in self._subscriptions:
            self.lc.unsubscribe(subscription)
        self._subscriptions = []


def _rover(name: str) -> str:
    if name not in ROVERS:
        raise ValueError(f"unknown rover {name!r}: one of {', '.join(ROVERS)}")
    return name


def status_dataframe(arrays: dict[str, np.ndarray]):
    """Team.status(rover) as a pandas DataFrame (3-vectors split into _x, _y, _z columns, mode by
    name); without pandas a ModuleNotFoundError naming the [pandas] extra."""
    pd = _pandas("Team.status_frame")

    columns = {}
    for name, values in arrays.items():
        if values.ndim == 2:
            stem, unit = name.rsplit("_", 1)
            columns.update({f"{stem}_{axis}_{unit}": values[:, i] for i, axis in enumerate("xyz")})
        elif name == "mode":
            columns[name] = [MODE_NAMES.get(int(m), str(m)) for m in values]
        else:
            columns[name] = values
    return pd.DataFrame(columns)
