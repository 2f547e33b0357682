"""The peaks of the wrist wrench over a mission's steps: per step and rover, the largest |T_Z| and
|F_Y| of the 20-sample averages the control law reads (RCC_ROVER_STATUS_*), and the leader's
largest |T_Z| (the rover whose status says it led at that tick)."""

from __future__ import annotations

import numpy as np

import rcc

LEADER_ROLE = rcc.rover_status_t.ROLE_LEADER


def step_peaks(series: dict, steps: list[dict], step: str) -> dict | None:
    """Peaks over the simulated span of `step` (its start_utime to end_utime, µs), or None if the
    mission never ran it or no status fell in it."""
    span = next((s for s in steps if s.get("step") == step and "end_utime" in s), None)
    if span is None:
        return None
    start_s, end_s = span["start_utime"] * 1e-6, span["end_utime"] * 1e-6
    torque, force, leader_torque = {}, {}, 0.0
    for rover, rover_series in series.items():
        a = rover_series.arrays()
        if len(a["time_s"]) == 0:
            return None
        inside = (a["time_s"] >= start_s) & (a["time_s"] <= end_s)
        if not inside.any():
            return None
        tz, fy = np.abs(a["torque_z_nm"][inside]), np.abs(a["force_y_n"][inside])
        torque[rover], force[rover] = float(tz.max()), float(fy.max())
        led = a["role"][inside] == LEADER_ROLE
        if led.any():
            leader_torque = max(leader_torque, float(tz[led].max()))
    return {"peak_torque_z_nm": torque, "peak_force_y_n": force, "leader_peak_torque_z_nm": leader_torque}
