"""`rcc campaign run|report|replay`: seeded trials on Dask (rcc_supervisor.campaign)."""

from __future__ import annotations

import json
import sys
from pathlib import Path

from ..campaign.engine import Campaign, run_campaign
from ..campaign.trials import EXPERIMENTS
from ..campaign.store import CampaignMismatch
from ..executive_link import ExecutiveLink, LcmUnavailable


def run(args) -> int:
    experiment = EXPERIMENTS[args.experiment]
    unknown = [c for c in args.condition if c not in experiment.conditions]
    if unknown:
        print(f"rcc campaign: unknown condition(s) {unknown} for {args.experiment}; "
              f"accepted: {', '.join(experiment.conditions)}", file=sys.stderr)
        return 2
    if args.trials <= 0:
        print(f"rcc campaign: --trials {args.trials} must be positive", file=sys.stderr)
        return 2
    out = args.out_dir or f"campaigns/{args.experiment}-seed{args.seed}"
    campaign = Campaign(experiment=args.experiment, seed=args.seed, trials=args.trials,
                        config_files=tuple(args.config), overrides=tuple(args.overrides),
                        conditions=tuple(args.condition), lcm_port_base=args.lcm_port_base,
                        lcm_ttl=args.lcm_ttl, max_angle_deg=args.max_angle_deg, name=Path(out).name)
    campaign = campaign.validated()  # a bad config stops here, with its message
    try:
        ExecutiveLink(f"udpm://239.255.76.67:{args.lcm_port_base}?ttl={args.lcm_ttl}").self_test()
    except LcmUnavailable as error:
        print(f"rcc campaign: {error}", file=sys.stderr)
        return 3
    print(f"campaign {campaign.name}: {experiment.description}; {len(campaign.trial_indices())} trial(s), "
          f"seed {campaign.seed}, into {out}")
    try:
        summary = run_campaign(campaign, out, workers=args.workers, scheduler=args.scheduler, quiet=args.quiet)
    except CampaignMismatch as error:
        print(f"rcc campaign: {error}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print(f"rcc campaign: interrupted; finished trials are kept in {out} (run again to resume)",
              file=sys.stderr)
        return 130
    print(f"{summary['ran']} trial(s) run, {summary['skipped']} already recorded, {summary['rows']} in the "
          f"store; {summary['wall_s']:.1f} s wall"
          + (f" ({summary['ran'] / summary['wall_s'] * 3600:.0f} trials/h)" if summary["ran"] else ""))
    print("outcomes: " + ", ".join(f"{k} {v}" for k, v in sorted(summary["tally"].items())))
    print(f"wrote {Path(out) / 'trials.parquet'}")
    return 0


def report(args) -> int:
    from ..campaign.report import report as make_report
    from ..campaign.report_plots import plot

    try:
        text, document = make_report(args.directory)
    except FileNotFoundError as error:
        print(f"rcc campaign report: {error}", file=sys.stderr)
        return 2
    print(text)
    for path in plot(document["definition"], document["rows"], Path(args.out_dir or args.directory)):
        print(f"wrote {path}")
    if args.json:
        Path(args.json).write_text(json.dumps({"definition": document["definition"],
                                               "summary": document["summary"]}, indent=2) + "\n")
        print(f"wrote {args.json}")
    return 0


def replay(args) -> int:
    from ..campaign.replay import replay as do_replay

    try:
        summary = do_replay(args.directory, args.trial, args.runs_dir, args.lcm_port_base)
    except (FileNotFoundError, KeyError) as error:
        print(f"rcc campaign replay: {error}", file=sys.stderr)
        return 2
    print(f"trial {args.trial}: outcome {summary['replayed']['outcome']}"
          + (f" ({summary['replayed']['failure_kind']})" if summary['replayed']['failure_kind'] else "")
          + f", mean {summary['replayed']['mean']}, std {summary['replayed']['std']}")
    if summary["identical"]:
        print("identical to the stored row (apart from wall time, worker and attempts)")
    else:
        print("DIFFERENT from the stored row: " + json.dumps(summary["differences"]))
    print(f"wrote {summary['folder']}")
    return 0 if summary["identical"] else 1
