"""`rcc campaign report DIR`: the paper's table layout with uncertainty, and the distributions.

Per condition: trials, failures by kind and errors; the failure rate with its Wilson score
interval (95 %); for trials with statistics (Tables I, II) the median and mean of the per-trial
means and σ (σ over the 20-sample averages, as the paper's tables, and over the raw 200 Hz
samples) with percentile-bootstrap intervals (95 %, 2,000 resamples, seeded: the report is
repeatable) and, from SIM_TRUTH, the median follower formation error at the end of the run
(along track and lateral, every trial that ran to its end: the chassis in the start's world frame,
and the grippers in the team frame); for Table III and the mission, the
mean iterations and the largest grasp-point error. Errors (harness problems) are listed apart and never counted as failures.
Plots: campaign/report_plots.py.
"""

from __future__ import annotations

import json
import math

import numpy as np
from scipy import stats

from .build_report import build_summary, format_build
from .formation_report import format_formation, formation_summary, transport_summary
from .store import read_table

CONFIDENCE = 0.95
RESAMPLES = 2000
def wilson(failures: int, trials: int) -> tuple[float, float]:
    if trials == 0:
        return (math.nan, math.nan)
    interval = stats.binomtest(failures, trials).proportion_ci(confidence_level=CONFIDENCE, method="wilson")
    return (interval.low, interval.high)


def bootstrap(values: np.ndarray, statistic) -> tuple[float, float]:
    values = values[np.isfinite(values)]
    if len(values) < 2 or np.all(values == values[0]):
        return (math.nan, math.nan) if len(values) < 2 else (float(values[0]), float(values[0]))
    result = stats.bootstrap((values,), statistic, confidence_level=CONFIDENCE, n_resamples=RESAMPLES,
                             method="percentile", random_state=np.random.default_rng(0))
    return (float(result.confidence_interval.low), float(result.confidence_interval.high))


def summarize(rows: list[dict]) -> dict[str, dict]:
    by_condition: dict[str, list[dict]] = {}
    for row in rows:
        by_condition.setdefault(row["condition"], []).append(row)
    out = {}
    for condition, group in by_condition.items():
        valid = [r for r in group if r["outcome"] != "error"]
        failures = [r for r in valid if r["outcome"] == "failure"]
        kinds: dict[str, int] = {}
        for r in failures:
            kinds[r["failure_kind"]] = kinds.get(r["failure_kind"], 0) + 1
        entry = {"trials": len(group), "errors": len(group) - len(valid), "failures": len(failures),
                 "failures_by_kind": kinds, "failure_rate": len(failures) / len(valid) if valid else math.nan,
                 "failure_rate_ci": wilson(len(failures), len(valid))}
        ok = [r for r in valid if r["outcome"] == "ok"]
        means = np.array([r["mean"] for r in ok], dtype=float)
        stds = np.array([r["std"] for r in ok], dtype=float)
        if np.isfinite(means).any():
            entry.update(mean_median=float(np.nanmedian(means)), mean_median_ci=bootstrap(means, np.median),
                         std_median=float(np.nanmedian(stds)), std_median_ci=bootstrap(stds, np.median),
                         mean_max_abs=float(np.nanmax(np.abs(means))), std_max=float(np.nanmax(stds)))
            raw = np.array([r.get("std_raw", math.nan) for r in ok], dtype=float)
            if np.isfinite(raw).any():
                entry.update(std_raw_median=float(np.nanmedian(raw)), std_raw_median_ci=bootstrap(raw, np.median))
            law_means = np.array([r.get("law_error_mean", math.nan) for r in ok], dtype=float)
            law_stds = np.array([r.get("law_error_std", math.nan) for r in ok], dtype=float)
            # A drive's law error (Eq. 5) is not its statistic T_Z - T_Z0; a crab's (Eq. 6) is.
            if np.isfinite(law_means).any() and not np.allclose(law_means, means, equal_nan=True):
                entry.update(law_mean_median_abs=float(np.nanmedian(np.abs(law_means))),
                             law_mean_max_abs=float(np.nanmax(np.abs(law_means))),
                             law_std_median=float(np.nanmedian(law_stds)), law_std_max=float(np.nanmax(law_stds)))
        for axis in ("along", "lateral"):
            drift = np.array([r.get(f"formation_error_{axis}_m", math.nan) for r in valid], dtype=float)
            if np.isfinite(drift).any():
                entry[f"formation_{axis}_median_m"] = float(np.nanmedian(drift))
                entry[f"formation_{axis}_median_ci"] = bootstrap(drift, np.median)
                entry[f"formation_{axis}_max_abs_m"] = float(np.nanmax(np.abs(drift)))
        grippers = np.array([(r.get("statistics") or {}).get("gripper_error_m") or [math.nan, math.nan]
                             for r in valid], dtype=float).reshape(-1, 2)
        if np.isfinite(grippers).any():
            entry["gripper_along_median_abs_m"] = float(np.nanmedian(np.abs(grippers[:, 0])))
            entry["gripper_lateral_median_abs_m"] = float(np.nanmedian(np.abs(grippers[:, 1])))
            entry["gripper_lateral_max_abs_m"] = float(np.nanmax(np.abs(grippers[:, 1])))
        iterations = np.array([r["iterations"] for r in valid], dtype=float)
        if iterations.any():
            errors = np.array([max(r["alignment_error_srr_m"], r["alignment_error_srr2k_m"]) for r in ok], dtype=float)
            entry.update(iterations_mean=float(iterations.mean()), iterations_mean_ci=bootstrap(iterations, np.mean),
                         largest_error_m=float(np.nanmax(errors)) if np.isfinite(errors).any() else math.nan)
        entry.update(formation_summary(valid))
        entry.update(transport_summary(valid))
        entry.update(build_summary(valid, wilson))
        walls = np.array([r["wall_s"] for r in valid], dtype=float)
        entry["wall_s_per_trial"] = float(np.nanmean(walls)) if len(walls) else math.nan
        out[condition] = entry
    return out


def _interval(ci) -> str:
    low, high = ci
    return "" if math.isnan(low) else f"[{low:.2f}, {high:.2f}]"


def format_report(definition: dict, summary: dict[str, dict]) -> str:
    lines = [f"Campaign {definition.get('name') or definition['experiment']}: {definition['experiment']}, "
             f"seed {definition['seed']}, {definition['trials']} trial(s) per condition "
             f"(95 % intervals: Wilson for rates, bootstrap for medians and means)", ""]
    header = f"{'condition':<30}{'trials':>7}{'failures':>9}{'rate [95 % CI]':>24}{'errors':>7}"
    statistics = any("mean_median" in s for s in summary.values())
    if statistics:
        header += f"{'median mean [CI]':>26}{'median σ [CI]':>24}"
    if any("iterations_mean" in s for s in summary.values()):
        header += f"{'iterations [CI]':>24}{'worst error':>12}"
    lines.append(header)
    for condition, s in summary.items():
        rate = f"{s['failure_rate']:.3f} {_interval(s['failure_rate_ci'])}"
        line = f"{condition:<30}{s['trials']:>7}{s['failures']:>9}{rate:>24}{s['errors']:>7}"
        if statistics and "mean_median" in s:
            line += (f"{s['mean_median']:>+9.3f} {_interval(s['mean_median_ci']):>16}"
                     f"{s['std_median']:>8.3f} {_interval(s['std_median_ci']):>15}")
        if "iterations_mean" in s:
            line += f"{s['iterations_mean']:>8.2f} {_interval(s['iterations_mean_ci']):>15}"
            line += f"{s['largest_error_m'] * 1000:>9.1f} mm"
        lines.append(line)
        if "std_raw_median" in s:
            lines.append(f"{'':<30}σ above is over the 20-sample averages (one per tick); over the raw 200 Hz "
                         f"samples: median {s['std_raw_median']:.3f} {_interval(s['std_raw_median_ci'])}")
        if "mean_max_abs" in s:
            lines.append(f"{'':<30}worst runs: largest |mean| {s['mean_max_abs']:.3f}, largest σ {s['std_max']:.3f}")
        if "law_mean_max_abs" in s:
            lines.append(f"{'':<30}Eq. 5's E_D = T_Z - T_Z0 - T_FY (the drive law's error): |mean| median "
                         f"{s['law_mean_median_abs']:.3f}, largest {s['law_mean_max_abs']:.3f}; σ median "
                         f"{s['law_std_median']:.3f}, largest {s['law_std_max']:.3f}")
        if "formation_along_median_m" in s:
            parts = []
            for axis in ("along", "lateral"):
                low, high = s[f"formation_{axis}_median_ci"]
                ci = "" if math.isnan(low) else f" [{low * 1000:+.1f}, {high * 1000:+.1f}]"
                parts.append(f"{axis} {s[f'formation_{axis}_median_m'] * 1000:+.1f}{ci} mm "
                             f"(largest |{s[f'formation_{axis}_max_abs_m'] * 1000:.1f}|)")
            lines.append(f"{'':<30}formation error at the end (truth, median; chassis, world frame): " + ", ".join(parts))
        if "gripper_lateral_median_abs_m" in s:
            lines.append(f"{'':<30}grippers in the team frame, change since the start: |along| median "
                         f"{s['gripper_along_median_abs_m'] * 1000:.2f} mm, |lateral| median "
                         f"{s['gripper_lateral_median_abs_m'] * 1000:.2f} mm (largest {s['gripper_lateral_max_abs_m'] * 1000:.2f})")
        lines.extend(format_formation(s, " " * 30))
        lines.extend(format_build(s, " " * 30))
        if s["failures_by_kind"]:
            lines.append(f"{'':<30}failures by kind: " + ", ".join(f"{k} {v}" for k, v in s["failures_by_kind"].items()))
    return "\n".join(lines)


def report(directory: str) -> tuple[str, dict]:
    from .store import ResultStore

    definition = ResultStore(directory).definition()
    table = read_table(directory).to_pylist()
    for row in table:
        for column in ("initial_conditions", "statistics"):
            row[column] = json.loads(row[column]) if row[column] else {}
    summary = summarize(table)
    return format_report(definition, summary), {"definition": definition, "summary": summary, "rows": table}
