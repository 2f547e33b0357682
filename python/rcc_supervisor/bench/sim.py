"""`rcc bench sim`: speed of the simulated world's physics alone, one core.

The scene is the Table I drive: both rovers carry the beam 300 cm forward at the base speed
(control.drive.base_speed_cmps), the leader starting formation.leader_delay_s late, open loop,
at the default physics step (timing.physics_dt_s). The F/T sensors are read at the F/T rate as
the executive would (timing.physics_steps_per_ft_sample()), which is part of the plant's cost.
Building the world (height map, settling) is not timed.

JSON (these keys, plus a `meta` block):
    {"real_time_factor": simulated s per wall s, "physics_dt_s": ..., "us_per_physics_step": ...}
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[3]


def _core():
    from rcc_supervisor import _core  # noqa: PLC0415 (compiled module, imported on use)

    return _core


def pin_one_core() -> str:
    try:
        cpus = sorted(os.sched_getaffinity(0))
        os.sched_setaffinity(0, {cpus[-1]})
        return f"pinned to cpu {cpus[-1]}"
    except (AttributeError, OSError) as error:  # not Linux, or not allowed
        return f"not pinned ({error})"


def default_config_files() -> list[str]:
    files = [ROOT / "config" / name for name in ("rcc.toml", "world.toml")]
    return [str(f) for f in files if f.exists()]


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--json", metavar="FILE", help="write the results as JSON to FILE")
    from ..cli import add_config_options

    add_config_options(parser)   # no --config: config/rcc.toml and config/world.toml
    parser.add_argument("--distance-m", type=float, default=3.0, help="drive length, m (default 3.0)")
    parser.add_argument("--seed", type=int, default=1, help="world seed (default 1)")


def run(args: argparse.Namespace) -> int:
    core = _core()
    pinned = pin_one_core()
    files = args.config or default_config_files()
    config = core.load_config(files, [f"world.seed={args.seed}"] + list(args.overrides))
    world = core.make_world(config)
    dt = world.physics_dt_s()
    per_ft = config.timing.physics_steps_per_ft_sample()
    speed = config.control.drive.base_speed_cmps / 100.0
    delay = config.formation.leader_delay_s
    leader = core.RoverId.SRR if config.formation.leader == "srr" else core.RoverId.SRR2K
    follower = core.RoverId.SRR2K if leader == core.RoverId.SRR else core.RoverId.SRR
    drive = core.BodyVelocityCommand(speed, 0.0, 0.0)
    halt = core.BodyVelocityCommand(0.0, 0.0, 0.0)

    world.command_body_velocity(follower, drive)
    steps = 0
    leader_started = False
    done = {leader: False, follower: False}
    start_wall = time.perf_counter()
    start_sim = world.time_s()
    while not all(done.values()):
        if not leader_started and world.time_s() - start_sim >= delay:
            world.command_body_velocity(leader, drive)
            leader_started = True
        world.step_n(per_ft)
        steps += per_ft
        world.read_wrench(leader)
        world.read_wrench(follower)
        for rover in (leader, follower):
            if not done[rover] and world.odometry(rover).x_m >= args.distance_m:
                world.command_body_velocity(rover, halt)
                done[rover] = True
        if world.time_s() - start_sim > args.distance_m / speed + delay + 60.0:
            break  # a stuck rover must not hang the benchmark
    wall = time.perf_counter() - start_wall
    simulated = world.time_s() - start_sim
    result = {
        "real_time_factor": simulated / wall,
        "physics_dt_s": dt,
        "us_per_physics_step": wall / steps * 1e6,
        "meta": {
            "simulated_s": simulated,
            "wall_s": wall,
            "physics_steps": steps,
            "base_speed_cmps": speed * 100.0,
            "leader_delay_s": delay,
            "distance_m": args.distance_m,
            "config_files": files,
            "cpu": pinned,
        },
    }
    print(f"sim: {simulated:.1f} s simulated in {wall:.2f} s wall: real-time factor "
          f"{result['real_time_factor']:.1f}, {result['us_per_physics_step']:.1f} µs per "
          f"{dt * 1000:.2f} ms step ({pinned})")
    if args.json:
        Path(args.json).write_text(json.dumps(result, indent=2) + "\n")
    return 0


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="rcc bench sim", description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    add_arguments(parser)
    return run(parser.parse_args(argv))


if __name__ == "__main__":
    sys.exit(main())
