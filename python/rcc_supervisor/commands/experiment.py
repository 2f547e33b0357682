"""`rcc experiment table1|table2|table3`: the paper's tables through a real rcc-executive over LCM.

  table1, table2  §4.1: carrying the beam in rigid formation, 300 cm drives and ±80 cm crabs, three
                  conditions and the steering beside them (rcc_supervisor.experiments.beam_carry);
                  --conditions picks some (an unknown name exits 2); --out-dir writes Figures 5-8
  table3          §4.2: alignment and placement from random initial conditions, the described and
                  the previous procedure (rcc_supervisor.experiments.alignment_trials)

Each prints the table in the paper's layout; --json writes every run's numbers. Exit codes: 0 when
the executive ended cleanly, 1 on a harness failure or an executive that did not end cleanly, 2
on a bad option, 3 when LCM cannot loop multicast back.
"""

from __future__ import annotations

import json
import math
import sys
from pathlib import Path

from ..alignment import Procedure
from ..executive_link import LcmUnavailable, NoExecutive
from ..executive_session import ExecutiveSession
from ..experiments import alignment_trials, beam_carry, figures
from ..settings import load_settings

TABLE3_TRIALS = 17   # the paper's alignments per procedure


def main(args) -> int:
    if args.table == "table3":
        return table3(args)
    return carry_table(args)


# -- Tables I and II ---------------------------------------------------------------------------------
def carry_table(args) -> int:
    spec = beam_carry.TABLES[args.table]
    runs = args.runs if args.runs is not None else spec.default_runs
    wanted = tuple(args.conditions.split(",")) if getattr(args, "conditions", None) else None
    known = [condition.key for condition in beam_carry.CONDITIONS]
    unknown = sorted(set(wanted or ()) - set(known))
    if unknown:
        print(f"rcc experiment: unknown condition(s) {', '.join(unknown)} for {args.table}; "
              f"known: {', '.join(known)}", file=sys.stderr)
        return 2
    overrides = [f"world.seed={args.seed}", *args.overrides]
    values = load_settings(args.config, overrides).values
    session = ExecutiveSession(args.lcm_url, args.config, overrides)
    try:
        with session:
            print(f"Table {spec.name}: {runs} run(s) per distance and condition, seed {args.seed}")
            motion = values["control"]["drive" if spec.name == "I" else "crab"]
            document, series = beam_carry.run_table(
                session.link, spec, args.seed, runs, conditions_wanted=wanted,
                link_conditions=link_conditions(values), base_speed_mps=float(motion["base_speed_cmps"]) / 100.0)
    except LcmUnavailable as error:
        print(f"rcc experiment: {error}", file=sys.stderr)
        return 3
    except (NoExecutive, beam_carry.ExperimentError) as error:
        print(f"rcc experiment: {error}", file=sys.stderr)
        return 1
    print()
    print(beam_carry.format_table(document, spec))
    print(f"\nwall time {document['wall_time_s']:.1f} s for {document['simulated_motion_s']:.0f} s "
          f"of simulated motion ({document['simulated_motion_s'] / document['wall_time_s']:.1f}x real time)")
    write_json(args.json, document)
    if args.out_dir:
        make = figures.table1_figures if spec.name == "I" else figures.table2_figures
        for path in make(series, Path(args.out_dir)):
            print(f"wrote {path}")
    return 0 if session.exit_code == 0 else 1


def link_conditions(values: dict) -> dict:
    """The link the table ran under (latency, loss, the follower's clock skew), as floats."""
    link = values["link"]
    return {key: float(link[key]) for key in ("latency_s", "loss_probability", "clock_offset_s", "clock_drift_ppm")}


# -- Table III ----------------------------------------------------------------------------------------
def table3(args) -> int:
    overrides = [f"world.seed={args.seed}", "world.start_grasped=true", *args.overrides]
    settings = load_settings(args.config, overrides)
    procedures = [Procedure.DESCRIBED, Procedure.PREVIOUS] if args.procedure == "both" else [Procedure(args.procedure)]
    low, high = args.range_m
    if not 0.0 < low <= high <= 5.0:
        print(f"rcc experiment: --range-m {low:g} {high:g}: need 0 < MIN <= MAX <= 5", file=sys.stderr)
        return 2
    distribution = alignment_trials.Distribution(max_yaw_rad=args.max_angle_deg * math.pi / 180.0,
                                                 range_m=(low, high), max_lateral_m=args.max_lateral_m)
    trials = args.trials if args.trials is not None else TABLE3_TRIALS
    document = {"table": "III", "seed": args.seed, "procedures": {}}
    session = ExecutiveSession(args.lcm_url, args.config, overrides)
    try:
        with session:
            print(f"Table III: {trials} trial(s) per procedure, seed {args.seed}, relative angle "
                  f"±{args.max_angle_deg:g}°, range {low:g}-{high:g} m")
            for procedure in procedures:
                rows = [alignment_trials.run_trial(session.link, settings.values, procedure, i, args.seed,
                                                   distribution).as_row() for i in range(trials)]
                document["procedures"][procedure.value] = alignment_trials.tabulate(rows)
    except LcmUnavailable as error:
        print(f"rcc experiment: {error}", file=sys.stderr)
        return 3
    except NoExecutive as error:
        print(f"rcc experiment: {error}", file=sys.stderr)
        return 1
    print()
    print(alignment_trials.format_table(document))
    write_json(args.json, document)
    return 0 if session.exit_code == 0 else 1


def write_json(path: str | None, document: dict) -> None:
    if path:
        Path(path).write_text(json.dumps(document, indent=2) + "\n")
        print(f"wrote {path}")
