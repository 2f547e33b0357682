#!/usr/bin/env python3
"""The build's plan from the site map (python/rcc_supervisor/construction): per beam its stored beam,
wall, course and offset, each route's drives, crabs and team turns and its least clearance to the
walls, the supports and the stored beams, and a top-down map of every route.

    .venv/bin/python tools/build_plan.py                         # the exact map of the build site
    .venv/bin/python tools/build_plan.py --survey-seed 3 --map plan.png
    .venv/bin/python tools/build_plan.py --config F --set world.structure.yaw_rad=0.3

--survey-seed S plans from the map surveyed with the seeded error (±10 cm, ±2°: site_map.py);
the map draws the truth in grey beneath it.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from rcc_supervisor.construction.figure import draw_plan
from rcc_supervisor.construction.plan import describe, plan_build
from rcc_supervisor.construction.site_map import SiteMap
from rcc_supervisor.settings import load_settings

ROOT = Path(__file__).resolve().parents[1]


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--config", action="append", default=None, help="config file(s) (default: the build site)")
    ap.add_argument("--set", action="append", default=[], metavar="KEY=VALUE")
    ap.add_argument("--beams", type=int, default=None)
    ap.add_argument("--survey-seed", type=int, default=None)
    ap.add_argument("--map", type=Path, default=None, help="write the top-down map here (PNG)")
    args = ap.parse_args(argv)
    files = args.config or [str(ROOT / "config" / "scenarios" / "build.toml")]
    settings = load_settings(files, args.set).values
    truth = SiteMap.from_settings(settings)
    site = truth if args.survey_seed is None else truth.surveyed(args.survey_seed)
    try:
        plans = plan_build(site, settings, args.beams)
    except ValueError as error:
        print(f"build_plan: {error}", file=sys.stderr)
        return 2
    print("\n".join(describe(plans)))
    if args.map:
        print(f"map: {draw_plan(plans, site, settings, args.map, truth if site is not truth else None)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
