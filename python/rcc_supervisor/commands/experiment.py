"""`rcc experiment table1|table2`: §4.1's protocol through a real rcc-executive over LCM."""

from __future__ import annotations

import json
import sys
from pathlib import Path

from ..config import load_config
from ..executive_link import LcmUnavailable, NoExecutive
from ..executive_session import ExecutiveSession
from ..experiments import figures, transport


def main(args) -> int:
    if args.table == "table3":
        from . import alignment_experiment

        return alignment_experiment.main(args)
    spec = transport.TABLES[args.table]
    runs = args.runs if args.runs is not None else spec.default_runs
    overrides = [f"world.seed={args.seed}", *args.overrides]
    config = load_config(args.config, overrides)
    session = ExecutiveSession(args.lcm_url, args.config, overrides)
    try:
        with session:
            print(f"Table {spec.name}: {runs} run(s) per distance and condition, seed {args.seed}")
            wanted = tuple(args.conditions.split(",")) if getattr(args, "conditions", None) else None
            motion = config.control.drive if spec.name == "I" else config.control.crab
            document, series = transport.run_table(
                session.link, spec, args.seed, runs, conditions_wanted=wanted,
                link_conditions=link_conditions(config), base_speed_mps=motion.base_speed_cmps / 100.0)
    except LcmUnavailable as error:
        print(f"rcc experiment: {error}", file=sys.stderr)
        return 3
    except (NoExecutive, transport.ExperimentError) as error:
        print(f"rcc experiment: {error}", file=sys.stderr)
        return 1
    code = session.exit_code
    print()
    print(transport.format_table(document, spec))
    print(f"\nwall time {document['wall_time_s']:.1f} s for {document['simulated_motion_s']:.0f} s "
          f"of simulated motion ({document['simulated_motion_s'] / document['wall_time_s']:.1f}x real time)")
    if args.json:
        Path(args.json).write_text(json.dumps(document, indent=2) + "\n")
        print(f"wrote {args.json}")
    if args.plot:
        make = figures.table1_figures if spec.name == "I" else figures.table2_figures
        for path in make(series, Path(args.plot)):
            print(f"wrote {path}")
    return 0 if code == 0 else 1


def link_conditions(config) -> dict:
    link = config.link
    return {"latency_s": link.latency_s, "loss_probability": link.loss_probability,
            "clock_offset_s": getattr(link, "clock_offset_s", 0.0),
            "clock_drift_ppm": getattr(link, "clock_drift_ppm", 0.0)}
