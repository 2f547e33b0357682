"""The formation campaign's figures per condition (experiments/formation_trials.py): the peaks of
the 20-sample averages on each wrist and the formation error at the end (SIM_TRUTH, the change
since the references' capture; grippers, and chassis beside them), over the trials that ran; and
the mission's transport peak of the leader's |T_Z|."""

from __future__ import annotations

import math

import numpy as np


def formation_summary(valid: list[dict]) -> dict:
    """Per-condition entries for the rows of one condition (outcome ok or failure); {} when the
    rows carry no peaks (another experiment)."""
    peaks = [r["statistics"].get("peak_torque_z_nm") for r in valid if r.get("statistics")]
    if not peaks or any(p is None for p in peaks):
        return {}
    tz = np.array(peaks, dtype=float)
    fy = np.array([r["statistics"]["peak_force_y_n"] for r in valid], dtype=float)
    along = np.array([r["formation_error_along_m"] for r in valid], dtype=float)
    lateral = np.array([r["formation_error_lateral_m"] for r in valid], dtype=float)
    magnitude = np.hypot(along, lateral)
    chassis = np.array([r["statistics"].get("chassis_error_m", [math.nan, math.nan]) for r in valid], dtype=float)
    yaw_deg = np.degrees(np.abs([r["statistics"].get("gyro_yaw_change_rad", [math.nan, math.nan]) for r in valid]))
    reported = np.isfinite(yaw_deg).any()  # a store from before the trials reported it: no
    return {"gyro_yaw_change_median_abs_deg": float(np.nanmedian(yaw_deg)) if reported else math.nan,
            "gyro_yaw_change_max_abs_deg": float(np.nanmax(yaw_deg)) if reported else math.nan,
            "peak_torque_z_max_nm": float(np.nanmax(tz)), "peak_torque_z_leader_median_nm": float(np.nanmedian(tz[:, 0])),
            "peak_force_y_max_n": float(np.nanmax(fy)),
            "formation_error_median_m": float(np.nanmedian(magnitude)), "formation_error_max_m": float(np.nanmax(magnitude)),
            "spacing_error_median_abs_m": float(np.nanmedian(np.abs(lateral))),
            "chassis_lateral_median_abs_m": float(np.nanmedian(np.abs(chassis[:, 1])))}


def transport_summary(valid: list[dict]) -> dict:
    """The mission's transport: the leader's largest |T_Z| of its averaged wrench over the trials
    that reached it (the executive's motion results, mission/runner.py); {} for other experiments."""
    leader = np.array([r["statistics"]["transport_leader_peak_torque_z_nm"] for r in valid
                       if (r.get("statistics") or {}).get("transport_leader_peak_torque_z_nm") is not None], dtype=float)
    if not len(leader):
        return {}
    return {"transport_trials": int(len(leader)), "transport_leader_peak_torque_z_max_nm": float(leader.max()),
            "transport_leader_peak_torque_z_median_nm": float(np.median(leader))}


def format_formation(s: dict, indent: str) -> list[str]:
    if "transport_trials" in s:
        return [f"{indent}transport ({s['transport_trials']} trials): the leader's peak |T_Z| largest "
                f"{s['transport_leader_peak_torque_z_max_nm']:.2f} N·m, median "
                f"{s['transport_leader_peak_torque_z_median_nm']:.2f}"]
    if "peak_torque_z_max_nm" not in s:
        return []
    return [f"{indent}peaks (20-sample averages): |T_Z| largest {s['peak_torque_z_max_nm']:.2f} N·m "
            f"(leader's median {s['peak_torque_z_leader_median_nm']:.2f}), |F_Y| largest {s['peak_force_y_max_n']:.1f} N",
            f"{indent}formation error since capture (grippers): |error| median {s['formation_error_median_m'] * 1000:.2f}, "
            f"largest {s['formation_error_max_m'] * 1000:.2f} mm; |spacing| median {s['spacing_error_median_abs_m'] * 1000:.2f} mm; "
            f"chassis |lateral| median {s['chassis_lateral_median_abs_m'] * 1000:.2f} mm"] + _heading_line(s, indent)


def _heading_line(s: dict, indent: str) -> list[str]:
    if not math.isfinite(s.get("gyro_yaw_change_max_abs_deg", math.nan)):
        return []  # a store from before the trials reported it
    return [f"{indent}each chassis' heading change over the motions (gyro): |Δψ| median "
            f"{s['gyro_yaw_change_median_abs_deg']:.3f}°, largest {s['gyro_yaw_change_max_abs_deg']:.3f}°"]
