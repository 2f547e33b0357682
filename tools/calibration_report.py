"""The world's calibration report (`tools/calibrate_world.py report`).

Part 1: every [world] parameter and the follower's laws (V_B, the gains in their unit, ΔV_MAX)
with its value and its source: physical (with where it comes from), the paper's, or fitted (to
which paper target). Part 2: the sensor-noise checks, in-process. Part 3: every paper target
(Tables I and II, Fig. 7) measured over `--runs` seeded runs per condition through the real
executive (`rcc experiment`, fast mode), at the seed the world was fitted at (`--seed`) and at
each held-out seed (`--held-out-seed`, repeatable) side by side, each marked in or out of its
band; failure rates as k/n with their 95 % Wilson interval; the controlled rows under the
paper's law and under the steering (the steering's bands: docs/steering.md). The numbers are
whatever the runs give: nothing is cached, so a clean clone reproduces them.
"""

from __future__ import annotations

import json
import subprocess
import sys
import tempfile
import tomllib
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]

# Source of each parameter: (kind, note). Keys not listed take their section's entry.
SECTION_SOURCES = {
    "world.solver": ("numerical", "ODE stepper settings (SIM_NOTES-style measurements; world.toml)"),
    "world.terrain": ("physical", "soft-sand values: C_rr 0.1-0.3, μ 0.8, a few mm of sinkage"),
    "world.furrows": ("physical", "ours: a groomed pit's ridges, running along the drives' direction"),
    "world.soil": ("physical", "ours: loose/firm patches of sand"),
    "world.ruts": ("physical", "ours: the sand a wheel compacts per pass; off by default (docs/ruts.md)"),
    "world.wheel_drive": ("physical", "ours: eccentric tyre / gear transmission error, 1-2 %"),
    "world.srr": ("physical", "rover geometry and masses (Fig. 1 proportions; ours)"),
    "world.srr2k": ("physical", "rover geometry and masses (Fig. 1 proportions; ours)"),
    "world.kinematic_error": ("physical", "per-run tolerances"),
    "world.wrist": ("physical", "the compliant wrist"),
    "world.ft_sensor": ("physical", "ATI Mini45 class, SI-290-10 calibration: range, counts; noise, bias, drift ours"),
    "world.structure": ("physical", "the structure of Fig. 1 (ours)"),
    "world.storage": ("physical", "the storage (ours)"),
    "world.beam": ("physical", "the beam (ours; 2 m, 5 kg)"),
    "world": ("run", "start pose and the one seed"),
}
# The follower's laws: the paper's numbers, in the unit we read them in; ΔV_MAX is ours.
CONTROL_SOURCES = {
    "control.drive.max_step_cmps": ("ours", "ΔV_MAX: rest to V_B in 0.4 s (the paper gives none)"),
    "control.crab.max_step_cmps": ("fitted", "ΔV_MAX: no slew-limited integrator cycle in the controlled crabs (gains per N)"),
}
GAIN_SOURCE = ("paper", "§3.2.2's number; the unit (cm/s per lbf·in, per lbf) is our reading: in it Fig. 7 and "
                        "Table I hold in one world (docs/world.md, \"The gains' unit\")")
FITTED = {
    "control.drive.base_speed_cmps": "Table I delay |mean| and failures (the 2 s lead k·V_B·2 s, k ≈ 0.5 N·m/cm with the twist)",
    "control.crab.base_speed_cmps": "Table II delayed failures (the 2 s crab lead against the slide's stiffness, with the furrows)",
    "world.furrows.rms_m": "Table II no-delay σ (a crab crosses the furrows; a drive runs along them)",
    "world.wrist.yaw_stiffness_nm_per_rad": "Table I delay |mean| (k ≈ 0.5 N·m/cm); bounded by the paper's tolerated 1° independent drives",
    "world.terrain.roughness_rms_m": "Table I no-delay σ",
    "world.soil.correlation_length_m": "Table I delay and no-delay σ (the lead's wander) against the delayed failures",
    "world.soil.slip_log_sigma": "Table I delay and no-delay σ (the lead's wander) against the delayed and no-delay failures",
    "world.terrain.lateral_slip_per_traction": "Table I delay σ and mean (a held twist relaxes as each chassis yaws on its side slip), with V_B and slip_log_sigma; loose sand is soft sideways (Ishigami et al. 2007)",
    "world.kinematic_error.wheel_radius_sigma": "Table I no-delay means' spread (a steady drift; the soil gives the wander)",
    "world.srr.wheel_radius_bias": "Table I no-delay means share the delayed runs' sign",
    "world.srr2k.wheel_radius_bias": "Table I no-delay means share the delayed runs' sign",
    "world.wrist.lateral_stiffness_n_per_m": "Table II delayed failures; bounded by the crab loop's stability (≤ ~2350 N/m)",
}


def parameter_table(scenario: list[str], overrides: list[str]) -> list[str]:
    from rcc_supervisor import _core  # noqa: PLC0415

    lines = ["| parameter | value | kind | source or target |", "| --- | --- | --- | --- |"]
    files = [str(ROOT / "config" / n) for n in ("rcc.toml", "world.toml")] + scenario
    text = _core.load_config(files, overrides).to_toml()
    keys = [ln.split(" = ") for ln in text.splitlines()
            if ln.startswith(("world.", "control.drive.", "control.crab."))]
    for key, value in keys:
        if key in FITTED:
            kind, note = "fitted", FITTED[key]
        elif key.startswith("control."):
            kind, note = CONTROL_SOURCES.get(key, GAIN_SOURCE)
        else:
            section = key.rsplit(".", 1)[0]
            kind, note = SECTION_SOURCES.get(section, SECTION_SOURCES["world"])
        lines.append(f"| {key} | {value} | {kind} | {note} |")
    return lines


def experiment(table: str, runs: int, seed: int, lcm_url: str, extra: list[str]) -> dict:
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "t.json"
        cmd = [sys.executable, "-m", "rcc_supervisor.cli", "experiment", table, "--lcm-url", lcm_url,
               "--runs", str(runs), "--seed", str(seed), "--json", str(out), *extra]
        done = subprocess.run(cmd, capture_output=True, text=True)
        if done.returncode != 0 or not out.exists():
            raise RuntimeError(f"{' '.join(cmd)} failed:\n{done.stdout[-2000:]}\n{done.stderr[-2000:]}")
        return json.loads(out.read_text())


def band(value, lo, hi) -> str:
    if value is None:
        return "n/a"
    return "in" if lo <= value <= hi else "OUT"


def stats(records):
    ok = [r for r in records if not r["failed"] and r["mean"] is not None]
    fails = sum(r["failed"] for r in records) / max(len(records), 1)
    mean = float(np.median([abs(r["mean"]) for r in ok])) if ok else None
    std = float(np.median([r["std"] for r in ok])) if ok else None
    return ok, fails, mean, std


def context_rows(table: str, conditions: dict) -> list[tuple[str, object, str]]:
    """Per condition, no band: the median σ over the raw 200 Hz samples (the rows above are over
    the 20-sample averages, as the paper's tables) and the follower's median formation error at
    the end of the run from SIM_TRUTH (along track / lateral, mm)."""
    rows = []
    for key, records in conditions.items():
        ok = [r for r in records if not r["failed"] and r.get("std_raw") is not None]
        raw = float(np.median([r["std_raw"] for r in ok])) if ok else None
        drift = [r["formation_error_truth_m"] for r in records if r.get("formation_error_truth_m")]
        along = float(np.median([d["along_track"] for d in drift])) * 1000 if drift else float("nan")
        lateral = float(np.median([d["lateral"] for d in drift])) * 1000 if drift else float("nan")
        rows.append((f"{table} {key}: median σ over raw samples; formation error at the end (truth)", raw,
                     f"along {along:+.1f} mm, lateral {lateral:+.1f} mm"))
    return rows


def _wrist_torque_series(cfg, speed_mps: float) -> dict[int, list[float]]:
    """Both rovers driven open loop at speed_mps: 4 s to land and get under way, then 4 s of raw
    F/T samples of T_Z per rover (0 SRR, 1 SRR2K), N·m."""
    from rcc_supervisor import _core  # noqa: PLC0415

    world = _core.make_world(cfg)
    for r in (_core.RoverId.SRR, _core.RoverId.SRR2K):
        world.command_body_velocity(r, _core.BodyVelocityCommand(speed_mps, 0.0, 0.0))
    steps_per_sample = cfg.timing.physics_steps_per_ft_sample()
    world.step_n(int(round(4.0 / world.physics_dt_s())))
    tz = {0: [], 1: []}
    for _ in range(int(round(4.0 / (steps_per_sample * world.physics_dt_s())))):
        world.step_n(steps_per_sample)
        for r in (0, 1):
            tz[r].append(world.read_wrench(_core.RoverId(r)).torque_nm[2])
    if world.solver_failed_steps():
        raise RuntimeError(f"the direct stepper's LCP failed on {world.solver_failed_steps()} of "
                           f"{world.step_count()} steps: no noise row is measured on a failed solve")
    return tz


def _white_sigma(series: list[float]) -> float:
    """σ of the sample-to-sample part (differences / √2): the white noise, not the slow wander."""
    return float(np.std(np.diff(series)) / np.sqrt(2))


def _config_value(cfg, key: str):
    """One value of the effective configuration, read from its TOML (the world's sections have no
    Python binding of their own)."""
    value = tomllib.loads(cfg.to_toml())
    for part in key.split("."):
        value = value[part]
    return value


def _curvature_sigma(series: list[float]) -> float:
    """σ of the second differences / √6: white noise with the twist's slope taken out as well."""
    return float(np.std(np.diff(series, n=2)) / np.sqrt(6))


def noise_checks(scenario: list[str], overrides: list[str]) -> list[tuple[str, float, str]]:
    from rcc_supervisor import _core  # noqa: PLC0415

    files = [str(ROOT / "config" / n) for n in ("rcc.toml", "world.toml")] + scenario
    quiet = overrides + [
        "world.ft_sensor.force_noise_density_n_per_rthz=0", "world.ft_sensor.torque_noise_density_nm_per_rthz=0",
        "world.ft_sensor.torque_resolution_nm=0", "world.ft_sensor.torque_drift_nm_per_rts=0"]
    cfg_quiet = _core.load_config(files, quiet)
    cfg = _core.load_config(files, overrides)
    driving = cfg.control.drive.base_speed_cmps / 100.0
    out = []
    tz = _wrist_torque_series(cfg_quiet, 0.0)
    for r, name in ((0, "SRR"), (1, "SRR2K")):
        s = float(np.std(tz[r]))
        out.append((f"raw T_Z σ at rest, sensor noise off, {name} (≤ 0.02 N·m)", s, band(s, 0.0, 0.02)))
    # The other stepper, measured beside the default (docs/world.md, "A converged solve"). With the
    # direct step the first differences are the twist's slope alone (its second differences are
    # ~1e-6 N·m); with QuickStep at 40 sweeps they carry its residual.
    stepper = _config_value(cfg, "world.solver.stepper")
    other = "quickstep" if stepper == "direct" else "direct"
    cfg_other = _core.load_config(files, quiet + [f"world.solver.stepper={other}"])
    count = float(_config_value(cfg, "world.ft_sensor.torque_resolution_nm"))
    for label, c in ((f"sensor noise off ({stepper}, as configured)", cfg_quiet),
                     (f"sensor noise off, {other} stepper beside it", cfg_other), ("sensor model on", cfg)):
        tz = _wrist_torque_series(c, driving)
        w = [_curvature_sigma(tz[r]) for r in (0, 1)]
        first = [_white_sigma(tz[r]) for r in (0, 1)]
        # Two levels under 1 % of a sensor count are no noise to compare (a ratio of two zeros).
        silent = max(w) < 0.01 * count
        ratio = max(w) / min(w) if min(w) > 0.0 else float("inf")
        out.append((f"white T_Z σ driving, {label}: second differences/√6 SRR {w[0]:.6f}, SRR2K {w[1]:.6f} N·m "
                    f"(first differences/√2, which carry the twist's slope: {first[0]:.5f}, {first[1]:.5f}); "
                    f"larger/smaller (≤ 1.5, or both under 1 % of a count, {0.01 * count:.6f} N·m)",
                    ratio, "in (both under 1 % of a count)" if silent else band(ratio, 0.0, 1.5)))
    return out


def rate(records, lo: float, hi: float) -> tuple[str, str]:
    """A failure rate as k/n with its 95 % Wilson interval, and its band's verdict (on k/n)."""
    from rcc_supervisor.campaign.report import wilson  # noqa: PLC0415

    failed, trials = sum(r["failed"] for r in records), len(records)
    low, high = wilson(failed, trials)
    value = failed / max(trials, 1)
    return f"{failed}/{trials} = {value:.3f} [{low:.3f}, {high:.3f}]", band(value, lo, hi)


def table1_rows(c: dict) -> list[tuple]:
    """Table I's rows of one seed: the paper's three conditions (bands of docs/calibration.md), the
    steering beside them (the steering's own bands, docs/steering.md), Fig. 7, the context."""
    _, _, m, s = stats(c["no_control_delay"])
    rows = [("Table I no control, delay: median |mean| (1.8-2.5 N·m)", m, band(m, 1.8, 2.5)),
            ("Table I no control, delay: median σ (0.6-1.1 N·m)", s, band(s, 0.6, 1.1)),
            ("Table I no control, delay: failed (0.05-0.40; 95 % Wilson interval)", *rate(c["no_control_delay"], 0.05, 0.40))]
    _, _, _, s = stats(c["no_control_no_delay"])
    rows += [("Table I no control, no delay: median σ (0.25-0.8 N·m)", s, band(s, 0.25, 0.8))]
    rows += controlled_rows("Table I velocity control (paper's law)", c["velocity_control"], 0.1, 0.22, "N·m")
    rows += law_split_rows([r for r in stats(c["velocity_control"])[0] if r.get("law_error_mean") is not None])
    if "steering" in c:
        rows += controlled_rows("Table I velocity control + steering", c["steering"], 0.05, 0.16, "N·m")
    lows = [r["min_speed_during_delay_of_vb"] for r in c["velocity_control"] if r.get("min_speed_during_delay_of_vb") is not None]
    recs = [r["recovery_s"] for r in c["velocity_control"] if r.get("recovery_s") is not None]
    low = max(lows) if lows else None
    rows += [("Fig. 7: highest lowest-speed in the delay (< 0.2 V_B)", low, band(low, 0.0, 0.1999)),
             ("Fig. 7: runs back within 10 % of V_B in 30 s", f"{sum(r <= 30 for r in recs)}/{len(lows)}", "")]
    return rows + context_rows("Table I", c)


def controlled_rows(name: str, records: list, mean_max, std_max: float, unit: str) -> list[tuple]:
    """A controlled condition: no failure, the worst |mean| (when bounded) and the worst σ."""
    ok, _, m, s = stats(records)
    worst_std = max((r["std"] for r in ok), default=None)
    rows = [(f"{name}: failed (0; 95 % Wilson interval)", *rate(records, 0.0, 0.0))]
    if mean_max is not None:
        worst_mean = max((abs(r["mean"]) for r in ok), default=None)
        rows.append((f"{name}: max |mean| (≤ {mean_max:g} {unit})", worst_mean, band(worst_mean, 0.0, mean_max)))
    rows.append((f"{name}: max σ (≤ {std_max:g} {unit})", worst_std, band(worst_std, 0.0, std_max)))
    if mean_max is not None:
        rows.append((f"{name}: median |mean|, median σ", m, f"σ {s:.3f}" if s is not None else "σ n/a"))
    return rows


def law_split_rows(law: list) -> list[tuple]:
    """The paper's law's ticks split by Eq. 5: T_Z - T_Z0 = E_D + T_FY. E_D is the error the drive
    law holds at zero, measured against the same 0.1 N·m; T_FY = l·F_Y is the torque of the
    slides' load, which the rovers' spacing along the beam sets and the paper's law leaves alone
    (it does not steer, §3.2.2), so it has no band."""
    if not law:
        return []
    worst_law = max(abs(r["law_error_mean"]) for r in law)
    return [("Table I velocity control, the law's own error E_D: max |mean| (≤ 0.1 N·m), max σ", worst_law,
             f"{band(worst_law, 0.0, 0.1)}; σ {max(r['law_error_std'] for r in law):.3f}; medians "
             f"{float(np.median([abs(r['law_error_mean']) for r in law])):.3f}, "
             f"{float(np.median([r['law_error_std'] for r in law])):.3f}"),
            ("Table I velocity control, the rest T_FY = l·F_Y: max |mean|, runs above 0.1 N·m",
             max(abs(r["mean"] - r["law_error_mean"]) for r in law),
             f"{sum(abs(r['mean'] - r['law_error_mean']) > 0.1 for r in law)}/{len(law)}; "
             "off-axis error, not acted on by the paper's law")]


def table2_rows(c: dict) -> list[tuple]:
    _, _, _, s = stats(c["no_control_no_delay"])
    rows = [("Table II no control, no delay: median σ (6-12 N)", s, band(s, 6.0, 12.0)),
            ("Table II no control, delay: failed (0.15-0.50; 95 % Wilson interval)", *rate(c["no_control_delay"], 0.15, 0.50))]
    rows += controlled_rows("Table II velocity control (paper's law)", c["velocity_control"], None, 7.2, "N")
    if "steering" in c:
        rows += controlled_rows("Table II velocity control + steering", c["steering"], None, 2.0, "N")
    return rows + context_rows("Table II", c)


def seed_rows(seed: int, args, extra: list[str]) -> list[tuple]:
    """Every target measured through the real executive at one seed."""
    rows = table1_rows(experiment("table1", args.runs, seed, args.lcm_url, extra)["conditions"])
    t1l = experiment("table1", args.runs, seed, args.lcm_url,
                     [*extra, "--conditions", "velocity_control", "--set", "link.latency_s=0.1",
                      "--set", "link.loss_probability=0.2"])
    ok, _, _, _ = stats(t1l["conditions"]["velocity_control"])
    rows += [("Table I control, 100 ms latency, 20 % loss: failed (0)", *rate(t1l["conditions"]["velocity_control"], 0.0, 0.0)),
             ("  ... max |mean| (≤ 0.1 N·m)", max((abs(r["mean"]) for r in ok), default=None), ""),
             ("  ... max σ (≤ 0.22 N·m)", max((r["std"] for r in ok), default=None), "")]
    return rows + table2_rows(experiment("table2", max(args.runs // 2, 1), seed, args.lcm_url, extra)["conditions"])


def shown(value) -> str:
    return f"{value:.3f}" if isinstance(value, float) else str(value)


def main(args) -> int:
    """The parameters, the in-process noise checks, then the paper targets at the fit seed
    (--seed, the seed the world was fitted at) and at each --held-out-seed, side by side."""
    scenario, overrides = list(args.scenario or []), list(args.set or [])
    extra = [f for path in scenario for f in ("--config", path)] + [f for o in overrides for f in ("--set", o)]
    print("# Calibration report\n")
    if scenario:
        print(f"scenario: {' '.join(scenario)}\n")
    if overrides:
        print(f"overrides: {' '.join(overrides)}\n")
    print("## World parameters\n")
    print("\n".join(parameter_table(scenario, overrides)))
    print("\n## Sensor-noise checks (in-process, seed-independent)\n")
    print("| target | measured | band |\n| --- | --- | --- |")
    for label, value, verdict in noise_checks(scenario, overrides):
        print(f"| {label} | {value:.3f} | {verdict} |")
    seeds = [args.seed, *[s for s in (args.held_out_seed or []) if s != args.seed]]
    measured = {seed: seed_rows(seed, args, extra) for seed in seeds}
    names = [f"seed {args.seed} (fit)", *[f"seed {s} (held out)" for s in seeds[1:]]]
    print(f"\n## Paper targets ({args.runs} runs per condition and seed; Table II {max(args.runs // 2, 1)} "
          "per distance)\n")
    print("| target | " + " | ".join(f"{n} | band" for n in names) + " |")
    print("| --- |" + " --- | --- |" * len(seeds))
    for i, (label, _value, _verdict) in enumerate(measured[args.seed]):
        cells = [f"{shown(measured[s][i][1])} | {measured[s][i][2]}" for s in seeds]
        print(f"| {label} | " + " | ".join(cells) + " |")
    outside = {s: sum(row[2].startswith("OUT") for row in measured[s]) for s in seeds}
    print("\nOutside their band: " + ", ".join(f"seed {s}: {n}" for s, n in outside.items()))
    return 0
