"""The run folder of `rcc run`, runs/<time>/, and its writer.

Contract:
  - RunFolder.create makes runs_dir/<YYYYmmdd-HHMMSS>; lcm-logger writes its LCM log, rcc.lcmlog.
  - write(summary, settings), after the mission: summary.json (NaN kept), config.toml (the
    effective configuration's listing), the pictures (mission/figures.py: map, wrench, state
    timeline), the top-down animation (topdown.gif) and a warning on stderr when the log has gaps
    (rcc_supervisor.log_gaps). Returns the files written, the log first. Never raises over a
    picture: a failed picture or animation is a warning, it must not hide the mission's outcome.
  - line(written) is the "run folder ..." line that names them.
"""

from __future__ import annotations

import json
import sys
import time
from dataclasses import dataclass
from pathlib import Path

from ..log_gaps import find_gaps, gap_lines
from ..mission.figures import mission_figures
from ..settings import Settings
from .run_log import LogError, RunLog


@dataclass(frozen=True)
class RunFolder:
    path: Path

    @staticmethod
    def create(runs_dir: str | Path) -> RunFolder:
        path = Path(runs_dir) / time.strftime("%Y%m%d-%H%M%S")
        path.mkdir(parents=True, exist_ok=True)
        return RunFolder(path)

    @property
    def log_path(self) -> Path:
        return self.path / "rcc.lcmlog"

    def write(self, summary: dict, settings: Settings) -> list[Path]:
        (self.path / "summary.json").write_text(json.dumps(summary, indent=2, allow_nan=True) + "\n")
        (self.path / "config.toml").write_text(settings.toml)
        written = [self.log_path, self.path / "summary.json", self.path / "config.toml"]
        try:
            log = RunLog.load(self.log_path)   # read once, for the pictures and the animation
        except LogError as error:
            print(f"rcc run: warning: {error}", file=sys.stderr)
            return written
        try:
            written += mission_figures(log, self.path, settings.values["world"], summary.get("steps", []))
        except Exception as error:  # pictures must never hide the outcome
            print(f"rcc run: warning: the pictures failed: {error}", file=sys.stderr)
        written += finish_run_folder(self.log_path, self.path, log)   # animation; warns when the log has gaps
        return written

    def line(self, written: list[Path]) -> str:
        return f"run folder {self.path}: " + ", ".join(p.name for p in written)


def finish_run_folder(log_path: Path, run_dir: Path, log: RunLog | None = None) -> list[Path]:
    """The animation from the log (read from log_path unless given), and the warning when the
    log has gaps."""
    from .animation import write_animation

    if log is None:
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
