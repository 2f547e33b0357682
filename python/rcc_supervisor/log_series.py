"""Per-rover time series from an LCM log's decoded messages, for plots: the wrist wrench (T_Z and
F_Y of every F/T sample, RCC_WRENCH_*) and the velocity along the motion (commanded and odometry,
RCC_ROVER_STATUS_*), against simulated time. break_at_gaps() puts a NaN after every sample that a
gap of the log follows (log_gaps.py), so a plotted line breaks there instead of bridging data the
log lacks. Units: s, N·m, N, cm/s."""

from __future__ import annotations

import rcc

from .log_gaps import break_indices

ROVERS = ("srr", "srr2k")
_CHANNEL_SUFFIX = {"srr": "SRR", "srr2k": "SRR2K"}


class RoverSeries:
    def __init__(self) -> None:
        self.wrench = {r: ([], [], []) for r in ROVERS}     # time_s, torque_z_nm, force_y_n
        self.velocity = {r: ([], [], []) for r in ROVERS}   # time_s, commanded_cmps, odometry_cmps

    def add(self, message) -> None:
        if isinstance(message, rcc.wrench_t) and message.rover in self.wrench:
            t, tz, fy = self.wrench[message.rover]
            for i in range(message.n_samples):
                t.append(message.sample_utime[i] * 1e-6)
                tz.append(message.torque_nm[i][2])
                fy.append(message.force_n[i][1])
        elif isinstance(message, rcc.rover_status_t) and message.rover in self.velocity:
            t, commanded, odometry = self.velocity[message.rover]
            t.append(message.utime * 1e-6)
            commanded.append(message.commanded_velocity_mps * 100)
            odometry.append(message.actual_velocity_mps * 100)

    def break_at_gaps(self, gaps: dict) -> None:
        """`gaps`: log_gaps.find_gaps() of the same log."""
        for rover in ROVERS:
            _break_lines(self.wrench[rover], gaps.get(f"RCC_WRENCH_{_CHANNEL_SUFFIX[rover]}"))
            _break_lines(self.velocity[rover], gaps.get(f"RCC_ROVER_STATUS_{_CHANNEL_SUFFIX[rover]}"))


def _break_lines(series: tuple[list, ...], gap_report) -> None:
    t = series[0]
    for i in reversed(break_indices([round(x * 1e6) for x in t], gap_report)):
        for column in series:
            column.insert(i + 1, float("nan"))
