"""The build campaign's figures (`rcc campaign run build`): per trial one whole build, its beams'
rows in the row's statistics (construction/build_run.py BeamRecord.row). Complete structures,
beams placed of planned, the per-beam success rate with its Wilson interval, failures by kind and
by wall, the median and largest grasp-point error of the placed beams (truth, report only),
robot contacts with a wall or the rack, and beams per hour of wall time and of simulated time."""

from __future__ import annotations

import math

import numpy as np


def build_summary(valid: list[dict], wilson) -> dict:
    """Entries for the rows of one condition; {} when the rows are not builds."""
    if not valid or any("beams" not in (r.get("statistics") or {}) for r in valid):
        return {}
    beams = [b for r in valid for b in r["statistics"]["beams"]]
    attempted = [b for b in beams if b["outcome"] != "not started"]
    placed = [b for b in beams if b["outcome"] == "success"]
    failed = [b for b in attempted if b["outcome"] != "success"]
    by_kind: dict[str, int] = {}
    by_wall: dict[str, int] = {}
    for b in failed:
        by_kind[b["outcome"]] = by_kind.get(b["outcome"], 0) + 1
        by_wall[str(b["wall"])] = by_wall.get(str(b["wall"]), 0) + 1
    errors = np.array([max(b["alignment_error_m"].values()) for b in placed if b["alignment_error_m"]], dtype=float)
    wall_h = sum(r["wall_s"] for r in valid) / 3600.0
    sim_h = sum(r["simulated_s"] for r in valid) / 3600.0
    return {"builds_complete": sum(1 for r in valid if r["statistics"]["complete"]), "builds": len(valid),
            "beams_placed": len(placed), "beams_planned": sum(r["statistics"]["planned"] for r in valid),
            "beams_attempted": len(attempted),
            "beam_success_rate": len(placed) / len(attempted) if attempted else math.nan,
            "beam_success_ci": tuple(1.0 - x for x in reversed(wilson(len(failed), len(attempted)))),
            "beam_failures_by_kind": by_kind, "beam_failures_by_wall": by_wall,
            "replacements": sum(max(b["attempts"] - 1, 0) for b in placed),
            "grasp_error_median_m": float(np.median(errors)) if len(errors) else math.nan,
            "grasp_error_max_m": float(np.max(errors)) if len(errors) else math.nan,
            "beams_over_1cm": int(np.sum(errors > 0.01)),
            "robot_contacts": sum(r["statistics"].get("robot_contacts", 0) for r in valid),
            "beams_per_wall_hour": len(placed) / wall_h if wall_h > 0 else math.nan,
            "beams_per_simulated_hour": len(placed) / sim_h if sim_h > 0 else math.nan}


def format_build(s: dict, indent: str) -> list[str]:
    if "builds_complete" not in s:
        return []
    low, high = s["beam_success_ci"]
    return [f"{indent}complete structures {s['builds_complete']} of {s['builds']}; beams placed {s['beams_placed']} "
            f"of {s['beams_planned']} planned ({s['beams_attempted']} attempted: per beam {s['beam_success_rate']:.4f} "
            f"[{low:.4f}, {high:.4f}]); placed again after a failed vision check: {s['replacements']}",
            f"{indent}beam failures by kind {s['beam_failures_by_kind'] or '{}'}, by wall {s['beam_failures_by_wall'] or '{}'}; "
            f"robot contacts with a wall or the rack: {s['robot_contacts']}",
            f"{indent}grasp-point error of the placed beams (truth): median {s['grasp_error_median_m'] * 1000:.1f} mm, "
            f"largest {s['grasp_error_max_m'] * 1000:.1f} mm, {s['beams_over_1cm']} over 1 cm; "
            f"beams per hour: {s['beams_per_wall_hour']:.0f} (wall), {s['beams_per_simulated_hour']:.1f} (simulated)"]
