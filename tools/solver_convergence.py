#!/usr/bin/env python3
"""How far QuickStep's unconverged solution lets one rover outrun the other.

Law: on flat, error-free sand (no roughness, no soil field, no drive ripple, no radius or steering errors) both
rovers driven open loop at the same commanded speed must keep their spacing; any advance of one
over the other is made by the solver (ODE's QuickStep stops after a fixed number of iterations).
The converged value is ~0 (150 iterations at 5 ms: +0.02 mm per 28 s). Nor may either chassis
turn: both yaw the same way when QuickStep splits the wheels' traction unevenly between left and
right (the force-dependent slip makes that a speed difference), and the wrists read the creep as
twist. This prints, per (physics step, iterations), SRR2K's advance over SRR and the two chassis'
mean yaw change after 28 s at 2 cm/s over three seeds, and the wall time per step (pinned to one
core, in process, no LCM). An iteration count of "direct" steps with dWorldStep (ODE's Dantzig
LCP, world.solver.stepper = "direct"): the converged reference.

`--relaxation` measures instead how fast a held twist relaxes: the follower drives 2 s alone (a
~4.6 cm lead, ~3 N·m of T_Z), then both drive on at V_B for 120 s on the same error-free sand. A
chassis under a steady wrist torque yaws on its lateral slip and unwinds the twist; this prints
the follower's T_Z and both chassis' yaw every 30 s, per cell.

    .venv/bin/python tools/solver_convergence.py                  # the default grid
    .venv/bin/python tools/solver_convergence.py --grid 0.005:60 0.0025:40 0.005:direct
    .venv/bin/python tools/solver_convergence.py --relaxation --grid 0.005:40 0.005:direct

`--rest` measures a team at rest on the default sand for 20 s, per cell and seed: the steps on
which the direct stepper's LCP failed (World::solver_failed_steps) and how far either chassis
crept. `--set KEY=VALUE` overrides config for every cell in every mode (e.g. the direct step's
rest-slip floor).

    .venv/bin/python tools/solver_convergence.py --rest --seeds 12 --grid 0.005:40 0.005:direct
    .venv/bin/python tools/solver_convergence.py --rest --seeds 12 --grid 0.005:direct \
        --set world.solver.direct_rest_slip_speed_mps=0
"""

from __future__ import annotations

import argparse
import os
import statistics
import time
from pathlib import Path

from disturbance_overrides import ERROR_FREE  # tools/ is on sys.path when this runs as a script

ROOT = Path(__file__).resolve().parents[1]


def cell_world(core, dt_s: float, iterations: str, seed: int, overrides: list[str]):
    """The world of one grid cell: QuickStep with that many iterations, or "direct" (dWorldStep),
    at step dt_s and world seed `seed`, with `overrides` on the defaults. Returns (config, world)."""
    files = [str(ROOT / "config" / n) for n in ("rcc.toml", "world.toml")]
    solver = (["world.solver.stepper=direct"] if iterations == "direct"
              else [f"world.solver.quickstep_iterations={iterations}"])
    config = core.load_config(files, overrides + solver + [f"timing.physics_dt_s={dt_s}", f"world.seed={seed}"])
    return config, core.make_world(config)


def advance_mm(core, dt_s: float, iterations: str, seed: int, extra: list[str],
               drive_s: float = 28.0) -> tuple[float, float, float]:
    _config, world = cell_world(core, dt_s, iterations, seed, ERROR_FREE + extra)
    rovers = (core.RoverId.SRR, core.RoverId.SRR2K)
    x0 = [world.chassis_pose(r).position_m[0] for r in rovers]
    yaw0 = [world.chassis_pose(r).yaw_rad() for r in rovers]
    for r in rovers:
        world.command_body_velocity(r, core.BodyVelocityCommand(0.02, 0.0, 0.0))
    steps = round(drive_s / world.physics_dt_s())
    started = time.perf_counter()
    world.step_n(steps)
    us_per_step = (time.perf_counter() - started) / steps * 1e6
    x1 = [world.chassis_pose(r).position_m[0] for r in rovers]
    yaw1 = [world.chassis_pose(r).yaw_rad() for r in rovers]
    yaw_mrad = sum(b - a for a, b in zip(yaw0, yaw1)) / 2 * 1000.0
    return ((x1[1] - x0[1]) - (x1[0] - x0[0])) * 1000.0, us_per_step, yaw_mrad


def at_rest(core, dt_s: float, iterations: str, seed: int, extra: list[str]) -> tuple[int, int, float]:
    """(failed steps, steps, the larger chassis' creep in mm) over 20 s at rest after settling."""
    _config, world = cell_world(core, dt_s, iterations, seed, extra)
    rovers = (core.RoverId.SRR, core.RoverId.SRR2K)
    start = [world.chassis_pose(r).position_m for r in rovers]
    failed0, steps0 = world.solver_failed_steps(), world.step_count()
    world.step_n(round(20.0 / world.physics_dt_s()))
    creep = max(((world.chassis_pose(r).position_m[0] - p[0]) ** 2 + (world.chassis_pose(r).position_m[1] - p[1]) ** 2)
                ** 0.5 for r, p in zip(rovers, start))
    return world.solver_failed_steps() - failed0, world.step_count() - steps0, creep * 1000.0


def relaxation(core, dt_s: float, iterations: str, extra: list[str], seed: int = 1) -> list[str]:
    config, world = cell_world(core, dt_s, iterations, seed, ERROR_FREE + extra)
    v = config.control.drive.base_speed_cmps / 100.0
    leader, follower = core.RoverId.SRR, core.RoverId.SRR2K
    world.command_body_velocity(follower, core.BodyVelocityCommand(v, 0.0, 0.0))
    world.step_n(round(2.0 / world.physics_dt_s()))
    world.command_body_velocity(leader, core.BodyVelocityCommand(v, 0.0, 0.0))
    out = []
    for k in range(5):
        yaw = [world.chassis_pose(r).yaw_rad() * 1000.0 for r in (leader, follower)]
        out.append(f"{30 * k:3d} s: T_Z {world.true_wrench(follower).torque_nm[2]:+.2f} N·m, "
                   f"yaw {yaw[0]:+.1f} / {yaw[1]:+.1f} mrad")
        if k < 4:
            world.step_n(round(30.0 / world.physics_dt_s()))
    return out


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--grid", nargs="+",
                        default=["0.0025:40", "0.005:40", "0.005:50", "0.005:60", "0.005:150", "0.005:direct"],
                        metavar="DT_S:ITERATIONS", help="physics steps and iteration counts (or 'direct') to measure")
    parser.add_argument("--seeds", type=int, default=3, help="world seeds 1..N (default 3)")
    parser.add_argument("--relaxation", action="store_true",
                        help="how fast a held twist relaxes (world seed 1) instead of the advance")
    parser.add_argument("--rest", action="store_true",
                        help="a team at rest for 20 s: failed LCP steps and creep, instead of the advance")
    parser.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                        help="config override for every cell, in every mode (repeatable)")
    args = parser.parse_args()
    try:
        os.sched_setaffinity(0, {sorted(os.sched_getaffinity(0))[-1]})
    except (AttributeError, OSError):
        pass
    from rcc_supervisor import _core as core  # noqa: PLC0415

    if args.rest:
        for cell in args.grid:
            dt_text, it_text = cell.split(":")
            rows = [at_rest(core, float(dt_text), it_text, s, args.set) for s in range(1, args.seeds + 1)]
            failed, steps = sum(r[0] for r in rows), sum(r[1] for r in rows)
            creeps = [r[2] for r in rows]
            print(f"{float(dt_text) * 1000:.2f} ms, {it_text}: LCP failed on {failed} of {steps} steps "
                  f"({100.0 * failed / steps:.2f} %); creep in 20 s {min(creeps):.2f}-{max(creeps):.2f} mm "
                  f"(seeds 1..{args.seeds})")
        return 0
    if args.relaxation:
        for cell in args.grid:
            dt_text, it_text = cell.split(":")
            print(f"{float(dt_text) * 1000:.2f} ms, {it_text}: " + "; ".join(relaxation(core, float(dt_text), it_text, args.set)))
        return 0
    print(f"{'step':>8} {'iterations':>10} {'SRR2K ahead, mm / 28 s (median, seeds 1..' + str(args.seeds) + ')':>46} "
          f"{'chassis yaw, mrad / 28 s':>25} {'µs/step':>8}")
    for cell in args.grid:
        dt_text, it_text = cell.split(":")
        rows = [advance_mm(core, float(dt_text), it_text, s, args.set) for s in range(1, args.seeds + 1)]
        print(f"{float(dt_text) * 1000:6.2f}ms {it_text:>10} {statistics.median(r[0] for r in rows):>+46.2f} "
              f"{statistics.median(r[2] for r in rows):>+25.2f} {statistics.median(r[1] for r in rows):>8.1f}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
