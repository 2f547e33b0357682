"""`rcc bench executive --json FILE`: the executive's real-time factor on one 300 cm drive with
velocity control, in --fast, with every LCM message published (a real supervisor over LCM)."""

from __future__ import annotations

import json
import sys
import time

import rcc

from ..executive_session import ExecutiveSession


def add_arguments(parser) -> None:
    from ..cli import add_config_options, add_lcm_url

    add_lcm_url(parser)
    add_config_options(parser)
    parser.add_argument("--seed", type=int, default=7, help="world seed (default 7)")
    parser.add_argument("--distance-m", type=float, default=3.0,
                        help="length of the controlled drive, m (default 3.0, the paper's 300 cm)")
    parser.add_argument("--json", metavar="FILE", help="write the figures as JSON")


def run(args) -> int:
    from ..settings import load_settings

    overrides = [f"world.seed={args.seed}", *args.overrides]
    values = load_settings(args.config, overrides).values
    with ExecutiveSession(args.lcm_url, args.config, overrides) as session:
        link = session.link
        started = time.perf_counter()
        exchange = link.request(rcc.command_t.KIND_DRIVE, distance_m=args.distance_m,
                                velocity_control=True)
        if not exchange.ack.accepted:
            print(f"rcc bench executive: drive refused: {exchange.ack.reason}", file=sys.stderr)
            return 1
        result = link.wait_result(exchange, 900.0)
        wall_s = time.perf_counter() - started
    # The motion's simulated span plus the half second the world settles after it.
    simulated_s = result.duration_s + 0.5
    dt = float(values["timing"]["physics_dt_s"])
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
