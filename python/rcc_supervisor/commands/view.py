"""`rcc view RUN`: writes the run's Rerun recording (RUN/rcc.rrd: the 3D scene over simulated
time, camera images, fiducials, wrench and velocity series, the supervisor's decisions) and opens
the Rerun viewer on it when one can open (a display and the `rerun` viewer) unless --no-viewer.
RUN is a run folder (with rcc.lcmlog) or an .lcmlog file. Bad input: a message, exit 2."""

from __future__ import annotations

import sys
from pathlib import Path


def main(args) -> int:
    from ..viewers.rerun_view import open_viewer, write_recording
    from ..viewers.run_log import LogError, RunLog

    run = Path(args.run)
    log_path = run / "rcc.lcmlog" if run.is_dir() else run
    if not log_path.is_file():
        what = "a run folder without rcc.lcmlog" if run.is_dir() else "no such file or folder"
        print(f"rcc view: {args.run}: {what}", file=sys.stderr)
        return 2
    try:
        log = RunLog.load(log_path)
    except LogError as error:
        print(f"rcc view: {error}", file=sys.stderr)
        return 2
    out = Path(args.out) if args.out else log_path.with_suffix(".rrd")
    write_recording(log, out)
    first, last = log.sim_range_s
    print(f"wrote {out} ({last - first:.0f} s simulated; configuration from {log.config_source})")
    if args.no_viewer:
        return 0
    if open_viewer(out):
        print("opened the Rerun viewer")
    else:
        print(f"no viewer here (no display or no `rerun`): open it elsewhere with `rerun {out}`")
    return 0
