"""The mission's pictures, drawn from its LCM log (lcm-logger): a top-down map of both rovers, the
beams, the structure and the storage over the whole mission (SIM_TRUTH); the follower-side wrench
of both rovers with the mission's steps shaded; and the state machine's timeline
(RCC_SUPERVISOR_STATE)."""

from __future__ import annotations

import math
from pathlib import Path

import rcc

from ..commands.log import read_log
from ..log_gaps import find_gaps
from ..log_series import RoverSeries

STATES = ["BEGIN", "SEARCH", "COARSE", "FINE", "ALIGNED", "FAILED", "SEATED", "NOT_SEATED"]


def _collect(log_path: str):
    chassis = {"srr/chassis": [], "srr2k/chassis": []}
    beams: dict[str, list] = {}
    series = RoverSeries()
    events = []
    states = []
    for channel, message, _stamp in read_log(log_path):
        events.append((channel, message))
        series.add(message)
        if isinstance(message, rcc.sim_truth_t):
            for i, name in enumerate(message.body_names):
                p = message.position_m[i]
                if name in chassis:
                    chassis[name].append((p[0], p[1]))
                elif name.startswith("beam"):
                    beams.setdefault(name.split("/")[0], []).append((message.utime * 1e-6, name, p[0], p[1],
                                                                     message.quaternion_wxyz[i]))
        elif isinstance(message, rcc.supervisor_state_t):
            states.append((message.utime * 1e-6, message.mission_step, message.fsm_state))
    series.break_at_gaps(find_gaps(events))
    return chassis, beams, series.wrench, states


def mission_figures(log_path: str, out_dir: Path, world: dict, steps: list[dict]) -> list[Path]:
    """The three pictures of a mission's log into out_dir: map_topdown.png, wrench_phases.png and
    state_timeline.png."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    chassis, beams, wrench, states = _collect(log_path)
    return [_map(plt, out_dir, world, chassis, beams), _wrench(plt, out_dir, wrench, steps),
            _timeline(plt, out_dir, states, steps)]


def _save(plt, fig, path: Path) -> Path:
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def _map(plt, out_dir: Path, world: dict, chassis: dict, beams: dict) -> Path:
    """Top-down: both rovers' paths, the beams every 150th sample (the last in black), the structure."""
    beam_length = world["beam"]["length_m"]
    fig, ax = plt.subplots(figsize=(11, 4.5))
    s = world["structure"]
    half = s["side_m"] / 2.0
    cx, cy = s["x_m"], s["y_m"]
    for (x0, y0, x1, y1) in ((cx - half, cy - beam_length / 2, cx - half, cy + beam_length / 2),
                             (cx + half, cy - beam_length / 2, cx + half, cy + beam_length / 2),
                             (cx - beam_length / 2, cy - half, cx + beam_length / 2, cy - half),
                             (cx - beam_length / 2, cy + half, cx + beam_length / 2, cy + half)):
        ax.plot([x0, x1], [y0, y1], color="saddlebrown", lw=4, label="structure" if x0 == cx - half and y0 < cy else None)
    colours = {"srr/chassis": "tab:blue", "srr2k/chassis": "tab:red"}
    for name, points in chassis.items():
        if points:
            xs, ys = zip(*points)
            ax.plot(xs, ys, color=colours[name], lw=1.2, label=f"{name.split('/')[0].upper()} chassis")
            ax.plot(xs[-1], ys[-1], "o", color=colours[name])
    for beam, samples in beams.items():
        for k, (t, name, x, y, q) in enumerate(samples):
            if k not in (0, len(samples) - 1) and k % 150:
                continue
            w, qx, qy, qz = q
            yaw = math.atan2(2 * (w * qz + qx * qy), 1 - 2 * (qy * qy + qz * qz))
            dx, dy = -math.sin(yaw) * beam_length / 2, math.cos(yaw) * beam_length / 2
            style = "-"
            ax.plot([x - dx, x + dx], [y - dy, y + dy], style, color="0.2" if k == len(samples) - 1 else "0.75", lw=1.5)
    ax.set_aspect("equal")
    ax.set_xlabel("world x (m)")
    ax.set_ylabel("world y (m)")
    ax.set_title("top-down: rover paths, beams (grey: every 15 s, black: last), structure (brown)")
    ax.legend(loc="upper left", fontsize=8)
    return _save(plt, fig, out_dir / "map_topdown.png")


def _wrench(plt, out_dir: Path, wrench: dict, steps: list[dict]) -> Path:
    """Both rovers' T_Z and F_Y over the mission, its steps shaded."""
    fig, axes = plt.subplots(2, 1, figsize=(11, 6), sharex=True)
    for rover, colour in (("srr", "tab:blue"), ("srr2k", "tab:red")):
        t, tz, fy = wrench[rover]
        axes[0].plot(t, tz, lw=0.5, color=colour, label=rover.upper())
        axes[1].plot(t, fy, lw=0.5, color=colour, label=rover.upper())
    palette = ["#f0f0ff", "#fff0f0", "#f0fff0", "#fffff0", "#f0ffff", "#fff0ff"]
    for k, step in enumerate(steps):
        start, end = step.get("start_utime", 0) * 1e-6, step.get("end_utime", step.get("start_utime", 0)) * 1e-6
        for axis in axes:
            axis.axvspan(start, end, color=palette[k % len(palette)], zorder=0)
        axes[0].text(start, axes[0].get_ylim()[1] if axes[0].lines else 0, step["step"], fontsize=7, va="top")
    axes[0].set_ylabel("T_Z (N·m)")
    axes[1].set_ylabel("F_Y (N)")
    axes[1].set_xlabel("simulated time (s)")
    axes[0].legend(fontsize=8)
    axes[0].set_title("wrist wrench with the mission's steps shaded")
    return _save(plt, fig, out_dir / "wrench_phases.png")


def _timeline(plt, out_dir: Path, states: list, steps: list[dict]) -> Path:
    """The state machine's states (RCC_SUPERVISOR_STATE) over simulated time, the steps marked."""
    fig, ax = plt.subplots(figsize=(11, 3.5))
    if states:
        t = [s_[0] for s_ in states]
        level = [STATES.index(s_[2]) if s_[2] in STATES else -1 for s_ in states]
        ax.step(t, level, where="post", color="tab:purple")
        ax.plot(t, level, "o", ms=3, color="tab:purple")
        for step in steps:
            ax.axvline(step.get("start_utime", 0) * 1e-6, color="0.8", lw=0.8)
            ax.text(step.get("start_utime", 0) * 1e-6, len(STATES) - 0.5, step["step"], fontsize=7, rotation=90, va="top")
    ax.set_yticks(range(len(STATES)), STATES)
    ax.set_xlabel("simulated time (s)")
    ax.set_title("supervisor decisions (RCC_SUPERVISOR_STATE)")
    return _save(plt, fig, out_dir / "state_timeline.png")
