"""Analogues of the paper's Figures 5-8 from the recorded status series (matplotlib, PNG), in the
rovers' colours of figure_style.py (the follower SRR2K, the leader SRR)."""

from __future__ import annotations

from pathlib import Path

from .. import figure_style as style
from .beam_carry import FOLLOWER, LEADER


def _relative_time(series):
    t = series.arrays()["time_s"]
    return t - t[0] if len(t) else t


def _plot(path: Path, title: str, ylabel: str, curves) -> Path:
    """curves: (time_s, values, line style, rover, label) each."""
    plt = style.pyplot()
    figure, axes = plt.subplots(figsize=(8, 4.5), layout="constrained")
    for time_s, values, line, rover, label in curves:
        axes.plot(time_s, values, line, color=style.rover_colour(rover), label=label, linewidth=1.2)
    axes.set_title(title)
    axes.set_xlabel("time since the command (s)")
    axes.set_ylabel(ylabel)
    axes.grid(True, alpha=0.3)
    axes.legend()
    return style.save(plt, figure, path)


def _profile_figures(series: dict, out_dir: Path, distance_cm: int, motion: str, quantity: str,
                     ylabel: str, figure_numbers: tuple[int, int], stems: tuple[str, str]) -> list[Path]:
    """The paper's pair of figures for one motion: the follower's wrench with and without
    velocity control, and the commanded velocities with control."""
    out_dir.mkdir(parents=True, exist_ok=True)
    if "velocity_control" not in series:
        return []  # a run of the uncontrolled conditions only (--conditions): nothing to compare
    controlled = series["velocity_control"][(distance_cm, 0)]
    curves = [(_relative_time(controlled[FOLLOWER]), getattr(controlled[FOLLOWER], quantity), "-", FOLLOWER,
               "velocity control, 2 s delay")]
    if "no_control_no_delay" in series:
        baseline = series["no_control_no_delay"][(distance_cm, 0)]
        curves.append((_relative_time(baseline[FOLLOWER]), getattr(baseline[FOLLOWER], quantity), ":", FOLLOWER,
                       "no control, no delay"))
    wrench_figure, velocity_figure_number = figure_numbers
    paths = [_plot(out_dir / f"{stems[0]}.png",
                   f"Fig. {wrench_figure} analogue: {ylabel.split(' (')[0]}, {distance_cm} cm {motion}"
                   + (" (follower on the right)" if motion == "crab" else ""), ylabel, curves)]
    paths.append(velocity_figure(controlled, out_dir / f"{stems[1]}.png",
                                 f"Fig. {velocity_figure_number} analogue: velocity, {distance_cm} cm {motion} "
                                 "with velocity control"))
    return paths


def velocity_figure(run_series: dict, path: Path, title: str) -> Path:
    """Commanded speeds of the follower and the leader during one motion (Figs. 7 and 8)."""
    return _plot(path, title, "commanded speed (cm/s)", [
        (_relative_time(run_series[rover]), [v * 100 for v in run_series[rover].commanded_velocity_mps],
         line, rover, label)
        for rover, line, label in ((FOLLOWER, "-", "follower (SRR2K)"), (LEADER, "--", "leader (SRR)"))])


def table1_figures(series: dict, out_dir: Path, distance_cm: int = 300) -> list[Path]:
    """Figures 5 (torque with vs without control) and 7 (velocity profile) of a drive."""
    return _profile_figures(series, out_dir, distance_cm, "drive", "torque_z_nm", "follower T_Z (N·m)", (5, 7),
                            ("figure5_torque_drive", "figure7_velocity_drive"))


def table2_figures(series: dict, out_dir: Path, distance_cm: int = -80) -> list[Path]:
    """Figures 6 (lateral force with vs without control) and 8 (velocity profile) of a crab."""
    return _profile_figures(series, out_dir, distance_cm, "crab", "force_y_n", "follower F_Y (N)", (6, 8),
                            ("figure6_force_crab", "figure8_velocity_crab"))
