"""`rcc`: the command-line front of the RCC supervisor and its tools.

Every subcommand that talks to the executive takes --lcm-url; those that start one take
--config FILE (repeatable) and --set key=value (repeatable), validated exactly as the executive
validates them, and --seed where randomness is involved.
"""

from __future__ import annotations

import argparse
import importlib
import sys

from . import __version__
from .executive_link import DEFAULT_LCM_URL

# Benchmarks: name -> module with add_arguments(parser) and run(args) -> int.
BENCHMARKS = {
    "sim": ("rcc_supervisor.bench.sim", "real-time factor of the ODE world on a 300 cm two-rover drive"),
    "vision": ("rcc_supervisor.bench.vision", "stereo fiducial accuracy over range/heading, and speed"),
    "executive": ("rcc_supervisor.bench.executive",
                  "real-time factor of the executive on a 300 cm controlled drive over LCM"),
}


def add_lcm_url(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--lcm-url", default=DEFAULT_LCM_URL,
                        help=f"LCM provider URL (default {DEFAULT_LCM_URL})")


def add_config_options(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--config", action="append", default=[], metavar="FILE",
                        help="TOML file applied over the defaults (repeatable, in order)")
    parser.add_argument("--set", action="append", default=[], dest="overrides", metavar="KEY=VALUE",
                        help="override one config value, e.g. --set control.drive.kp_cmps_per_nm=0.5")


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="rcc", description="Robotic Construction Crew: supervisor, experiments and tools")
    parser.add_argument("--version", action="version", version=f"rcc {__version__}")
    sub = parser.add_subparsers(dest="command", required=True, metavar="SUBCOMMAND")

    ping = sub.add_parser("ping", help="find the executive over LCM, print its version and round trip")
    add_lcm_url(ping)
    ping.add_argument("--timeout-s", type=float, default=2.0, help="how long to wait for an answer")
    ping.add_argument("--count", type=int, default=5, help="pings to send (median round trip)")
    ping.set_defaults(handler="rcc_supervisor.commands.ping:main")

    run = sub.add_parser("run", help="the main job: start the executive and run the single-beam mission")
    add_lcm_url(run)
    add_config_options(run)
    run.add_argument("--seed", type=int, default=7, help="the one seed of the run")
    run.add_argument("--timeout-s", type=float, default=30.0, help="executive start-up timeout")
    run.add_argument("--runs-dir", default="runs", help="where the run folder is written")
    run.add_argument("--realtime", type=float, nargs="?", const=1.0, default=None, metavar="FACTOR",
                     help="pace the executive to the wall clock (FACTOR x real time; default 1)")
    run.add_argument("--procedure", choices=["described", "previous"], default="described",
                     help="the alignment procedure of §4.2 (default: the described one)")
    run.set_defaults(handler="rcc_supervisor.commands.run:main")

    experiment = sub.add_parser("experiment", help="reproduce the paper's Tables I, II (§4.1) and III (§4.2)")
    experiment.add_argument("table", choices=["table1", "table2", "table3"],
                            help="table1: 300 cm drives; table2: +-80 cm crabs; table3: alignment and placement")
    add_lcm_url(experiment)
    add_config_options(experiment)
    experiment.add_argument("--seed", type=int, default=7, help="the one seed of the experiment")
    experiment.add_argument("--runs", type=int, default=None,
                            help="repetitions per distance and condition (paper: 5 drives, 3 crabs)")
    experiment.add_argument("--json", metavar="FILE", help="write every run's numbers as JSON")
    experiment.add_argument("--plot", metavar="DIR", help="write the analogues of Figures 5-8 as PNG")
    experiment.add_argument("--conditions", default=None,
                            help="table1/2: comma-separated subset of velocity_control, "
                                 "no_control_no_delay, no_control_delay (default: all three)")
    experiment.add_argument("--trials", type=int, default=None,
                            help="table3: alignment trials per procedure (default 17, the paper's count)")
    experiment.add_argument("--procedure", choices=["described", "previous", "both"], default="both",
                            help="table3: the described procedure of §3.2.1, the previous one of §4.2, or both")
    experiment.add_argument("--max-angle-deg", type=float, default=15.0,
                            help="table3: initial relative angle drawn from ±this (degrees)")
    experiment.set_defaults(handler="rcc_supervisor.commands.experiment:main")

    observe = sub.add_parser("observe", help="one stereo observation of the fiducials by a running executive")
    add_lcm_url(observe)
    observe.add_argument("--rover", choices=["srr", "srr2k", "both"], default="srr")
    observe.add_argument("--png", metavar="DIR", help="save the annotated left and right images here")
    observe.add_argument("--repeats", type=int, default=0,
                         help="attempts before 'not visible' (0: the config's vision.max_attempts)")
    observe.add_argument("--timeout-s", type=float, default=5.0, help="how long to look for the executive")
    observe.set_defaults(handler="rcc_supervisor.commands.observe:main")

    spy = sub.add_parser("spy", help="live terminal view of every LCM channel (rate, last message)")
    add_lcm_url(spy)
    spy.add_argument("--duration-s", type=float, default=None, help="stop after this long")
    spy.add_argument("--period-s", type=float, default=1.0, help="screen refresh period")
    spy.set_defaults(handler="rcc_supervisor.commands.spy:main")

    log = sub.add_parser("log", help="read an lcm-logger log: summary or plots")
    log_sub = log.add_subparsers(dest="log_command", required=True, metavar="ACTION")
    log_summary = log_sub.add_parser("summary", help="per-channel counts and the motion results")
    log_summary.add_argument("file")
    log_summary.set_defaults(handler="rcc_supervisor.commands.log:main")
    log_plot = log_sub.add_parser("plot", help="wrench and velocity against time (PNG)")
    log_plot.add_argument("file")
    log_plot.add_argument("--out", default=".", help="directory for the PNG files")
    log_plot.set_defaults(handler="rcc_supervisor.commands.log:main")

    bench = sub.add_parser("bench", help="benchmarks (speed is measured here, never in tests)")
    bench_sub = bench.add_subparsers(dest="bench", required=True, metavar="BENCHMARK")
    for name, (module_name, help_text) in BENCHMARKS.items():
        try:
            module = importlib.import_module(module_name)
        except ImportError as error:
            if error.name != module_name:
                raise
            continue  # that benchmark is not part of this build
        bench_parser = bench_sub.add_parser(name, help=help_text)
        module.add_arguments(bench_parser)
        bench_parser.set_defaults(handler=f"{module_name}:run")
    return parser


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    module_name, function_name = args.handler.split(":")
    handler = getattr(importlib.import_module(module_name), function_name)
    try:
        return int(handler(args) or 0)
    except KeyboardInterrupt:
        print("rcc: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
