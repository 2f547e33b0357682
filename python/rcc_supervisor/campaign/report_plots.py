"""The campaign report's pictures (`rcc campaign report`), one per experiment, every one with
labelled axes and units:

  table1, table2  distributions.png: per condition (its trials that ran to their end, n), the
                  per-trial means and σ of the follower's T_Z - T_Z0 (N·m) or F_Y - F_Y0 (N),
                  each trial a dot over the condition's box, with the paper's ranges drawn in
                  this software's sign convention (below)
  table3, mission outcomes.png: per condition, the trials by outcome, the alignment iterations
                  per trial, and the larger of the two grasp-point errors (mm, SIM_TRUTH),
                  each trial a dot over its condition's box

Sign: the executive's wrist torque is about the sensor's z (up), counter-clockwise positive
(lcm_types/wrench_t.lcm). In it, the follower's T_Z in the delayed, uncontrolled drive of Table I
is positive (docs/results.md: median of the run means +2.04 N·m), where the paper prints it
negative (-2.03 to -2.30): the paper's Table I means are drawn negated. Its σ ranges have no sign.
"""

from __future__ import annotations

import math
import textwrap
from pathlib import Path

from .. import figure_style as style

# The paper's values (§4.1, Tables I and II), in the paper's sign: its per-run means and σ per condition.
PAPER = {
    "table1": {"velocity_control": {"mean": (-0.05, 0.02), "std": (0.16, 0.22)},
               "no_control_no_delay": {"mean": (-1.76, -0.06), "std": (0.25, 0.79)},
               "no_control_delay": {"mean": (-2.30, -2.03), "std": (0.79, 1.02)}},
    "table2": {"velocity_control": {"std": (3.93, 7.16)},
               "no_control_no_delay": {"std": (6.66, 12.38)}},
}
SIGN_TO_OURS = {"table1": {"mean": -1.0, "std": 1.0}, "table2": {"mean": 1.0, "std": 1.0}}
QUANTITY = {"table1": ("follower T_Z - T_Z0", "N·m"), "table2": ("follower F_Y - F_Y0", "N")}
OUTCOMES = ("ok", "failure", "error")
OUTCOME_COLOURS = {"ok": "#4daf4a", "failure": "#e41a1c", "error": "0.5"}


def paper_band(experiment: str, condition: str, quantity: str) -> tuple[float, float] | None:
    """The paper's range for a condition's per-trial `quantity` ("mean" or "std") in our sign."""
    band = PAPER.get(experiment, {}).get(condition.split("@")[0], {}).get(quantity)
    if band is None:
        return None
    sign = SIGN_TO_OURS[experiment][quantity]
    return tuple(sorted((sign * band[0], sign * band[1])))


def condition_label(condition: str, trials: int | None = None) -> str:
    """A condition's tick label, level and a few characters wide: its words a line or two
    ("no_control_no_delay@+80cm" -> "no control", "no delay"), then the distance ("+80 cm"),
    then n = trials when given."""
    key, _, distance = condition.partition("@")
    lines = textwrap.wrap(key.replace("_", " "), width=10, break_long_words=False)
    if distance:
        lines.append(distance.replace("cm", " cm"))
    if trials is not None:
        lines.append(f"n = {trials}")
    return "\n".join(lines)


def plot(definition: dict, rows: list[dict], out_dir: Path) -> list[Path]:
    """The experiment's picture into out_dir; [] when no trial has anything to draw."""
    out_dir.mkdir(parents=True, exist_ok=True)
    if definition["experiment"] in QUANTITY:
        return _distributions(definition["experiment"], rows, out_dir)
    return _outcomes(rows, out_dir)


def _distributions(experiment: str, rows: list[dict], out_dir: Path) -> list[Path]:
    ok = [r for r in rows if r["outcome"] == "ok" and math.isfinite(r["mean"])]
    if not ok:
        return []
    plt = style.pyplot()
    conditions = sorted({r["condition"] for r in ok})
    name, unit = QUANTITY[experiment]
    figure, axes = plt.subplots(1, 2, figsize=(12, 4.8), layout="constrained")
    for axis, quantity, label in zip(axes, ("mean", "std"), ("per-trial mean", "per-trial σ")):
        values = [[r[quantity] for r in ok if r["condition"] == c] for c in conditions]
        _box_and_dots(axis, values)
        axis.set_xticks(range(1, len(conditions) + 1), [condition_label(c, len(v)) for c, v in zip(conditions, values)],
                        fontsize=8)
        drawn = False
        for i, condition in enumerate(conditions, start=1):
            band = paper_band(experiment, condition, quantity)
            if band:
                axis.fill_between([i - 0.4, i + 0.4], band[0], band[1], color="tab:red", alpha=0.15, lw=0,
                                  label=None if drawn else "the paper's range (our sign)")
                drawn = True
        axis.set_ylabel(f"{label} of {name} ({unit})")
        axis.set_xlabel("condition")
        axis.set_title(f"{label}, {len(ok)} trials that ran to their end")
        axis.grid(True, alpha=0.3)
        if drawn:
            axis.legend(loc="best", fontsize=8)
    return [style.save(plt, figure, out_dir / "distributions.png")]


def _outcomes(rows: list[dict], out_dir: Path) -> list[Path]:
    """Three panels per condition: the trials stacked by outcome (the key in the headroom above
    the bars), and the iterations and the larger grasp-point error of every trial that ran, each
    trial a dot over its condition's box. Counts on integer ticks."""
    if not rows:
        return []
    plt = style.pyplot()
    from matplotlib.ticker import MaxNLocator

    conditions = sorted({r["condition"] for r in rows})
    figure, axes = plt.subplots(1, 3, figsize=(13, 4.5), layout="constrained")
    _outcome_bars(axes[0], rows, conditions)
    ran = [r for r in rows if r["outcome"] != "error"]
    iterations = [[r["iterations"] for r in ran if r["condition"] == c] for c in conditions]
    errors = [[1000 * max(r["alignment_error_srr_m"], r["alignment_error_srr2k_m"]) for r in ran
               if r["condition"] == c and math.isfinite(max(r["alignment_error_srr_m"], r["alignment_error_srr2k_m"]))]
              for c in conditions]
    for axis, values in ((axes[1], iterations), (axes[2], errors)):
        _box_and_dots(axis, values)
    axes[1].set_ylabel("alignment iterations per trial")
    axes[1].set_title(f"iterations ({len(ran)} trials that ran)")
    axes[2].set_ylabel("larger grasp-point error (mm)")
    axes[2].set_title("grasp-point error (SIM_TRUTH)")
    for axis in axes[:2]:
        axis.yaxis.set_major_locator(MaxNLocator(integer=True))
    for k, axis in enumerate(axes):
        positions = range(len(conditions)) if k == 0 else range(1, len(conditions) + 1)
        axis.set_xticks(list(positions), [condition_label(c) for c in conditions], fontsize=8)
        axis.set_xlabel("condition")
        axis.grid(True, axis="y", alpha=0.3)
    return [style.save(plt, figure, out_dir / "outcomes.png")]


def _outcome_bars(axis, rows: list[dict], conditions: list[str]) -> None:
    bottom = [0] * len(conditions)
    for outcome in OUTCOMES:
        counts = [sum(1 for r in rows if r["condition"] == c and r["outcome"] == outcome) for c in conditions]
        axis.bar(range(len(conditions)), counts, bottom=bottom, width=0.6, color=OUTCOME_COLOURS[outcome], label=outcome)
        bottom = [b + n for b, n in zip(bottom, counts)]
    axis.set_ylim(0, max(bottom) * 1.3)   # headroom for the key, above the tallest bar
    axis.set_xlim(-0.8, len(conditions) - 0.2)
    axis.set_ylabel("trials")
    axis.set_title("outcomes")
    axis.legend(loc="upper center", ncols=len(OUTCOMES), fontsize=8, frameon=False)


def _box_and_dots(axis, values: list[list[float]]) -> None:
    """A box per condition (positions 1..n) and every trial as a dot, spread across the box."""
    axis.boxplot(values, showfliers=False, widths=0.5)
    for i, column in enumerate(values, start=1):
        spread = [i + 0.3 * (k / max(1, len(column) - 1) - 0.5) for k in range(len(column))]
        axis.plot(spread, column, "o", ms=4, color="0.2", alpha=0.7, zorder=3)
