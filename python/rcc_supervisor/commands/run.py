"""`rcc run`: the main job, the single-beam mission of §3 with no operator (rcc_supervisor.mission).

Starts lcm-logger and rcc-executive in the mission's scenario (config/scenarios/single_beam.toml:
the team in front of the storage without a beam), then storage alignment, grasp, transport,
alignment phases 1 and 2, placement, the vision check and departure, printing each decision. Writes
runs/<time>/: the LCM log (rcc.lcmlog), summary.json (outcome, failure kind and reason, iterations,
the final alignment errors at both grasp points from SIM_TRUTH, seated by vision and by truth,
command counts, times, seed, the effective configuration) and the pictures. Exits 0 only on a
success that the vision check confirmed; on any failure the rovers are stopped first.

Process hygiene: the executive and the logger end when this process ends, however it ends
(processes.py: PR_SET_PDEATHSIG and the executive's stdin pipe; the executive stops the rovers
first). The executive is watched (ExecutiveLink.watch_executive): its exit or a heartbeat silence of
--executive-silence-s is reported as "executive lost" at once, also at start-up. summary.json is
written on every exit path: success, failure, executive lost, SIGINT (Ctrl-C) and SIGTERM (exit
130 and 143).
"""

from __future__ import annotations

import json
import signal
import subprocess
import sys
import time
from pathlib import Path

import rcc

from .. import processes
from ..faults import FaultSpecError, inject_fault, parse_fault_spec
from ..alignment import Procedure
from ..executive_link import ExecutiveLink, ExecutiveLost, LcmUnavailable, NoExecutive, with_receive_buffer
from ..mission.figures import mission_figures
from ..mission.outcome import ERROR, SUCCESS, MissionFailure
from ..mission.sequence import Mission
from ..mission.state_publisher import StatePublisher
from ..mission.team_client import TeamClient
from ..mission.truth import TruthMonitor
from ..settings import load_settings
from ..viewers.run_folder import finish_run_folder

IMAGES = {"none": rcc.command_t.IMAGES_NONE, "downscaled": rcc.command_t.IMAGES_DOWNSCALED,
          "full": rcc.command_t.IMAGES_FULL}
SCENARIO = Path(__file__).resolve().parents[1] / "scenarios" / "single_beam.toml"


def scenario_path() -> Path:
    """The mission's scenario file: in the source tree's config/scenarios, or installed beside
    the package (rcc_supervisor/scenarios)."""
    source = Path(__file__).resolve().parents[3] / "config" / "scenarios" / "single_beam.toml"
    return source if source.exists() else SCENARIO


def wait_until_logged(log_path: Path, session_id: int, seqs: set[int], timeout_s: float = 10.0) -> set[int]:
    """Waits until lcm-logger (which flushes every 100 ms) has written the results of `seqs`;
    returns the ones still missing after timeout_s."""
    import lcm

    missing = set(seqs)
    deadline = time.monotonic() + timeout_s
    while missing and time.monotonic() < deadline:
        time.sleep(0.2)
        try:
            for event in lcm.EventLog(str(log_path), "r"):
                if event.channel == "RCC_MOTION_RESULT":
                    result = rcc.motion_result_t.decode(event.data)
                    if result.session_id == session_id:
                        missing.discard(result.seq)
        except (OSError, ValueError):
            continue  # a partly written last event: read again
    return missing


def _stop_rovers(link: ExecutiveLink) -> None:
    try:
        exchange = link.request(rcc.command_t.KIND_STOP, timeout_s=2.0)
        link.wait_result(exchange, 5.0)
    except Exception as error:  # the executive may be gone: nothing more to stop
        print(f"rcc run: could not confirm the stop: {error}", file=sys.stderr)


class Terminated(BaseException):
    """SIGTERM, raised in the main thread like KeyboardInterrupt for SIGINT."""


def _raise_terminated(_signum, _frame):
    raise Terminated()


def _spin_quietly(link: ExecutiveLink, seconds: float) -> None:
    """Spin for the last messages; an executive already lost is no news here."""
    try:
        link.spin(seconds)
    except ExecutiveLost:
        pass


def main(args) -> int:
    config_files = [str(scenario_path()), *args.config]
    overrides = [f"world.seed={args.seed}", *args.overrides]
    settings = load_settings(config_files, overrides)   # refuse a bad config before starting anything
    insecure = getattr(args, "insecure_no_auth", False)
    try:
        faults = [parse_fault_spec(spec) for spec in getattr(args, "fault", [])]
    except FaultSpecError as error:
        print(f"rcc run: {error}", file=sys.stderr)
        return 2
    try:
        link = ExecutiveLink(args.lcm_url, insecure_no_auth=insecure)
        link.self_test()
    except LcmUnavailable as error:
        print(f"rcc run: {error}", file=sys.stderr)
        return 3
    run_dir = Path(args.runs_dir) / time.strftime("%Y%m%d-%H%M%S")
    run_dir.mkdir(parents=True, exist_ok=True)
    log_path = run_dir / "rcc.lcmlog"
    previous_term = signal.signal(signal.SIGTERM, _raise_terminated)
    logger = processes.start_logger(with_receive_buffer(args.lcm_url), log_path, exit_with_parent=True)
    extra = ["--realtime", str(args.realtime)] if args.realtime else []
    if insecure:
        extra.append("--insecure-no-auth")
    executive = processes.start_executive(args.lcm_url, config_files, overrides, extra=extra,
                                          exit_with_parent=True)
    wall_start = time.monotonic()
    summary = {"outcome": ERROR, "reason": "", "seated": False, "seed": args.seed,
               "procedure": args.procedure, "lcm_url": args.lcm_url}
    mission = None
    truth = None
    interrupted = None   # "SIGINT" or "SIGTERM"
    link.watch_executive(executive, silence_s=args.executive_silence_s)
    try:
        with link:
            try:
                beat = link.wait_for_executive(args.timeout_s)
            except NoExecutive as error:
                summary["reason"] = str(error)
                print(f"rcc run: {error}", file=sys.stderr, flush=True)
                raise MissionFailure(ERROR, str(error)) from error
            print(f"supervisor session {link.session_id:#x}: rcc-executive {beat.version} on {args.lcm_url}")
            link.start_heartbeat()
            for fields in faults:
                try:
                    scheduled = inject_fault(link, fields)
                except FaultSpecError as error:
                    summary["reason"] = str(error)
                    print(f"rcc run: {error}", file=sys.stderr, flush=True)
                    raise MissionFailure(ERROR, str(error)) from error
                print(f"rcc run: {scheduled.reason}", flush=True)
                summary.setdefault("faults", []).append(scheduled.reason)
            truth = TruthMonitor(link.lc)
            publisher = StatePublisher(link)
            client = TeamClient.from_settings(link, settings.values,
                                              observe_images=IMAGES[getattr(args, "images", "none")])
            mission = Mission(client, settings.values, truth, publisher, Procedure(args.procedure))
            try:
                mission.run_single_beam()
                summary.update(outcome=SUCCESS, reason="beam placed, seated by the vision check")
            except MissionFailure as failure:
                summary.update(outcome=failure.kind, reason=failure.reason)
                lost = isinstance(failure.__cause__, ExecutiveLost)
                print(f"rcc run: {failure.kind}: {failure.reason}" + ("" if lost else "; stopping the rovers"),
                      file=sys.stderr, flush=True)
                if not lost:
                    _stop_rovers(link)
            except (KeyboardInterrupt, Terminated) as stop:
                interrupted = "SIGINT" if isinstance(stop, KeyboardInterrupt) else "SIGTERM"
                summary.update(outcome=ERROR, reason=f"interrupted by {interrupted}; the rovers were stopped")
                print(f"rcc run: interrupted by {interrupted}; stopping the rovers", file=sys.stderr, flush=True)
                _stop_rovers(link)
            finally:
                _spin_quietly(link, 0.3)
                publisher.publish(mission.step, "END", mission.leader, summary["reason"], outcome=summary["outcome"])
                _spin_quietly(link, 0.2)
                summary["commands"] = vars(client.counts)
                summary["seated_by_truth"] = truth.seated_placed_beams() > 0
                truth.close()
                client.close()
                link.stop_heartbeat()
    except MissionFailure as failure:
        summary.update(outcome=failure.kind, reason=failure.reason)
    except (KeyboardInterrupt, Terminated) as stop:  # before the mission started
        interrupted = "SIGINT" if isinstance(stop, KeyboardInterrupt) else "SIGTERM"
        summary.update(outcome=ERROR, reason=f"interrupted by {interrupted} before the mission started")
    finally:
        signal.signal(signal.SIGTERM, signal.SIG_IGN)  # the clean-up below runs to its end
        exit_code = processes.stop_process(executive)
        result_seqs = {e.command.seq for e in link.exchanges() if e.result is not None}
        missing = wait_until_logged(log_path, link.session_id, result_seqs)
        if missing:
            print(f"rcc run: warning: the LCM log lacks the results of seq {sorted(missing)}", file=sys.stderr)
        logger.send_signal(signal.SIGINT)
        logger.wait(timeout=10)
    summary["wall_s"] = time.monotonic() - wall_start
    summary["simulated_s"] = link.last_executive_utime * 1e-6
    summary["executive_exit_code"] = exit_code
    if mission is not None:
        record = mission.record
        summary["seated"] = record.seated_by_vision
        summary["iterations"] = {"storage": record.iterations.get("storage", 0),
                                 "phase1": record.iterations.get("phase1", 0),
                                 "phase2": record.iterations.get("phase2", 0)}
        summary["alignment_error_m"] = record.alignment_error_m
        summary["alignment_error_detail_m"] = record.alignment_error_detail
        summary["seat_check"] = record.seat_check
        summary["steps"] = record.steps
        summary["decisions"] = record.decisions
        summary["leader_changes"] = record.leader_changes
        summary["lost_sight_of_both"] = record.lost_sight_of_both
    summary["config_files"] = list(settings.files)
    summary["overrides"] = list(settings.overrides)
    summary["config_sha256"] = settings.digest
    summary["config"] = settings.values
    (run_dir / "summary.json").write_text(json.dumps(summary, indent=2, allow_nan=True) + "\n")
    (run_dir / "config.toml").write_text(settings.toml)
    written = [log_path, run_dir / "summary.json", run_dir / "config.toml"]
    try:
        written += mission_figures(str(log_path), run_dir, settings.values["world"], summary.get("steps", []))
    except Exception as error:  # pictures must never hide the outcome
        print(f"rcc run: warning: the pictures failed: {error}", file=sys.stderr)
    written += finish_run_folder(log_path, run_dir)   # animation; warns when the log has gaps
    errors = summary.get("alignment_error_m") or {}
    print(f"outcome: {summary['outcome']}" + (f" ({summary['reason']})" if summary["reason"] else ""))
    if errors:
        print("final alignment error at the grasp points (SIM_TRUTH, report only): " +
              ", ".join(f"{r} {e * 1000:.1f} mm" for r, e in errors.items()))
    print(f"seated: vision {summary['seated']}, truth {summary.get('seated_by_truth')}; "
          f"{summary['simulated_s']:.0f} s simulated in {summary['wall_s']:.1f} s wall")
    print(f"run folder {run_dir}: " + ", ".join(p.name for p in written))
    signal.signal(signal.SIGTERM, previous_term)
    if interrupted:
        return 130 if interrupted == "SIGINT" else 143
    if summary["outcome"] != SUCCESS:
        return 1
    return 0 if exit_code == 0 else 1
