"""The mission's pictures, drawn from its LCM log (lcm-logger): a top-down map of both rovers, the
beams, the structure and the storage over the whole mission (SIM_TRUTH), framed on what the run
covered; both rovers' wrist wrench, T_Z and F_Y on axes of their own, with the mission's steps
shaded and named in a legend; and the state machine's timeline (RCC_SUPERVISOR_STATE), the steps
shaded the same way. Colours and layout: figure_style.py."""

from __future__ import annotations

import math
from pathlib import Path

import rcc

from .. import figure_style as style
from ..log_gaps import find_gaps
from ..log_series import RoverSeries
from ..viewers.run_log import RunLog

MAP_WIDTH_IN = 8.0   # the map's axes, inches
# The timeline's rows, bottom up; a state not listed gets a row of its own above them.
STATES = ["BEGIN", "SEARCH", "COARSE", "FINE", "ALIGNED", "FAILED", "SEATED", "NOT_SEATED", "END"]


def _collect(log: RunLog):
    chassis = {"srr/chassis": [], "srr2k/chassis": []}
    beams: dict[str, list] = {}
    series = RoverSeries()
    events = [(e.channel, e.message) for e in log.events]
    states = []
    for channel, message in events:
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


def mission_figures(log, out_dir: Path, world: dict, steps: list[dict]) -> list[Path]:
    """The three pictures of a mission's log (its path, or the RunLog read from it) into out_dir:
    map_topdown.png, wrench_phases.png and state_timeline.png."""
    plt = style.pyplot()
    chassis, beams, wrench, states = _collect(log if isinstance(log, RunLog) else RunLog.load(log))
    return [_map(plt, out_dir, world, chassis, beams), _wrench(plt, out_dir, wrench, steps),
            _timeline(plt, out_dir, states, steps)]


def _structure_walls(world: dict) -> list[tuple[float, float, float, float]]:
    s, length = world["structure"], world["beam"]["length_m"]
    half, cx, cy = s["side_m"] / 2.0, s["x_m"], s["y_m"]
    return [(cx - half, cy - length / 2, cx - half, cy + length / 2), (cx + half, cy - length / 2, cx + half, cy + length / 2),
            (cx - length / 2, cy - half, cx + length / 2, cy - half), (cx - length / 2, cy + half, cx + length / 2, cy + half)]


def _beam_segment(x: float, y: float, q, length_m: float) -> tuple[list[float], list[float]]:
    w, qx, qy, qz = q
    yaw = math.atan2(2 * (w * qz + qx * qy), 1 - 2 * (qy * qy + qz * qz))
    dx, dy = -math.sin(yaw) * length_m / 2, math.cos(yaw) * length_m / 2
    return [x - dx, x + dx], [y - dy, y + dy]


def _map_lines(world: dict, chassis: dict, beams: dict) -> list[tuple[list, list, dict]]:
    """(xs, ys, plot options) of every line of the map: the structure's walls, the beams every
    150th truth sample and at the end, each rover's path, where it started (open) and ended."""
    lines = [([x0, x1], [y0, y1], {"color": "saddlebrown", "lw": 4, "label": "structure" if k == 0 else None})
             for k, (x0, y0, x1, y1) in enumerate(_structure_walls(world))]
    for samples in beams.values():
        for k, (_t, _name, x, y, q) in enumerate(samples):
            last = k == len(samples) - 1
            if k == 0 or last or k % 150 == 0:
                bx, by = _beam_segment(x, y, q, world["beam"]["length_m"])
                lines.append((bx, by, {"color": "0.15" if last else "0.75", "lw": 1.5, "zorder": 2 if last else 1}))
    lines += [([], [], {"color": "0.75", "lw": 1.5, "label": "beams, every 150th truth sample"}),
              ([], [], {"color": "0.15", "lw": 1.5, "label": "beams at the end"})]
    for name, points in chassis.items():
        rover = name.split("/")[0]
        if points:
            px, py = (list(v) for v in zip(*points))
            colour, label = style.rover_colour(rover), style.ROVER_LABELS[rover]
            lines.append((px, py, {"color": colour, "lw": 1.2, "label": f"{label} chassis path"}))
            lines.append((px[:1], py[:1], {"color": colour, "marker": "o", "mfc": "white", "ls": "",
                                           "label": f"{label} at the start"}))
            lines.append((px[-1:], py[-1:], {"color": colour, "marker": "o", "ls": "", "label": f"{label} at the end"}))
    return lines


def _map(plt, out_dir: Path, world: dict, chassis: dict, beams: dict) -> Path:
    """Top-down: the lines of _map_lines, framed on all of them with a 0.4 m margin, on axes of
    MAP_WIDTH_IN whose height follows the framed area (equal scales), in a figure sized around
    them: room for the labels on the left and below, the title above, the legend on the right."""
    lines = _map_lines(world, chassis, beams)
    xs = [x for line in lines for x in line[0]]
    ys = [y for line in lines for y in line[1]]
    margin = 0.4
    (x0, x1), (y0, y1) = (min(xs) - margin, max(xs) + margin), (min(ys) - margin, max(ys) + margin)
    width_in = MAP_WIDTH_IN
    height_in = width_in * (y1 - y0) / (x1 - x0)
    left_in, right_in, bottom_in, top_in = 0.9, 2.7, 0.6, 0.45
    figure_w, figure_h = left_in + width_in + right_in, bottom_in + max(height_in, 1.9) + top_in
    fig = plt.figure(figsize=(figure_w, figure_h))
    ax = fig.add_axes((left_in / figure_w, bottom_in / figure_h, width_in / figure_w, height_in / figure_h))
    for lx, ly, options in lines:
        ax.plot(lx, ly, **options)
    ax.set_xlim(x0, x1)
    ax.set_ylim(y0, y1)
    ax.set_aspect("equal")
    ax.set_xlabel("world x (m)")
    ax.set_ylabel("world y (m)")
    ax.set_title("top-down view of the mission (SIM_TRUTH)")
    ax.legend(loc="upper left", bbox_to_anchor=(1.02, 1.0), fontsize=8, frameon=False, borderaxespad=0.0)
    return style.save(plt, fig, out_dir / "map_topdown.png")


def _wrench(plt, out_dir: Path, wrench: dict, steps: list[dict]) -> Path:
    """Both rovers' T_Z (N·m) and F_Y (N) over the mission on axes of their own, the steps shaded."""
    fig, axes = plt.subplots(2, 1, figsize=(11, 6), sharex=True, layout="constrained")
    for rover in style.ROVERS:
        t, tz, fy = wrench[rover]
        colour = style.rover_colour(rover)
        axes[0].plot(t, tz, lw=0.5, color=colour, label=style.ROVER_LABELS[rover])
        axes[1].plot(t, fy, lw=0.5, color=colour, label=style.ROVER_LABELS[rover])
    step_handles = style.shade_steps(axes, steps)
    axes[0].set_ylabel("wrist T_Z (N·m)")
    axes[1].set_ylabel("wrist F_Y (N)")
    axes[1].set_xlabel("simulated time (s)")
    rover_handles, _labels = axes[0].get_legend_handles_labels()
    fig.legend(handles=rover_handles + step_handles, loc="outside right upper", fontsize=8, frameon=False,
               title="rover, mission step")
    axes[0].set_title("wrist wrench over the mission, its steps shaded")
    return style.save(plt, fig, out_dir / "wrench_phases.png")


def timeline_rows(states: list) -> list[str]:
    """STATES, then every other state of `states` ((time, step, state) tuples) in order of appearance."""
    return STATES + list(dict.fromkeys(s_[2] for s_ in states if s_[2] not in STATES))


def _timeline(plt, out_dir: Path, states: list, steps: list[dict]) -> Path:
    """The state machine's states (RCC_SUPERVISOR_STATE) over simulated time, the steps shaded."""
    fig, ax = plt.subplots(figsize=(11, 3.5), layout="constrained")
    rows = timeline_rows(states)
    if states:
        t = [s_[0] for s_ in states]
        level = [rows.index(s_[2]) for s_ in states]
        ax.step(t, level, where="post", color="tab:purple")
        ax.plot(t, level, "o", ms=3, color="tab:purple")
    step_handles = style.shade_steps([ax], steps)
    if step_handles:
        fig.legend(handles=step_handles, loc="outside right upper", fontsize=8, frameon=False, title="mission step")
    ax.set_yticks(range(len(rows)), rows)
    ax.set_ylim(-0.5, len(rows) - 0.5)
    ax.set_xlabel("simulated time (s)")
    ax.set_ylabel("alignment state")
    ax.set_title("supervisor decisions (RCC_SUPERVISOR_STATE)")
    return style.save(plt, fig, out_dir / "state_timeline.png")
