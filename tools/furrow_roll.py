#!/usr/bin/env python3
"""How the pit's furrows disturb a crab and not a drive (docs/world.md, "Furrows").

For each world seed, with and without the furrows, the team drives along them (+x) or crabs
across them (+y) at 2 cm/s on otherwise ideal sand (no isotropic roughness, no soil variation,
no radius errors), and after 6 s under way the script prints over 30 s: the σ of SRR's chassis
roll and pitch (degrees) and the σ of SRR2K's wrist F_Y (N). The world is stepped directly
through the bindings (no executive, no control): this isolates the terrain's part.

    .venv/bin/python tools/furrow_roll.py --seeds 1 2 3 --furrows-m 0 0.004
"""

from __future__ import annotations

import argparse
import math
from pathlib import Path

import numpy as np

from rcc_supervisor import _core

ROOT = Path(__file__).resolve().parents[1]
IDEAL_SAND = ["world.terrain.roughness_rms_m=0", "world.soil.slip_log_sigma=0",
              "world.kinematic_error.wheel_radius_sigma=0", "world.srr.wheel_radius_bias=0",
              "world.srr2k.wheel_radius_bias=0"]
MOTIONS = {"drive along": (0.02, 0.0), "crab across": (0.0, 0.02)}


def spreads(seed: int | None, furrows_m: float, velocity_mps: tuple[float, float]) -> tuple[float, float, float]:
    """σ of SRR's chassis roll and pitch (degrees) and of SRR2K's wrist F_Y (N) over 30 s of a team
    motion at `velocity_mps` (x, y) on otherwise ideal sand; seed None keeps config/world.toml's."""
    seed_override = [] if seed is None else [f"world.seed={seed}"]
    config = _core.load_config([str(ROOT / "config" / "world.toml")],
                               [*IDEAL_SAND, f"world.furrows.rms_m={furrows_m}", *seed_override])
    world = _core.make_world(config)
    for rover in (_core.RoverId.SRR, _core.RoverId.SRR2K):
        world.command_body_velocity(rover, _core.BodyVelocityCommand(*velocity_mps, 0.0))
    steps = round(0.1 / world.physics_dt_s())
    world.step_n(60 * steps)
    roll, pitch, force_y = [], [], []
    for _ in range(300):
        world.step_n(steps)
        r = world.truth().rovers[0].chassis.rotation
        roll.append(math.degrees(math.atan2(r[2][1], r[2][2])))
        pitch.append(math.degrees(math.asin(-r[2][0])))
        force_y.append(world.read_wrench(_core.RoverId.SRR2K).force_n[1])
    return float(np.std(roll)), float(np.std(pitch)), float(np.std(force_y))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--seeds", type=int, nargs="+", default=[1, 2, 3])
    parser.add_argument("--furrows-m", type=float, nargs="+", default=[0.0, 0.004])
    args = parser.parse_args()
    print("| seed | furrows RMS | motion | roll σ (°) | pitch σ (°) | SRR2K F_Y σ (N) |")
    print("| --- | --- | --- | --- | --- | --- |")
    for seed in args.seeds:
        for furrows_m in args.furrows_m:
            for name, velocity in MOTIONS.items():
                roll, pitch, force_y = spreads(seed, furrows_m, velocity)
                print(f"| {seed} | {furrows_m * 1000:.1f} mm | {name} | {roll:.3f} | {pitch:.3f} | {force_y:.2f} |")


if __name__ == "__main__":
    main()
