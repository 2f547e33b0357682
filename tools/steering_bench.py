"""The formation steering's cost against the paper's law (docs/steering.md).

  python tools/steering_bench.py fast [--runs 5] [--lcm-port 56001]
      `rcc bench executive` (a 300 cm controlled drive in --fast) in each mode, interleaved
      paper, steering, paper, ...; prints the median µs per 5 ms physics step of each mode.
  python tools/steering_bench.py realtime [--seconds 60] [--lcm-port 56101]
      a carried drive paced at 1x real time for about `seconds`, in each mode; prints the loop's
      overruns (deadlines missed by more than one period) and period p99/max from RCC_LOOP_STATUS.
"""

from __future__ import annotations

import argparse
import json
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import rcc
from rcc_supervisor import processes
from rcc_supervisor.executive_link import ExecutiveLink

MODES = ("paper", "steering")


def url(port: int) -> str:
    return f"udpm://239.255.76.67:{port}?ttl=0"


def fast(runs: int, port: int) -> dict:
    per_step = {m: [] for m in MODES}
    with tempfile.TemporaryDirectory() as tmp:
        for i in range(runs):
            for mode in MODES:
                out = Path(tmp) / f"{mode}-{i}.json"
                subprocess.run([sys.executable, "-m", "rcc_supervisor.cli", "bench", "executive",
                                "--lcm-url", url(port), "--set", f"control.formation={mode}", "--json", str(out)],
                               check=True, capture_output=True, text=True, timeout=900)
                per_step[mode].append(json.loads(out.read_text())["us_per_physics_step"])
    medians = {m: statistics.median(v) for m, v in per_step.items()}
    for mode in MODES:
        print(f"{mode:9s} µs per physics step: median {medians[mode]:.1f} over {runs} runs "
              f"({', '.join(f'{v:.1f}' for v in per_step[mode])})")
    print(f"steering / paper: {medians['steering'] / medians['paper']:.3f}")
    return {"us_per_step": per_step, "median": medians}


def realtime(seconds: float, port: int) -> dict:
    out = {}
    for mode in MODES:
        statuses = []
        process = processes.start_executive(url(port), None, [f"control.formation={mode}"],
                                            extra=["--realtime", "1"], exit_with_parent=True)
        try:
            with ExecutiveLink(url(port)) as link:
                link.wait_for_executive(30.0)
                link.start_heartbeat()
                sub = link.lc.subscribe("RCC_LOOP_STATUS", lambda _c, d: statuses.append(rcc.loop_status_t.decode(d)))
                exchange = link.request(rcc.command_t.KIND_DRIVE, distance_m=0.024 * seconds, velocity_control=True)
                assert exchange.ack.accepted, exchange.ack.reason
                started = time.monotonic()
                result = link.wait_result(exchange, seconds * 3 + 60)
                link.spin(0.5)
                link.lc.unsubscribe(sub)
        finally:
            processes.stop_process(process)
        last = statuses[-1]
        out[mode] = {"wall_s": time.monotonic() - started, "overruns": last.overruns,
                     "period_p99_s": last.period_p99_s, "period_max_s": last.period_max_s,
                     "motion_done": result.status == rcc.motion_result_t.STATUS_DONE}
        print(f"{mode:9s} {out[mode]['wall_s']:.0f} s at 1x: overruns {last.overruns}, period p99 "
              f"{last.period_p99_s * 1e3:.2f} ms, max {last.period_max_s * 1e3:.2f} ms")
    return out


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    sub = parser.add_subparsers(dest="what", required=True)
    f = sub.add_parser("fast")
    f.add_argument("--runs", type=int, default=5)
    f.add_argument("--lcm-port", type=int, default=56001)
    r = sub.add_parser("realtime")
    r.add_argument("--seconds", type=float, default=60.0)
    r.add_argument("--lcm-port", type=int, default=56101)
    args = parser.parse_args()
    if args.what == "fast":
        fast(args.runs, args.lcm_port)
    else:
        realtime(args.seconds, args.lcm_port)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
