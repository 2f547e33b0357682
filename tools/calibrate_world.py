#!/usr/bin/env python3
"""Re-derive and report the world calibration against the paper's Tables I and II (§4.1).

The world's wrist stiffness, kinematic-error spread, slip and the base speed must make the
paper's open-loop phenomena appear at the paper's magnitudes:

  Table I (300 cm drive, no velocity control, follower SRR2K on the right):
    no delay:  per-run mean T_Z between -0.06 and -1.76 N·m, sigma 0.25-0.79 N·m
    delay 2 s: per-run mean T_Z about -2.1 N·m, sigma ~0.8-1.0 N·m, 1 run in 5 past 4.0 N·m
  Table II (±80 cm crab, no control): means ~5-15 N, sigma 5-12 N; with delay, failures (44.6 N).

Sign: this world reports the wrench the beam exerts on the gripper in the sensor frame
(x forward, y left, z up). With the follower on the right and ahead (it starts first), that
torque is positive (counter-clockwise seen from above, Fig. 4 top); the paper's Table I lists
the delayed runs as negative, so its sensor reports the opposite sign. The tool compares
magnitudes and prints both.

Each run imitates the executive without velocity control: the follower starts at t = 0, the
leader after the delay; both command the same body velocity until their own wheel odometry
says the distance is covered. The wrist F/T is sampled at timing's F/T rate and averaged over
ft_samples_per_action samples (the controller's view); statistics are over the averaged values
from 3 s after the leader starts to the first rover's stop, relative to the reading at rest
before the motion (the paper zeroes its references at the start).

Usage (from the repository root, after building build/dev-sim):
  PYTHONPATH=python:build/dev-sim/pythonpath .venv/bin/python tools/calibrate_world.py table1
  ... tools/calibrate_world.py crab --runs 6
  ... tools/calibrate_world.py table1 --set world.wrist.yaw_stiffness_nm_per_rad=180
  ... tools/calibrate_world.py one --seed 3 --delay-s 2     (one drive's averaged T_Z profile)

The calibration report (`report`): every world parameter with its source (physical, or fitted
and to which paper target), then every paper target measured over seeded runs through the real
executive (`rcc experiment`, fast mode) and in-process (the sensor-noise checks), each marked in or
out of its band. docs/world.md explains the choices; this report reproduces its numbers:
  .venv/bin/python tools/calibrate_world.py report --runs 50 --seed 90210 --held-out-seed 27182 --lcm-url URL \
      [--scenario config/scenarios/si_gains.toml]
"""

from __future__ import annotations

import argparse
import json
import math
import statistics
import sys
import time
from dataclasses import dataclass, field, asdict
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
PAPER = {
    "drive": {"delay_0s": "means -0.06 .. -1.76 N·m, sigma 0.25-0.79, no failure",
              "delay_2s": "means -2.03 .. -2.30 N·m, sigma 0.79-1.02, 1 Failure in 5"},
    "crab": {"delay_0s": "means ±1.48 .. ±15.56 N, sigma 6.66-12.38, no failure",
             "delay_2s": "means ±3.56 .. ±14.04 N, sigma 7.59-9.90, 2 Failures in 6"},
}


def _core():
    from rcc_supervisor import _core  # noqa: PLC0415 (needs the build's pythonpath)

    return _core


@dataclass
class RunResult:
    seed: int
    delay_s: float
    mean: float = 0.0
    std: float = 0.0
    max_abs: float = 0.0
    failed: bool = False
    fail_time_s: float | None = None
    distance_m: dict = field(default_factory=dict)
    sim_s: float = 0.0
    wall_s: float = 0.0
    series: list = field(default_factory=list)


def run_motion(
    motion: str = "drive",
    distance_m: float = 3.0,
    speed_cmps: float | None = None,
    delay_s: float = 2.0,
    seed: int = 1,
    overrides: list[str] | None = None,
    config_files: list[str] | None = None,
    keep_series: bool = False,
) -> RunResult:
    """One open-loop team motion ("drive" along x or "crab" along y; negative distance = back/right).

    Returns statistics of the follower's T_Z (drive) or F_Y (crab), N·m or N.
    """
    c = _core()
    files = config_files if config_files is not None else _default_files()
    cfg = c.load_config(files, [f"world.seed={seed}"] + list(overrides or []))
    world = c.make_world(cfg)
    dt = world.physics_dt_s()
    steps_per_ft = cfg.timing.physics_steps_per_ft_sample()
    per_action = cfg.timing.ft_samples_per_action
    configured = cfg.control.drive if motion == "drive" else cfg.control.crab
    speed = (speed_cmps if speed_cmps is not None else configured.base_speed_cmps) / 100.0
    sign = 1.0 if distance_m >= 0 else -1.0
    follower = c.RoverId.SRR2K if cfg.formation.leader == "srr" else c.RoverId.SRR
    leader = c.RoverId.SRR if follower == c.RoverId.SRR2K else c.RoverId.SRR2K
    threshold = cfg.safety.max_torque_z_nm if motion == "drive" else cfg.safety.max_force_y_n

    def reading(w):
        return w.torque_nm[2] if motion == "drive" else w.force_n[1]

    def command(rover, moving):
        v = speed * sign if moving else 0.0
        cmd = c.BodyVelocityCommand(v, 0.0, 0.0) if motion == "drive" else c.BodyVelocityCommand(0.0, v, 0.0)
        world.command_body_velocity(rover, cmd)

    # Steer to the motion's direction before the clock starts (a crab turns the wheels 90°).
    for rover in (leader, follower):
        command(rover, True)
    if motion == "crab":
        for rover in (leader, follower):
            world.command_wheels(rover, _steer_only(c, world, rover, math.copysign(math.pi / 2, sign)))
        world.step_n(int(3.0 / dt))
    for rover in (leader, follower):
        command(rover, False)
        world.reset_odometry(rover)

    # Reference: the averaged reading at rest.
    ref = 0.0
    for _ in range(per_action):
        world.step_n(steps_per_ft)
        ref += reading(world.read_wrench(follower)) / per_action

    t0 = time.perf_counter()
    start = world.time_s()
    moving = {leader: False, follower: False}
    done = {leader: False, follower: False}
    samples, values, times = [], [], []
    stop_time = None
    res = RunResult(seed=seed, delay_s=delay_s)
    over = 0
    while True:
        t = world.time_s() - start
        for rover, t_start in ((follower, 0.0), (leader, delay_s)):
            odo = world.odometry(rover)
            travelled = abs(odo.x_m if motion == "drive" else odo.y_m)
            if not done[rover] and travelled >= abs(distance_m):
                done[rover] = True
                if stop_time is None:
                    stop_time = t
            want = (t >= t_start) and not done[rover]
            if want != moving[rover]:
                command(rover, want)
                moving[rover] = want
        world.step_n(steps_per_ft)
        value = reading(world.read_wrench(follower)) - ref
        over = over + 1 if abs(value + ref) > threshold else 0
        if over >= cfg.safety.sustain_samples and not res.failed:
            res.failed = True
            res.fail_time_s = t
        samples.append(value)
        if len(samples) == per_action:
            values.append(sum(samples) / per_action)
            times.append(t)
            samples = []
        if all(done.values()) or t > abs(distance_m) / speed + delay_s + 30.0:
            break
    res.wall_s = time.perf_counter() - t0
    res.sim_s = world.time_s() - start
    window = [v for v, tt in zip(values, times) if delay_s + 3.0 <= tt <= (stop_time or tt)]
    if len(window) < 2:
        window = values
    res.mean = statistics.fmean(window)
    res.std = statistics.pstdev(window)
    res.max_abs = max(abs(v + ref) for v in values)
    for rover in (leader, follower):
        res.distance_m[str(rover).split(".")[-1]] = _travelled(world, rover, motion)
    if keep_series:
        res.series = list(zip(times, values))
    return res


def _steer_only(c, world, rover, angle):
    cmd = c.WheelCommand()
    cmd.steer_rad = [angle] * 4
    cmd.speed_radps = [0.0] * 4
    return cmd


def _travelled(world, rover, motion):
    truth = world.truth()
    return float(truth.rovers[int(rover)].chassis.position_m[0 if motion == "drive" else 1])


def _default_files() -> list[str]:
    files = [ROOT / "config" / name for name in ("rcc.toml", "world.toml")]
    return [str(f) for f in files if f.exists()]


def table(motion: str, runs: int, distance_m: float, overrides: list[str], speed: float | None,
          first_seed: int) -> dict:
    out = {"motion": motion, "distance_m": distance_m, "runs": {}}
    for delay in (0.0, 2.0):
        rows = []
        for k in range(runs):
            d = distance_m if motion == "drive" or k % 2 == 0 else -distance_m
            r = run_motion(motion, d, speed, delay, first_seed + k, overrides)
            rows.append(r)
            unit = "N·m" if motion == "drive" else "N"
            status = f"FAIL at {r.fail_time_s:.1f} s" if r.failed else "ok"
            print(f"  delay {delay:.0f} s  seed {r.seed:3d}  {d:+.2f} m  mean {r.mean:+6.2f} ± {r.std:4.2f} {unit}"
                  f"  max|.| {r.max_abs:5.2f}  {status}  sim {r.sim_s:5.1f} s wall {r.wall_s:4.1f} s",
                  flush=True)
        out["runs"][f"delay_{delay:.0f}s"] = [
            {k: v for k, v in asdict(r).items() if k != "series"} for r in rows
        ]
        fails = sum(r.failed for r in rows)
        means = [r.mean for r in rows]
        print(f"delay {delay:.0f} s: means {min(means):+.2f} .. {max(means):+.2f}, "
              f"sigma {min(r.std for r in rows):.2f}-{max(r.std for r in rows):.2f}, "
              f"failures {fails}/{runs}   (paper: {PAPER[motion][f'delay_{delay:.0f}s']}; "
              f"the paper's sensor has the opposite sign)")
    return out


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("what", choices=["table1", "crab", "one", "report"],
                        help="table1: 300 cm drives; crab: ±80 cm (open loop, in-process); "
                             "report: the calibration report")
    parser.add_argument("--lcm-url", default="udpm://239.255.76.67:7667?ttl=0", help="report: LCM URL")
    parser.add_argument("--scenario", action="append", default=[],
                        help="report: a config file over the defaults, e.g. config/scenarios/si_gains.toml")
    parser.add_argument("--runs", type=int, default=5)
    parser.add_argument("--seed", type=int, default=1, help="first seed (report: the seed the world was fitted at)")
    parser.add_argument("--held-out-seed", type=int, action="append", default=[],
                        help="report: a seed the fit did not use, measured beside --seed (repeatable)")
    parser.add_argument("--speed-cmps", default="config",
                        help="base speed V_B, cm/s, or 'config' (the default) for the motion's "
                             "control.drive/crab.base_speed_cmps")
    parser.add_argument("--delay-s", type=float, default=2.0, help="for 'one'")
    parser.add_argument("--set", action="append", default=[], help="config override key=value")
    parser.add_argument("--json", type=Path, default=None)
    args = parser.parse_args(argv)
    args.speed_cmps = None if args.speed_cmps == "config" else float(args.speed_cmps)
    if args.what == "report":
        import calibration_report  # noqa: PLC0415

        return calibration_report.main(args)
    if args.what == "one":
        r = run_motion("drive", 3.0, args.speed_cmps, args.delay_s, args.seed, args.set, keep_series=True)
        for t, v in r.series[:: 10]:
            print(f"{t:7.1f} {v:+.3f}")
        print(json.dumps({k: v for k, v in asdict(r).items() if k != "series"}, indent=1))
        return 0
    if args.what == "table1":
        out = table("drive", args.runs, 3.0, args.set, args.speed_cmps, args.seed)
    else:
        out = table("crab", args.runs, 0.8, args.set, args.speed_cmps, args.seed)
    if args.json:
        args.json.write_text(json.dumps(out, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
