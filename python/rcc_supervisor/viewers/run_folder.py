"""What `rcc run` adds to its run folder after the mission (one call, so the mission's code stays
its own): the top-down animation (topdown.gif) and a warning on stderr when the log has gaps
(rcc_supervisor.log_gaps). Never raises: a failed picture must not hide the mission's outcome."""

from __future__ import annotations

import sys
from pathlib import Path

from ..log_gaps import find_gaps, gap_lines


def finish_run_folder(log_path: Path, run_dir: Path) -> list[Path]:
    from .animation import write_animation
    from .run_log import LogError, RunLog

    try:
        log = RunLog.load(log_path)
    except LogError as error:
        print(f"rcc run: warning: {error}", file=sys.stderr)
        return []
    problems = gap_lines(find_gaps((e.channel, e.message) for e in log.events))
    if problems:
        print(f"rcc run: warning: the LCM log {log_path} has gaps (lcm-logger missed messages):", file=sys.stderr)
        for line in problems:
            print(f"  {line}", file=sys.stderr)
    written = []
    try:
        written.append(write_animation(log, run_dir / "topdown.gif"))
    except Exception as error:  # the animation must never hide the outcome
        print(f"rcc run: warning: the animation failed: {error}", file=sys.stderr)
    return written
