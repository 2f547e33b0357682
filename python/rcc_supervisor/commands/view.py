"""`rcc view RUN`: writes the run's Rerun recording (RUN/rcc.rrd: the 3D scene over simulated
time, camera images, fiducials, wrench and velocity series, the supervisor's decisions) and opens
the Rerun viewer on it when one can open (a display and the `rerun` viewer) unless --no-viewer.
`--web [PORT]` serves it to a browser instead: Rerun's web viewer on http://127.0.0.1:PORT and
the recording over gRPC on PORT+1, until Ctrl-C or SIGTERM, which stop the server child too.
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
    if args.web is not None:
        return serve(out, args.web)
    if open_viewer(out):
        print("opened the Rerun viewer")
    else:
        print(f"no viewer here (no display or no `rerun`): open it elsewhere with `rerun {out}`")
    return 0


class _Terminated(BaseException):
    """SIGTERM, raised in the main thread like KeyboardInterrupt for SIGINT."""


def _raise_terminated(_signum, _frame):
    raise _Terminated()


def serve(rrd: Path, web_port: int) -> int:
    """The recording to a browser until Ctrl-C (exit 130) or SIGTERM (143); the server child is
    stopped on either, and this command ends when the child does."""
    import signal

    from .. import processes
    from ..viewers.rerun_view import serve_web, web_url

    server = serve_web(rrd, web_port, web_port + 1, rrd.with_suffix(".web.log"))
    print(f"serving {rrd} to a browser: {web_url(web_port, web_port + 1)} (Ctrl-C stops it; "
          f"the server's output: {rrd.with_suffix('.web.log')})", flush=True)
    previous = signal.signal(signal.SIGTERM, _raise_terminated)
    try:
        code = server.wait()
        print(f"rcc view: the Rerun server exited with {code}", file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        return 130
    except _Terminated:
        return 143
    finally:
        processes.stop_process(server)
        signal.signal(signal.SIGTERM, previous)
