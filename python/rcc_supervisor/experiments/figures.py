"""Analogues of the paper's Figures 5-8 from the recorded status series (matplotlib, PNG)."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from .transport import FOLLOWER, LEADER  # noqa: E402


def _relative_time(series):
    t = series.arrays()["time_s"]
    return t - t[0] if len(t) else t


def _plot(path: Path, title: str, ylabel: str, curves) -> Path:
    figure, axes = plt.subplots(figsize=(8, 4.5))
    for time_s, values, style, label in curves:
        axes.plot(time_s, values, style, label=label, linewidth=1.2)
    axes.set_title(title)
    axes.set_xlabel("time since the command (s)")
    axes.set_ylabel(ylabel)
    axes.grid(True, alpha=0.3)
    axes.legend()
    figure.tight_layout()
    figure.savefig(path, dpi=110)
    plt.close(figure)
    return path


def table1_figures(series: dict, out_dir: Path, distance_cm: int = 300) -> list[Path]:
    out_dir.mkdir(parents=True, exist_ok=True)
    controlled = series["velocity_control"][(distance_cm, 0)]
    baseline = series["no_control_no_delay"][(distance_cm, 0)]
    paths = [_plot(out_dir / "figure5_torque_drive.png",
                   f"Fig. 5 analogue: follower torque, {distance_cm} cm drive", "T_Z (N·m)", [
                       (_relative_time(controlled[FOLLOWER]), controlled[FOLLOWER].torque_z_nm, "-",
                        "velocity control, 2 s delay"),
                       (_relative_time(baseline[FOLLOWER]), baseline[FOLLOWER].torque_z_nm, ":",
                        "no control, no delay")])]
    paths.append(_plot(out_dir / "figure7_velocity_drive.png",
                       f"Fig. 7 analogue: velocity, {distance_cm} cm drive with velocity control",
                       "commanded velocity (cm/s)", [
                           (_relative_time(controlled[FOLLOWER]),
                            [v * 100 for v in controlled[FOLLOWER].commanded_velocity_mps], "-", "follower (SRR2K)"),
                           (_relative_time(controlled[LEADER]),
                            [v * 100 for v in controlled[LEADER].commanded_velocity_mps], "--", "leader (SRR)")]))
    return paths


def table2_figures(series: dict, out_dir: Path, distance_cm: int = -80) -> list[Path]:
    out_dir.mkdir(parents=True, exist_ok=True)
    controlled = series["velocity_control"][(distance_cm, 0)]
    baseline = series["no_control_no_delay"][(distance_cm, 0)]
    paths = [_plot(out_dir / "figure6_force_crab.png",
                   f"Fig. 6 analogue: follower lateral force, {distance_cm} cm crab (follower on the right)",
                   "F_Y (N)", [
                       (_relative_time(controlled[FOLLOWER]), controlled[FOLLOWER].force_y_n, "-",
                        "velocity control, 2 s delay"),
                       (_relative_time(baseline[FOLLOWER]), baseline[FOLLOWER].force_y_n, ":",
                        "no control, no delay")])]
    paths.append(_plot(out_dir / "figure8_velocity_crab.png",
                       f"Fig. 8 analogue: velocity, {distance_cm} cm crab with velocity control",
                       "commanded speed (cm/s)", [
                           (_relative_time(controlled[FOLLOWER]),
                            [v * 100 for v in controlled[FOLLOWER].commanded_velocity_mps], "-", "follower (SRR2K)"),
                           (_relative_time(controlled[LEADER]),
                            [v * 100 for v in controlled[LEADER].commanded_velocity_mps], "--", "leader (SRR)")]))
    return paths
