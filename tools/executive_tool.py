"""The command line and the executive of the tools that measure through a real rcc-executive
(carried_drive_drift.py, crab_start_swing.py): every such tool takes its own LCM URL (a free port,
so it runs beside tests and campaigns) and config files over the defaults, resolved to absolute
paths for the executive."""

from __future__ import annotations

import argparse
from pathlib import Path


def parser(doc: str) -> argparse.ArgumentParser:
    """An argument parser described by the first paragraph of `doc`, with --lcm-url and --config."""
    out = argparse.ArgumentParser(description=doc.split("\n\n")[0])
    out.add_argument("--lcm-url", required=True, help="an LCM URL of this run's own (a free port)")
    out.add_argument("--config", action="append", default=[], help="a config file over the defaults")
    return out


def config_files(args: argparse.Namespace) -> list[str]:
    return [str(Path(f).resolve()) for f in args.config]


def session(args: argparse.Namespace):
    """A running executive on args.lcm_url with args.config, stopped when the block ends."""
    from rcc_supervisor.executive_session import ExecutiveSession  # noqa: PLC0415

    return ExecutiveSession(args.lcm_url, config_files(args), exit_with_parent=True)
