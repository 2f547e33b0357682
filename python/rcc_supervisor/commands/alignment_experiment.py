"""`rcc experiment table3`: §4.2's alignment and placement trials (rcc_supervisor.experiments.alignment)."""

from __future__ import annotations

import json
import sys
from pathlib import Path

from .. import processes
from ..alignment import Procedure
from ..executive_link import ExecutiveLink, LcmUnavailable, NoExecutive
from ..experiments import alignment
from ..settings import load_settings


def main(args) -> int:
    overrides = [f"world.seed={args.seed}", "world.start_grasped=true", *args.overrides]
    settings = load_settings(args.config, overrides)
    procedures = [Procedure.DESCRIBED, Procedure.PREVIOUS] if args.procedure == "both" else [Procedure(args.procedure)]
    low, high = args.range_m
    if not 0.0 < low <= high <= 5.0:
        print(f"rcc experiment: --range-m {low:g} {high:g}: need 0 < MIN <= MAX <= 5", file=sys.stderr)
        return 2
    distribution = alignment.Distribution(max_yaw_rad=args.max_angle_deg * 3.141592653589793 / 180.0,
                                          range_m=(low, high), max_lateral_m=args.max_lateral_m)
    try:
        link = ExecutiveLink(args.lcm_url)
        link.self_test()
    except LcmUnavailable as error:
        print(f"rcc experiment: {error}", file=sys.stderr)
        return 3
    trials = args.trials if args.trials is not None else 17
    executive = processes.start_executive(args.lcm_url, args.config, overrides)
    document = {"table": "III", "seed": args.seed, "procedures": {}}
    try:
        with link:
            try:
                link.wait_for_executive(30.0)
            except NoExecutive as error:
                print(f"rcc experiment: {error}", file=sys.stderr)
                return 1
            link.start_heartbeat()
            print(f"Table III: {trials} trial(s) per procedure, seed {args.seed}, relative angle ±{args.max_angle_deg:g}°, "
                  f"range {low:g}-{high:g} m")
            for procedure in procedures:
                rows = [alignment.run_trial(link, settings.values, procedure, i, args.seed, distribution)
                        for i in range(trials)]
                document["procedures"][procedure.value] = alignment.tabulate(rows)
            link.stop_heartbeat()
    finally:
        code = processes.stop_process(executive)
    print()
    print(alignment.format_table(document))
    if args.json:
        Path(args.json).write_text(json.dumps(document, indent=2) + "\n")
        print(f"wrote {args.json}")
    return 0 if code == 0 else 1
