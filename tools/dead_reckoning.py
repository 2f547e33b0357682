#!/usr/bin/env python3
"""How far a rover's wheel odometry is off after a long straight leg without a beam (the build's
returns; a carry's leader drives the same wheels): each rover, alone, commanded straight ahead at
`--speed-cmps` for `--distance-m` on the build site's sand, and its odometry (encoders, nominal
radius) compared with the truth at the end, in the rover's start frame: along-track, cross-track
and heading error, per world seed.

    .venv/bin/python tools/dead_reckoning.py --seeds 1 2 3 --distance-m 15
"""

from __future__ import annotations

import argparse
import math
import statistics
import sys
from pathlib import Path

from rcc_supervisor import _core

ROOT = Path(__file__).resolve().parents[1]
SRR, SRR2K = _core.RoverId.SRR, _core.RoverId.SRR2K


def leg(seed: int, distance_m: float, speed_mps: float, files: list[str]) -> dict[str, tuple[float, float, float]]:
    # the team stands at (-12, 6) m heading +x: the whole leg on open, furrowed sand, clear of the
    # rack and the structure
    world = _core.make_world(_core.load_config(files, [f"world.seed={seed}", "world.start_x_m=-12.0",
                                                             "world.start_y_m=6.0"]))
    start = {r: world.chassis_pose(r) for r in (SRR, SRR2K)}
    for r in (SRR, SRR2K):
        world.reset_odometry(r)
        world.command_body_velocity(r, _core.BodyVelocityCommand(speed_mps, 0.0, 0.0))
    world.step_n(int(round(distance_m / speed_mps / world.physics_dt_s())))
    out = {}
    for r, name in ((SRR, "srr"), (SRR2K, "srr2k")):
        p0, p1 = start[r], world.chassis_pose(r)
        yaw0 = p0.yaw_rad()
        dx, dy = p1.position_m[0] - p0.position_m[0], p1.position_m[1] - p0.position_m[1]
        along = math.cos(yaw0) * dx + math.sin(yaw0) * dy
        cross = -math.sin(yaw0) * dx + math.cos(yaw0) * dy
        o = world.odometry(r)
        dyaw = math.atan2(math.sin(p1.yaw_rad() - yaw0), math.cos(p1.yaw_rad() - yaw0))
        out[name] = (along - o.x_m, cross - o.y_m, dyaw - o.yaw_rad)
    return out


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--seeds", type=int, nargs="+", default=list(range(1, 11)))
    ap.add_argument("--distance-m", type=float, default=15.0)
    ap.add_argument("--speed-cmps", type=float, default=5.0)
    ap.add_argument("--config", action="append", default=None)
    args = ap.parse_args(argv)
    files = args.config or [str(ROOT / "config" / "scenarios" / "build.toml")]
    rows = []
    print("seed  rover  along_m  cross_m  heading_deg   (truth − odometry)")
    for seed in args.seeds:
        for name, (a, c, h) in leg(seed, args.distance_m, args.speed_cmps / 100.0, files).items():
            rows.append((a, c, h))
            print(f"{seed:4d}  {name:6s} {a:+7.3f}  {c:+7.3f}  {math.degrees(h):+8.2f}")
    med = [statistics.median(abs(r[k]) for r in rows) for k in range(3)]
    worst = [max(abs(r[k]) for r in rows) for k in range(3)]
    print(f"|error| median: along {med[0]:.3f} m, cross {med[1]:.3f} m, heading {math.degrees(med[2]):.2f} deg")
    print(f"|error| max:    along {worst[0]:.3f} m, cross {worst[1]:.3f} m, heading {math.degrees(worst[2]):.2f} deg")
    return 0


if __name__ == "__main__":
    sys.exit(main())
