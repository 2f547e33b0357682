#!/usr/bin/env python3
"""How far a beam-free rover's heading wanders in a straight drive, per disturbance source.

Law: two rovers without a beam, both commanded straight ahead at V_B for 1 m, keep their
headings unless something pushes their left and right wheels differently; a chassis turns on its
wheels' side slip (world.terrain.lateral_slip_per_traction), so a softer side slip lets the same
push turn it further. Two headings that differ by δ open the team's spacing by ~δ per metre driven,
and the storage alignment, which moves the team only, cannot close it (docs/world.md, "Side slip").
This prints, per disturbance source alone (every other source off, tools/disturbance_overrides.py)
and for all of them together, each rover's heading change over the 1 m at world seeds 1..N.

    .venv/bin/python tools/heading_wander.py                          # the default world
    .venv/bin/python tools/heading_wander.py --config config/scenarios/quickstep_world.toml
"""

from __future__ import annotations

import argparse
import math
from pathlib import Path

from disturbance_overrides import ERROR_FREE, OFF, only

ROOT = Path(__file__).resolve().parents[1]
DRIVE_M = 1.0


def heading_changes_deg(core, files: list[str], overrides: list[str], seed: int) -> tuple[float, float]:
    """(SRR, SRR2K) heading change in degrees over DRIVE_M at V_B, counter-clockwise positive."""
    config = core.load_config(files, ["world.start_grasped=false", *overrides, f"world.seed={seed}"])
    world = core.make_world(config)
    rovers = (core.RoverId.SRR, core.RoverId.SRR2K)
    speed_mps = config.control.drive.base_speed_cmps / 100.0
    yaw0 = [world.chassis_pose(r).yaw_rad() for r in rovers]
    for r in rovers:
        world.command_body_velocity(r, core.BodyVelocityCommand(speed_mps, 0.0, 0.0))
    world.step_n(round(DRIVE_M / speed_mps / world.physics_dt_s()))
    a, b = (math.degrees(world.chassis_pose(r).yaw_rad() - y) for r, y in zip(rovers, yaw0))
    return a, b


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--config", action="append", default=[], help="a config file over the defaults")
    parser.add_argument("--seeds", type=int, default=6, help="world seeds 1..N (default 6)")
    args = parser.parse_args()
    from rcc_supervisor import _core  # noqa: PLC0415

    files = [str(ROOT / "config" / n) for n in ("rcc.toml", "world.toml")] + args.config
    cases = {"all sources": [], **{f"{name} alone": only(name) for name in OFF}, "none": ERROR_FREE}
    print(f"heading change over {DRIVE_M:.0f} m at V_B, beam-free, deg (SRR/SRR2K per seed 1..{args.seeds})")
    for label, overrides in cases.items():
        rows = [heading_changes_deg(_core, files, overrides, seed) for seed in range(1, args.seeds + 1)]
        worst = max(abs(v) for row in rows for v in row)
        spread = max(abs(a - b) for a, b in rows)
        print(f"  {label:24s} largest |change| {worst:.2f}, largest difference {spread:.2f}: "
              + " ".join(f"{a:+.2f}/{b:+.2f}" for a, b in rows), flush=True)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
