"""One look for every picture the package draws (matplotlib run-folder figures, the build's
figures, `rcc log plot`, the experiments' figures, the campaign report, the Foxglove layout, the
top-down animation): each rover in one colour everywhere (the 3D scene's, viewers/scene.py) and
that colour for nothing else, the mission's steps in one colour each, and text that never
overlaps (the figures are laid out by matplotlib's constrained layout; labels that could collide
go into legends, tests/python/test_figures.py checks the text boxes)."""

from __future__ import annotations

from .viewers.scene import COLOURS

ROVERS = ("srr", "srr2k")
ROVER_LABELS = {"srr": "SRR", "srr2k": "SRR2K"}
MISSION_STEPS = ("storage", "grasp", "transport", "phase1", "phase2", "place", "verify", "depart")
# Light fills, one per mission step (shading behind a time series), from matplotlib's Pastel1/2.
STEP_FILLS = {"storage": "#fbb4ae", "grasp": "#b3cde3", "transport": "#ccebc5", "phase1": "#decbe4",
              "phase2": "#fed9a6", "place": "#ffffcc", "verify": "#e5d8bd", "depart": "#fddaec"}
DPI = 110


def rover_colour(rover: str) -> str:
    """The rover's colour as #rrggbb (viewers/scene.COLOURS)."""
    r, g, b = (int(round(255 * v)) for v in COLOURS[rover][:3])
    return f"#{r:02x}{g:02x}{b:02x}"


def step_fill(step: str) -> str:
    return STEP_FILLS.get(step, "#eeeeee")


def pyplot():
    """matplotlib.pyplot on the Agg backend (files only, no display)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def save(plt, fig, path, tight: bool = False) -> object:
    """Write `fig` to `path` at DPI and close it; returns the path. `tight` crops the figure's
    empty margins (equal-scale maps whose axes do not fill the figure)."""
    fig.savefig(path, dpi=DPI, **({"bbox_inches": "tight", "pad_inches": 0.1} if tight else {}))
    plt.close(fig)
    return path


def shade_steps(axes, steps: list[dict]) -> list:
    """Each mission step's span shaded on every axis in `axes` (its fill, behind the data); returns
    legend handles, one per step, in order, for the caller's legend."""
    from matplotlib.patches import Patch

    handles, seen = [], set()
    for step in steps:
        start = step.get("start_utime", 0) * 1e-6
        end = step.get("end_utime", step.get("start_utime", 0)) * 1e-6
        for axis in axes:
            axis.axvspan(start, end, color=step_fill(step["step"]), zorder=0, lw=0)
        if step["step"] not in seen:
            seen.add(step["step"])
            handles.append(Patch(facecolor=step_fill(step["step"]), label=step["step"]))
    return handles
