"""`rcc bench executive --json FILE`: the executive's real-time factor on one 300 cm drive with
velocity control, in --fast, with every LCM message published (a real supervisor over LCM)."""

from __future__ import annotations

import json
import sys
import time

import rcc

from .. import processes
from ..executive_link import ExecutiveLink


def add_arguments(parser) -> None:
    from ..cli import add_config_options, add_lcm_url

    add_lcm_url(parser)
    add_config_options(parser)
    parser.add_argument("--seed", type=int, default=7, help="world seed (default 7)")
    parser.add_argument("--distance-m", type=float, default=3.0,
                        help="length of the controlled drive, m (default 3.0, the paper's 300 cm)")
    parser.add_argument("--json", metavar="FILE", help="write the figures as JSON")


def run(args) -> int:
    from ..config import load_config

    overrides = [f"world.seed={args.seed}", *args.overrides]
    config = load_config(args.config, overrides)
    executive = processes.start_executive(args.lcm_url, args.config, overrides)
    try:
        with ExecutiveLink(args.lcm_url) as link:
            link.wait_for_executive(30.0)
            link.start_heartbeat()
            started = time.perf_counter()
            exchange = link.request(rcc.command_t.KIND_DRIVE, distance_m=args.distance_m,
                                    velocity_control=True)
            if not exchange.ack.accepted:
                print(f"rcc bench executive: drive refused: {exchange.ack.reason}", file=sys.stderr)
                return 1
            result = link.wait_result(exchange, 900.0)
            wall_s = time.perf_counter() - started
            link.stop_heartbeat()
    finally:
        processes.stop_process(executive)
    # The motion's simulated span plus the half second the world settles after it.
    simulated_s = result.duration_s + 0.5
    dt = config.timing.physics_dt_s
    figures = {
        "real_time_factor": simulated_s / wall_s,
        "physics_dt_s": dt,
        "us_per_physics_step": wall_s / (simulated_s / dt) * 1e6,
        "simulated_s": simulated_s,
        "wall_s": wall_s,
        "motion_status": int(result.status),
        "motion_reason": result.reason,
        "lcm_publishing": True,
    }
    print(f"executive: {simulated_s:.1f} s simulated in {wall_s:.2f} s wall = "
          f"{figures['real_time_factor']:.1f}x real time, {figures['us_per_physics_step']:.1f} µs "
          f"per {dt * 1e3:.1f} ms physics step (control, F/T and LCM publishing included)")
    if args.json:
        with open(args.json, "w") as out:
            json.dump(figures, out, indent=2)
            out.write("\n")
    return 0
