"""`rcc run`: the main job, the single-beam mission of §3 with no operator (rcc_supervisor.mission).

Starts lcm-logger and rcc-executive in the mission's scenario (config/scenarios/single_beam.toml:
the team in front of the storage without a beam), then storage alignment, grasp, transport,
alignment phases 1 and 2, placement, the vision check and departure, printing each decision. Writes
runs/<time>/ (viewers/run_folder.py): the LCM log (rcc.lcmlog), summary.json (outcome, failure kind
and reason, iterations, the final alignment errors at both grasp points from SIM_TRUTH, seated by
vision and by truth, command counts, times, seed, the effective configuration) and the pictures.
Exits 0 only on a success that the vision check confirmed; on any failure the rovers are stopped
first.

main() is the run's steps in order: plan (validate the configuration and the faults), open the
link, start the logger and the executive, run the mission (mission/runner.py), stop both
processes, write the run folder, print the outcome.

Process hygiene: the executive and the logger end when this process ends, however it ends
(processes.py: PR_SET_PDEATHSIG and the executive's stdin pipe; the executive stops the rovers
first). The executive is watched (ExecutiveLink.watch_executive): its exit or a heartbeat silence of
--executive-silence-s is reported as "executive lost" at once, also at start-up. summary.json is
written on every exit path: success, failure, executive lost, SIGINT (Ctrl-C) and SIGTERM (exit
130 and 143).
"""

from __future__ import annotations

import signal
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path

import rcc

from .. import processes
from ..alignment import Procedure
from ..executive_link import ExecutiveLink, LcmUnavailable, NoExecutive, with_receive_buffer
from ..faults import FaultSpecError, inject_fault, parse_fault_spec
from ..log_wait import LogMark, wait_until_logged
from ..mission.outcome import ERROR, SUCCESS, MissionFailure
from ..mission.runner import MissionResult, MissionRun, Steps, scenario_path
from ..mission.sequence import MissionRecord
from ..settings import Settings, load_settings
from ..viewers.run_folder import RunFolder

IMAGES = {"none": rcc.command_t.IMAGES_NONE, "downscaled": rcc.command_t.IMAGES_DOWNSCALED,
          "full": rcc.command_t.IMAGES_FULL}
EXIT_CODES = {"SIGINT": 130, "SIGTERM": 143}
LOG_WAIT_S = 10.0  # s: the longest wait for lcm-logger to write the results when no mark gets through


class Terminated(BaseException):
    """SIGTERM, raised in the main thread like KeyboardInterrupt for SIGINT."""


def _raise_terminated(_signum, _frame):
    raise Terminated()


def _signal_name(stop: BaseException) -> str:
    return "SIGINT" if isinstance(stop, KeyboardInterrupt) else "SIGTERM"


class Refused(Exception):
    """The run cannot start: its message and exit code (2: a bad fault, 3: no LCM)."""

    def __init__(self, code: int, error: Exception):
        super().__init__(str(error))
        self.code = code


@dataclass(frozen=True)
class Plan:
    """What the run starts with, validated before anything starts."""

    config_files: list[str]
    overrides: list[str]
    settings: Settings
    faults: list[dict]
    insecure: bool


@dataclass
class Ending:
    """How the run ended, filled in as it goes."""

    outcome: str = ERROR
    reason: str = ""
    interrupted: str | None = None            # "SIGINT" or "SIGTERM"
    faults: list[str] = field(default_factory=list)   # the faults scheduled, as the executive put them
    record: MissionRecord | None = None       # the mission's, once it is set up
    result: MissionResult | None = None       # once the mission's run is closed


def main(args) -> int:
    try:
        plan = make_plan(args)
        link = open_link(args, plan)
    except Refused as refused:
        print(f"rcc run: {refused}", file=sys.stderr)
        return refused.code
    folder = RunFolder.create(args.runs_dir)
    live = start_live_view(args, plan, folder)
    previous_term = signal.signal(signal.SIGTERM, _raise_terminated)
    logger, executive = start_processes(args, plan, folder)
    wall_start = time.monotonic()
    try:
        ending = run_to_end(args, plan, link, executive)
    finally:
        exit_code = stop_processes(link, executive, logger, folder)
        if live is not None:
            live.stop()
    summary = summarize(args, plan, link, ending, exit_code, time.monotonic() - wall_start)
    written = folder.write(summary, plan.settings)
    print_outcome(summary, folder.line(written))
    signal.signal(signal.SIGTERM, previous_term)
    if ending.interrupted:
        return EXIT_CODES[ending.interrupted]
    if summary["outcome"] != SUCCESS:
        return 1
    return 0 if exit_code == 0 else 1


# -- plan and start ----------------------------------------------------------------------------------
def make_plan(args, scenario: Path | None = None) -> Plan:
    """The configuration (the scenario, default the single-beam mission's, then --config, the
    --calibration file and --set) and the faults, validated."""
    calibration = getattr(args, "calibration", None)
    config_files = [str(scenario or scenario_path()), *args.config, *([calibration] if calibration else [])]
    overrides = [f"world.seed={args.seed}", *args.overrides]
    settings = load_settings(config_files, overrides)   # refuse a bad config before starting anything
    insecure = getattr(args, "insecure_no_auth", False)
    try:
        faults = [parse_fault_spec(spec) for spec in getattr(args, "fault", [])]
    except FaultSpecError as error:
        raise Refused(2, error) from error
    return Plan(config_files, overrides, settings, faults, insecure)


def open_link(args, plan: Plan) -> ExecutiveLink:
    try:
        link = ExecutiveLink(args.lcm_url, insecure_no_auth=plan.insecure)
        link.self_test()
    except LcmUnavailable as error:
        raise Refused(3, error) from error
    return link


def start_live_view(args, plan: Plan, folder: RunFolder):
    """--foxglove [PORT]: the Foxglove live view (viewers/foxglove_live.py), serving before the
    executive starts so that a client sees the mission from its first message, and its layout
    (the 3D scene with the URDFs, the cameras, the plots) as foxglove.layout.json in the run
    folder; None without it."""
    if getattr(args, "foxglove", None) is None:
        return None
    from ..viewers.foxglove_live import LiveView

    live = LiveView(args.lcm_url, plan.settings.values, port=args.foxglove).start()
    layout = live.write_layout(folder.path / "foxglove.layout.json")
    print(f"rcc run: Foxglove live view on {live.url} (Foxglove: Open connection, Foxglove WebSocket; "
          f"layout {layout})", flush=True)
    return live


def start_processes(args, plan: Plan, folder: RunFolder):
    """lcm-logger into the folder's log, then rcc-executive; both end when this process ends."""
    logger = processes.start_logger(with_receive_buffer(args.lcm_url), folder.log_path, exit_with_parent=True)
    extra = ["--realtime", str(args.realtime)] if args.realtime else []
    if plan.insecure:
        extra.append("--insecure-no-auth")
    executive = processes.start_executive(args.lcm_url, plan.config_files, plan.overrides, extra=extra,
                                          exit_with_parent=True)
    return logger, executive


# -- the mission -------------------------------------------------------------------------------------
def run_to_end(args, plan: Plan, link: ExecutiveLink, executive) -> Ending:
    """The executive watched, awaited and given its faults, then the mission, to how it ended."""
    ending = Ending()
    link.watch_executive(executive, silence_s=args.executive_silence_s)
    try:
        with link:
            connect(args, plan, link, ending)
            fly(args, plan, link, ending)
    except MissionFailure as failure:
        ending.outcome, ending.reason = failure.kind, failure.reason
    except (KeyboardInterrupt, Terminated) as stop:  # before the mission started
        ending.interrupted = _signal_name(stop)
        ending.outcome, ending.reason = ERROR, f"interrupted by {ending.interrupted} before the mission started"
    return ending


def connect(args, plan: Plan, link: ExecutiveLink, ending: Ending) -> None:
    """The executive's first heartbeat, ours started, the faults scheduled; an executive that does
    not answer or refuses a fault ends the run as an error."""
    try:
        beat = link.wait_for_executive(args.timeout_s)
    except NoExecutive as error:
        raise _harness_failure(error) from error
    print(f"supervisor session {link.session_id:#x}: rcc-executive {beat.version} on {args.lcm_url}")
    link.start_heartbeat()
    for fields in plan.faults:
        try:
            scheduled = inject_fault(link, fields)
        except FaultSpecError as error:
            raise _harness_failure(error) from error
        print(f"rcc run: {scheduled.reason}", flush=True)
        ending.faults.append(scheduled.reason)


def _harness_failure(error: Exception) -> MissionFailure:
    print(f"rcc run: {error}", file=sys.stderr, flush=True)
    return MissionFailure(ERROR, str(error))


def fly(args, plan: Plan, link: ExecutiveLink, ending: Ending) -> None:
    """The whole single-beam mission; on a failure or an interrupt the rovers are stopped (unless
    the executive is lost), and the END state is published however it ends."""
    run = MissionRun(link, plan.settings.values, Procedure(args.procedure),
                     observe_images=IMAGES[getattr(args, "images", "none")])
    ending.record = run.mission.record
    try:
        if not run.fly(Steps.SINGLE_BEAM):
            lost = run.executive_lost
            print(f"rcc run: {run.outcome}: {run.reason}" + ("" if lost else "; stopping the rovers"),
                  file=sys.stderr, flush=True)
            if not lost:
                _stop_rovers(link)
    except (KeyboardInterrupt, Terminated) as stop:
        ending.interrupted = _signal_name(stop)
        run.end(ERROR, f"interrupted by {ending.interrupted}; the rovers were stopped")
        print(f"rcc run: interrupted by {ending.interrupted}; stopping the rovers", file=sys.stderr, flush=True)
        _stop_rovers(link)
    finally:
        ending.outcome, ending.reason = run.outcome, run.reason
        run.publish_end()
        ending.result = run.close()
        link.stop_heartbeat()


def _stop_rovers(link: ExecutiveLink) -> None:
    try:
        exchange = link.request(rcc.command_t.KIND_STOP, timeout_s=2.0)
        link.wait_result(exchange, 5.0)
    except Exception as error:  # the executive may be gone: nothing more to stop
        print(f"rcc run: could not confirm the stop: {error}", file=sys.stderr)


# -- stop, summarize, print --------------------------------------------------------------------------
def stop_processes(link: ExecutiveLink, executive, logger, folder: RunFolder) -> int:
    """The executive stopped, the log complete (every answered command's result in it, or known
    lost: log_wait.py), the logger stopped; SIGTERM is ignored from here on so that this runs to
    its end. The executive's exit code."""
    signal.signal(signal.SIGTERM, signal.SIG_IGN)
    exit_code = processes.stop_process(executive)
    result_seqs = {e.command.seq for e in link.exchanges() if e.result is not None}
    logged = wait_until_logged(folder.log_path, link.session_id, result_seqs, LogMark.after(link),
                               timeout_s=LOG_WAIT_S)
    if logged.missing:
        why = ("lcm-logger missed them" if logged.mark_logged
               else f"not written within {LOG_WAIT_S:.0f} s")
        print(f"rcc run: warning: the LCM log lacks the results of seq {sorted(logged.missing)} ({why})",
              file=sys.stderr)
    logger.send_signal(signal.SIGINT)
    logger.wait(timeout=10)
    return exit_code


def summarize(args, plan: Plan, link: ExecutiveLink, ending: Ending, exit_code: int, wall_s: float) -> dict:
    """summary.json's content, its keys in a fixed order."""
    record = ending.record
    summary = {"outcome": ending.outcome, "reason": ending.reason,
               "seated": record.seated_by_vision if record is not None else False, "seed": args.seed,
               "procedure": args.procedure, "lcm_url": args.lcm_url}
    if ending.faults:
        summary["faults"] = list(ending.faults)
    if ending.result is not None:
        summary.update(commands=ending.result.commands, seated_by_truth=ending.result.seated_by_truth,
                       peaks=ending.result.peaks)
    summary.update(wall_s=wall_s, simulated_s=link.last_executive_utime * 1e-6, executive_exit_code=exit_code)
    # What the supervisor dropped, per channel and why (inbox.py): junk, forgeries, replays.
    summary.update(dropped=link.inbox.summary(), resends=link.counters.resends)
    if record is not None:
        summary.update(_record_fields(record))
    settings = plan.settings
    summary.update(config_files=list(settings.files), overrides=list(settings.overrides),
                   config_sha256=settings.digest, config=settings.values)
    return summary


def _record_fields(record: MissionRecord) -> dict:
    return {"iterations": {step: record.iterations.get(step, 0) for step in ("storage", "phase1", "phase2")},
            "alignment_error_m": record.alignment_error_m, "alignment_error_detail_m": record.alignment_error_detail,
            "seat_check": record.seat_check, "steps": record.steps, "decisions": record.decisions,
            "leader_changes": record.leader_changes, "lost_sight_of_both": record.lost_sight_of_both}


def print_outcome(summary: dict, folder_line: str) -> None:
    errors = summary.get("alignment_error_m") or {}
    print(f"outcome: {summary['outcome']}" + (f" ({summary['reason']})" if summary["reason"] else ""))
    if errors:
        print("final alignment error at the grasp points (SIM_TRUTH, report only): " +
              ", ".join(f"{r} {e * 1000:.1f} mm" for r, e in errors.items()))
    print(f"seated: vision {summary['seated']}, truth {summary.get('seated_by_truth')}; "
          f"{summary['simulated_s']:.0f} s simulated in {summary['wall_s']:.1f} s wall")
    print(folder_line)
