"""`rcc bench campaign EXPERIMENT`: trials per hour of a campaign on 1, 2, ... local workers.

For each worker count the same campaign (experiment, trials per condition, seed) runs afresh on a
distributed.LocalCluster into its own temporary store; trials per hour = trials / wall time, the
wall time including the cluster's and the executives' start-up, as a user sees it. Then the
speed-up of each count over the first, and whether the rows agree (apart from wall time, worker,
attempts and the campaign's name) - they must: a trial depends on (seed, trial) alone.

JSON: {"experiment", "trials", "seed", "runs": [{"workers", "trials", "wall_s",
"trials_per_hour", "speedup"}], "rows_identical": bool}
"""

from __future__ import annotations

import dataclasses
import json
import tempfile
from pathlib import Path

from ..campaign.trials import EXPERIMENTS


def add_arguments(parser) -> None:
    from ..cli import add_config_options

    parser.add_argument("experiment", choices=sorted(EXPERIMENTS), help="the campaign's experiment")
    parser.add_argument("--trials", type=int, default=10, help="trials per condition (default 10)")
    parser.add_argument("--seed", type=int, default=1, help="the campaign's seed (default 1)")
    parser.add_argument("--workers", type=int, nargs="+", default=[1, 2],
                        help="worker counts to compare, in order (default: 1 2)")
    parser.add_argument("--lcm-port-base", type=int, default=7900,
                        help="run r's worker k listens on base + r * (largest count + 1) + 1 + k (default 7900)")
    parser.add_argument("--json", metavar="FILE", help="write the figures as JSON")
    add_config_options(parser)


def run(args) -> int:
    from ..campaign.engine import Campaign, run_campaign  # the [campaign] extra
    from ..campaign.replay import comparable
    from ..campaign.store import read_table

    if args.trials < 1 or any(k < 1 for k in args.workers):
        print("rcc bench campaign: --trials and every --workers count must be >= 1")
        return 2
    base = Campaign(experiment=args.experiment, seed=args.seed, trials=args.trials,
                    config_files=tuple(args.config), overrides=tuple(args.overrides)).validated()
    runs, tables = [], []
    with tempfile.TemporaryDirectory(prefix="rcc-bench-campaign-") as scratch:
        for k, workers in enumerate(args.workers):
            campaign = dataclasses.replace(base, lcm_port_base=args.lcm_port_base + k * (max(args.workers) + 1),
                                           name=f"bench-{workers}")
            out = Path(scratch) / f"workers-{workers}"
            summary = run_campaign(campaign, str(out), workers=workers, quiet=True)
            rows = read_table(out).to_pylist()
            tables.append(sorted(({k: v for k, v in comparable(r).items() if k != "campaign"} for r in rows),
                                 key=lambda r: r["trial"]))
            per_hour = summary["ran"] / summary["wall_s"] * 3600.0
            runs.append({"workers": workers, "trials": summary["ran"], "wall_s": summary["wall_s"],
                         "trials_per_hour": per_hour, "speedup": per_hour / runs[0]["trials_per_hour"] if runs else 1.0,
                         "outcomes": summary["tally"]})
            print(f"campaign {args.experiment}: {workers} worker(s): {summary['ran']} trials in "
                  f"{summary['wall_s']:.1f} s = {per_hour:.0f} trials/h (x{runs[-1]['speedup']:.2f}); {summary['tally']}")
    identical = all(t == tables[0] for t in tables[1:])
    print(f"rows identical across worker counts (apart from wall time, worker, attempts): {'yes' if identical else 'NO'}")
    if args.json:
        Path(args.json).write_text(json.dumps({"experiment": args.experiment, "trials": args.trials, "seed": args.seed,
                                               "runs": runs, "rows_identical": identical}, indent=2) + "\n")
        print(f"wrote {args.json}")
    return 0 if identical else 1
