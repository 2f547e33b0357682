"""`rcc`: the command-line front of the RCC supervisor and its tools.

Every subcommand that talks to the executive takes --lcm-url; every one that loads a configuration
takes --config FILE (repeatable) and --set key=value (repeatable), validated exactly as the
executive validates them, and --seed where randomness is involved. One style for every option:
help text on each; a quantity's unit ends its name, in SI (-m, -s; angles in -deg), as the
config keys do. One vocabulary: --out-dir DIR is the folder a command writes its files into,
--out FILE the one file it writes, --runs-dir the folder new run folders go in, and --timeout-s how
long a command waits for the executive's first heartbeat (tests/python/test_cli_style.py checks
all of it). An option's old name (--png, --plot, --mcap) still works and says its new one.
"""

from __future__ import annotations

import argparse
import math
import importlib
import sys

from . import __version__, extras
from .executive_link import DEFAULT_LCM_URL

# Benchmarks: name -> module with add_arguments(parser) and run(args) -> int.
BENCHMARKS = {
    "sim": ("rcc_supervisor.bench.sim", "real-time factor of the ODE world on a 300 cm two-rover drive"),
    "vision": ("rcc_supervisor.bench.vision", "stereo fiducial accuracy over range/heading, and speed"),
    "executive": ("rcc_supervisor.bench.executive",
                  "real-time factor of the executive on a 300 cm controlled drive over LCM"),
    "campaign": ("rcc_supervisor.bench.campaign",
                 "trials per hour of a campaign on 1, 2, ... local Dask workers"),
}


TIMEOUT_HELP = "how long to wait for the executive's first heartbeat"


class _Renamed(argparse.Action):
    """An option's old name: sets the new one's value and says, on stderr, to use the new name."""

    def __init__(self, option_strings, dest, new_name: str = "", **kwargs):
        super().__init__(option_strings, dest, **kwargs)
        self.new_name = new_name

    def __call__(self, parser, namespace, values, option_string=None):
        print(f"rcc: {option_string} is deprecated: use {self.new_name}", file=sys.stderr)
        setattr(namespace, self.dest, values)


def add_renamed(parser, old: str, new: str, dest: str) -> None:
    """`old` keeps working as `new` (hidden from --help)."""
    parser.add_argument(old, action=_Renamed, dest=dest, new_name=new, help=argparse.SUPPRESS)


def add_timeout(parser: argparse.ArgumentParser, default_s: float) -> None:
    parser.add_argument("--timeout-s", type=float, default=default_s, help=f"{TIMEOUT_HELP} (default {default_s:g})")


def add_lcm_url(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--lcm-url", default=DEFAULT_LCM_URL,
                        help=f"LCM provider URL (default {DEFAULT_LCM_URL})")


def add_config_options(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--config", action="append", default=[], metavar="FILE",
                        help="TOML file applied over the defaults (repeatable, in order)")
    parser.add_argument("--set", action="append", default=[], dest="overrides", metavar="KEY=VALUE",
                        help="override one config value, e.g. --set control.drive.kp_cmps_per_lbfin=0.5")


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="rcc", description="Robotic Construction Crew: supervisor, experiments and tools")
    parser.add_argument("--version", action="version", version=f"rcc {__version__}")
    sub = parser.add_subparsers(dest="command", required=True, metavar="SUBCOMMAND")
    for add in SUBCOMMANDS:
        add(sub)
    return parser


def _add_ping(sub) -> None:
    """rcc ping: find the executive, its version and round trip."""
    ping = sub.add_parser("ping", help="find the executive over LCM, print its version and round trip")
    add_lcm_url(ping)
    add_timeout(ping, 2.0)
    ping.add_argument("--count", type=int, default=5, help="pings to send (median round trip)")
    ping.set_defaults(handler="rcc_supervisor.commands.ping:main")


def _add_keygen(sub) -> None:
    """rcc keygen: the key that authenticates commands and heartbeats."""
    keygen = sub.add_parser("keygen", help="create the key (mode 0600) that authenticates commands and heartbeats")
    keygen.add_argument("--key-file", default=None, metavar="FILE",
                        help="where (default: $RCC_KEY_FILE, else ~/.config/rcc/rcc.key)")
    keygen.add_argument("--force", action="store_true", help="replace an existing key")
    keygen.set_defaults(handler="rcc_supervisor.commands.keygen:main")


def add_process_options(parser, images_default: str, fault_help: str) -> None:
    """What `rcc run` and `rcc build` share: they start lcm-logger and rcc-executive, watch it,
    write a run folder and may pace, inject faults or run without a key."""
    add_lcm_url(parser)
    add_config_options(parser)
    parser.add_argument("--seed", type=int, default=7, help="the world's seed")
    add_timeout(parser, 30.0)
    parser.add_argument("--executive-silence-s", type=float, default=1.0,
                        help="report 'executive lost' after this long without an executive heartbeat")
    parser.add_argument("--runs-dir", default="runs", help="where the run folder is written")
    parser.add_argument("--realtime", type=float, nargs="?", const=1.0, default=None, metavar="FACTOR",
                        help="pace the executive to the wall clock (FACTOR x real time; default 1)")
    parser.add_argument("--procedure", choices=["described", "previous"], default="described",
                        help="the alignment procedure of §4.2 (default: the described one)")
    parser.add_argument("--images", choices=["none", "downscaled", "full"], default=images_default,
                        help=f"camera images of every observation into the log (default: {images_default})")
    parser.add_argument("--fault", action="append", default=[], metavar="NAME:key=value,...", help=fault_help)
    parser.add_argument("--insecure-no-auth", action="store_true",
                        help="run executive and supervisor without a key (no mac; prints a warning)")
    parser.add_argument("--calibration", default=None, metavar="FILE",
                        help="the camera-to-arm calibration `rcc calibrate` wrote (applied after --config)")


def _add_run(sub) -> None:
    """rcc run: the main job, the single-beam mission."""
    run = sub.add_parser("run", help="the main job: start the executive and run the single-beam mission")
    add_process_options(run, images_default="downscaled",
                        fault_help="inject a fault (simulation only, authenticated KIND_INJECT_FAULT before the "
                                   "mission), e.g. ft_nan:rover=srr,start_s=30,duration_s=0.1; repeatable; "
                                   "names and keys in docs/faults.md")
    run.add_argument("--foxglove", type=int, nargs="?", const=8765, default=None, metavar="PORT",
                     help="serve the running mission live to Foxglove over WebSocket on 127.0.0.1:PORT "
                          "(default 8765; needs the [viewers] extra)")
    run.set_defaults(handler="rcc_supervisor.commands.run:main")


def _add_calibrate(sub) -> None:
    """rcc calibrate: the camera-to-arm calibration of both rovers (§3.1)."""
    calibrate = sub.add_parser("calibrate", help="camera-to-arm calibration: each rover shows a held beam end to "
                                                 "its cameras in several arm poses; writes the calibration file")
    add_config_options(calibrate)
    calibrate.add_argument("--poses", type=int, default=9, help="arm poses of the 3 x 3 plan to show (3-9, default 9)")
    calibrate.add_argument("--seed", type=int, default=1, help="the renderers' noise seed")
    calibrate.add_argument("--out", default="calibration.toml", metavar="FILE",
                           help="the calibration file to write (default calibration.toml)")
    calibrate.set_defaults(handler="rcc_supervisor.commands.calibrate:main")


def parse_place_bias(text: str) -> tuple[int, float]:
    """--place-bias BEAM:METRES -> (beam, metres); a clear error otherwise."""
    beam, sep, metres = text.partition(":")
    try:
        k, m = int(beam), float(metres)
    except ValueError:
        k, m = 0, math.nan
    if not sep or k < 1 or not math.isfinite(m) or abs(m) > 0.1:
        raise argparse.ArgumentTypeError(f"--place-bias {text!r}: accepted BEAM:METRES, BEAM >= 1, |METRES| <= 0.1")
    return k, m


def _add_build(sub) -> None:
    """rcc build: the four-sided structure, beam after beam."""
    build = sub.add_parser("build", help="start the executive on the build site and build the structure, beam after beam")
    add_process_options(build, images_default="none", fault_help="inject a fault (as rcc run; docs/faults.md)")
    build.add_argument("--beams", type=int, default=None, help="place the first N beams of the plan (default: all 8)")
    build.add_argument("--survey-seed", type=int, default=None,
                       help="draw the supervisor's site map with a survey error from this seed (default: the exact layout)")
    build.add_argument("--survey-error-m", type=float, default=0.10,
                       help="the survey error's bound per axis, m (heading ±2 deg), with --survey-seed")
    build.add_argument("--stop-after", type=int, default=None, metavar="BEAM",
                       help="pause once beam BEAM is placed and the team is back at the rack (resumable)")
    build.add_argument("--resume", metavar="RUN", default=None,
                       help="continue the build a stopped run (its run folder) left: its placed beams, its plan")
    build.add_argument("--attach", action="store_true",
                       help="use the rcc-executive already serving on --lcm-url (started with "
                            "--config config/scenarios/build.toml) instead of starting one; it keeps its world")
    build.add_argument("--place-bias", action="append", default=[], metavar="BEAM:METRES",
                       type=parse_place_bias,
                       help="fault injection: phase 2's goal of beam BEAM off by METRES in range on every "
                            "placement (a camera-to-arm calibration error; docs/build.md)")
    build.set_defaults(handler="rcc_supervisor.commands.build:main")


def _add_experiment(sub) -> None:
    """rcc experiment table1|table2|table3: the paper's tables."""
    experiment = sub.add_parser("experiment", help="reproduce the paper's Tables I, II (§4.1) and III (§4.2)")
    experiment.add_argument("table", choices=["table1", "table2", "table3"],
                            help="table1: 300 cm drives; table2: +-80 cm crabs; table3: alignment and placement")
    add_lcm_url(experiment)
    add_config_options(experiment)
    experiment.add_argument("--seed", type=int, default=7, help="the one seed of the experiment")
    experiment.add_argument("--runs", type=int, default=None,
                            help="repetitions per distance and condition (paper: 5 drives, 3 crabs)")
    experiment.add_argument("--json", metavar="FILE", help="write every run's numbers as JSON")
    experiment.add_argument("--out-dir", metavar="DIR", help="write the analogues of Figures 5-8 here (PNG)")
    add_renamed(experiment, "--plot", "--out-dir", "out_dir")
    experiment.add_argument("--conditions", default=None,
                            help="table1/2: comma-separated subset of velocity_control, "
                                 "no_control_no_delay, no_control_delay, steering (default: all four)")
    experiment.add_argument("--trials", type=int, default=None,
                            help="table3: alignment trials per procedure (default 17, the paper's count)")
    experiment.add_argument("--procedure", choices=["described", "previous", "both"], default="both",
                            help="table3: the described procedure of §3.2.1, the previous one of §4.2, or both")
    experiment.add_argument("--max-angle-deg", type=float, default=15.0,
                            help="table3: initial relative angle drawn from ±this (degrees)")
    experiment.add_argument("--range-m", type=float, nargs=2, default=[1.9, 2.6], metavar=("MIN", "MAX"),
                            help="table3: initial range of the grasp points from the structure's face, drawn "
                                 "uniformly from [MIN, MAX] (metres)")
    experiment.add_argument("--max-lateral-m", type=float, default=0.2,
                            help="table3: initial lateral offset from the wall's centre drawn from ±this (metres)")
    experiment.set_defaults(handler="rcc_supervisor.commands.experiment:main")


def _add_campaign(sub) -> None:
    """rcc campaign run|report|replay: seeded trials on Dask."""
    campaign = sub.add_parser("campaign", help="seeded trials of an experiment on Dask: run, report, replay")
    campaign_sub = campaign.add_subparsers(dest="campaign_command", required=True, metavar="ACTION")
    _add_campaign_run(campaign_sub)
    _add_campaign_report_and_replay(campaign_sub)


def _add_campaign_run(campaign_sub) -> None:
    campaign_run = campaign_sub.add_parser(
        "run", help="run (or resume) a campaign: N trials per condition into a results store")
    campaign_run.add_argument("experiment", choices=["table1", "table2", "table3", "mission", "formation", "build"],
                              help="table1: 300 cm drives; table2: +-80 cm crabs; table3: alignment and "
                                   "placement; mission: the whole single-beam mission; formation: 10 m "
                                   "carried drives and team turns under each formation law; build: the whole structure")
    campaign_run.add_argument("--trials", type=int, required=True,
                              help="trials per condition (table1: 4 conditions, table2: 8, table3: 2 "
                                   "procedures, mission: 1, formation: 18)")
    campaign_run.add_argument("--seed", type=int, default=7, help="the campaign's seed; trial i derives from (seed, i)")
    campaign_run.add_argument("--workers", type=int, default=None,
                              help="worker processes of the local Dask cluster (default: the number of cores)")
    campaign_run.add_argument("--scheduler", metavar="ADDRESS", default=None,
                              help="run on an existing Dask cluster, e.g. tcp://host:8786")
    campaign_run.add_argument("--out-dir", metavar="DIR", default=None,
                              help="results directory (default campaigns/<experiment>-seed<seed>); the same "
                                   "DIR again resumes")
    add_renamed(campaign_run, "--out", "--out-dir", "out_dir")
    campaign_run.add_argument("--condition", action="append", default=[], metavar="NAME",
                              help="run only this condition (repeatable; default: all)")
    campaign_run.add_argument("--max-angle-deg", type=float, default=15.0,
                              help="table3: initial relative angle drawn from ±this (degrees)")
    campaign_run.add_argument("--lcm-port-base", type=int, default=7700,
                              help="worker k's executive listens on port base+1+k (udpm on loopback)")
    campaign_run.add_argument("--lcm-ttl", type=int, default=0, choices=(0, 1),
                              help="udpm ttl: 0 keeps LCM on this host, 1 crosses a switch (executives on "
                                   "other hosts: docs/tutorial.md, 'Two machines')")
    campaign_run.add_argument("--quiet", action="store_true", help="no progress bar")
    add_config_options(campaign_run)
    campaign_run.set_defaults(handler="rcc_supervisor.commands.campaign:run")


def _add_campaign_report_and_replay(campaign_sub) -> None:
    campaign_report = campaign_sub.add_parser("report", help="the table with intervals, and distribution plots")
    campaign_report.add_argument("directory", metavar="DIR", help="the campaign directory (its --out-dir)")
    campaign_report.add_argument("--out-dir", metavar="DIR", default=None,
                                 help="where the plots go (default: the campaign directory)")
    add_renamed(campaign_report, "--plot", "--out-dir", "out_dir")
    campaign_report.add_argument("--json", metavar="FILE", help="write the summary as JSON")
    campaign_report.set_defaults(handler="rcc_supervisor.commands.campaign:report")
    campaign_replay = campaign_sub.add_parser("replay", help="rerun one stored trial here, as a run folder")
    campaign_replay.add_argument("directory", metavar="DIR", help="the campaign directory (its --out-dir)")
    campaign_replay.add_argument("--trial", type=int, required=True, help="the trial number")
    campaign_replay.add_argument("--runs-dir", default="runs", help="where the run folder is written")
    campaign_replay.add_argument("--lcm-port-base", type=int, default=None,
                                 help="port base for the replay's executive (default: the campaign's)")
    campaign_replay.set_defaults(handler="rcc_supervisor.commands.campaign:replay")


def _add_observe(sub) -> None:
    """rcc observe: one stereo observation by a running executive."""
    observe = sub.add_parser("observe", help="one stereo observation of the fiducials by a running executive")
    add_lcm_url(observe)
    observe.add_argument("--rover", choices=["srr", "srr2k", "both"], default="srr", help="whose cameras (default srr)")
    observe.add_argument("--out-dir", metavar="DIR", help="save the annotated left and right images here (PNG)")
    add_renamed(observe, "--png", "--out-dir", "out_dir")
    observe.add_argument("--repeats", type=int, default=0,
                         help="attempts before 'not visible' (0: the config's vision.max_attempts)")
    add_timeout(observe, 5.0)
    observe.set_defaults(handler="rcc_supervisor.commands.observe:main")


def _add_spy(sub) -> None:
    """rcc spy: every LCM channel, live."""
    spy = sub.add_parser("spy", help="live terminal view of every LCM channel (rate, last message)")
    add_lcm_url(spy)
    spy.add_argument("--duration-s", type=float, default=None, help="stop after this long")
    spy.add_argument("--period-s", type=float, default=1.0, help="screen refresh period")
    spy.set_defaults(handler="rcc_supervisor.commands.spy:main")


def _add_log(sub) -> None:
    """rcc log summary|plot|export: read an lcm-logger log."""
    log = sub.add_parser("log", help="read an lcm-logger log: summary, plots or an MCAP export")
    log_sub = log.add_subparsers(dest="log_command", required=True, metavar="ACTION")
    log_summary = log_sub.add_parser("summary", help="per-channel counts, gaps and the motion results")
    log_summary.add_argument("file", help="an lcm-logger log (e.g. runs/<time>/rcc.lcmlog)")
    log_summary.set_defaults(handler="rcc_supervisor.commands.log:main")
    log_plot = log_sub.add_parser("plot", help="wrench and velocity against time (PNG)")
    log_plot.add_argument("file", help="an lcm-logger log")
    log_plot.add_argument("--out-dir", metavar="DIR", default=".", help="where the PNG files go")
    add_renamed(log_plot, "--out", "--out-dir", "out_dir")
    log_plot.set_defaults(handler="rcc_supervisor.commands.log:main")
    log_export = log_sub.add_parser("export", help="every channel to MCAP for Foxglove, with the 3D scene "
                                                   "and a layout (FILE.layout.json)")
    log_export.add_argument("file", help="an lcm-logger log")
    out = log_export.add_mutually_exclusive_group(required=True)
    out.add_argument("--out", metavar="FILE", help="the MCAP file to write")
    add_renamed(out, "--mcap", "--out", "out")
    log_export.set_defaults(handler="rcc_supervisor.commands.log:main")


def _add_view(sub) -> None:
    """rcc view: a run in Rerun."""
    view = sub.add_parser("view", help="a run in Rerun: writes RUN/rcc.rrd and opens the viewer when one can open")
    view.add_argument("run", help="a run folder (runs/<time>) or an lcm-logger log")
    view.add_argument("--out", metavar="FILE", help="where to write the recording (default: beside the log, .rrd)")
    view.add_argument("--no-viewer", action="store_true", help="only write the recording")
    view.add_argument("--web", type=int, nargs="?", const=9090, default=None, metavar="PORT",
                      help="serve the recording to a browser: Rerun's web viewer on 127.0.0.1:PORT (default "
                           "9090), the recording on PORT+1, until Ctrl-C")
    view.set_defaults(handler="rcc_supervisor.commands.view:main")


def _add_bench(sub) -> None:
    """rcc bench BENCHMARK: the benchmarks of this build (BENCHMARKS)."""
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


# The subcommands, in the order `rcc --help` lists them.
SUBCOMMANDS = (_add_ping, _add_keygen, _add_run, _add_build, _add_calibrate, _add_experiment, _add_campaign,
               _add_observe, _add_spy, _add_log, _add_view, _add_bench)


def _command_of(args: argparse.Namespace) -> str:
    """The subcommand's words ("campaign run", "view"), for messages."""
    words = [args.command] + [getattr(args, d) for d in ("campaign_command", "log_command", "bench")
                              if isinstance(getattr(args, d, None), str)]
    return " ".join(words)


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    module_name, function_name = args.handler.split(":")
    from .auth import KeyFileError

    try:
        handler = getattr(importlib.import_module(module_name), function_name)
        return int(handler(args) or 0)
    except ModuleNotFoundError as error:
        if extras.missing_extra(error) is None:
            raise
        print(extras.advice(_command_of(args), error), file=sys.stderr)
        return 2
    except KeyFileError as error:
        print(f"rcc: {error}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("rcc: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
