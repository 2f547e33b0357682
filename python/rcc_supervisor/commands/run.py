"""`rcc run`: the main job. Starts lcm-logger and rcc-executive, and runs the transport mission
through the executive over LCM: a 300 cm drive and a -80 cm crab in formation with velocity
control, printing the follower's torque and force statistics as it goes. Writes a run folder
runs/<time>/ with the LCM log, a JSON summary and the plots. (The supervisor's alignment and
placement mission replaces this sequence when it lands.)"""

from __future__ import annotations

import json
import signal
import subprocess
import sys
import time
from pathlib import Path

import rcc

from .. import processes
from ..config import load_config
from ..executive_link import ExecutiveLink, LcmUnavailable, NoExecutive, with_receive_buffer
from ..experiments import figures
from ..status_recorder import StatusRecorder
from .log import plot as plot_log

Cmd = rcc.command_t
Result = rcc.motion_result_t
FOLLOWER_INDEX = 1  # SRR2K, on the right


def _motion(link, recorder, kind, distance_m, label):
    exchange = link.request(kind, distance_m=distance_m, velocity_control=True)
    if not exchange.ack.accepted:
        raise RuntimeError(f"{label} refused: {exchange.ack.reason}")
    print(f"{label}: running ...", flush=True)
    result = link.wait_result(exchange, 900.0)
    link.spin(0.05)
    series = recorder.take()
    status = {Result.STATUS_DONE: "done", Result.STATUS_FAILED: "FAILED", Result.STATUS_STOPPED: "stopped"}
    print(f"{label}: {status.get(result.status, result.status)} in {result.duration_s:.1f} s simulated; "
          f"SRR {result.srr_achieved_m * 100:.1f} cm, SRR2K {result.srr2k_achieved_m * 100:.1f} cm"
          + (f" ({result.reason})" if result.reason else ""))
    print(f"  follower (SRR2K) over {result.stats_ticks[FOLLOWER_INDEX]} ticks: "
          f"T_Z {result.torque_z_mean_nm[FOLLOWER_INDEX]:+.2f} ± {result.torque_z_std_nm[FOLLOWER_INDEX]:.2f} N·m, "
          f"F_Y {result.force_y_mean_n[FOLLOWER_INDEX]:+.2f} ± {result.force_y_std_n[FOLLOWER_INDEX]:.2f} N")
    record = {
        "label": label,
        "seq": exchange.command.seq,
        "distance_cm": distance_m * 100,
        "status": int(result.status),
        "reason": result.reason or None,
        "duration_s": result.duration_s,
        "achieved_cm": {"srr": result.srr_achieved_m * 100, "srr2k": result.srr2k_achieved_m * 100},
        "follower_torque_z_nm": {"mean": result.torque_z_mean_nm[FOLLOWER_INDEX],
                                 "std": result.torque_z_std_nm[FOLLOWER_INDEX]},
        "follower_force_y_n": {"mean": result.force_y_mean_n[FOLLOWER_INDEX],
                               "std": result.force_y_std_n[FOLLOWER_INDEX]},
        "first_tripped_rover": result.first_tripped_rover or None,
    }
    return record, series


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
                    result = Result.decode(event.data)
                    if result.session_id == session_id:
                        missing.discard(result.seq)
        except (OSError, ValueError):
            continue  # a partly written last event: read again
    return missing


def main(args) -> int:
    overrides = [f"world.seed={args.seed}", *args.overrides]
    load_config(args.config, overrides)  # refuse a bad config before starting anything
    try:
        link = ExecutiveLink(args.lcm_url)
        link.self_test()
    except LcmUnavailable as error:
        print(f"rcc run: {error}", file=sys.stderr)
        return 3
    run_dir = Path(args.runs_dir) / time.strftime("%Y%m%d-%H%M%S")
    run_dir.mkdir(parents=True, exist_ok=True)
    log_path = run_dir / "rcc.lcmlog"
    logger = subprocess.Popen([str(Path(sys.executable).parent / "lcm-logger"), f"--lcm-url={with_receive_buffer(args.lcm_url)}",
                               "--quiet", str(log_path)], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    executive = processes.start_executive(args.lcm_url, args.config, overrides)
    summary = {"seed": args.seed, "lcm_url": args.lcm_url, "motions": []}
    result_seqs: list[int] = []
    code = 0
    try:
        with link:
            try:
                beat = link.wait_for_executive(args.timeout_s)
            except NoExecutive as error:
                print(f"rcc run: {error}", file=sys.stderr)
                return 1
            print(f"supervisor session {link.session_id:#x}: rcc-executive {beat.version} on {args.lcm_url}")
            link.start_heartbeat()
            recorder = StatusRecorder(link.lc)
            try:
                roles = link.request(Cmd.KIND_SET_ROLES, leader="srr")
                link.wait_result(roles, 10.0)
                result_seqs.append(roles.command.seq)
                print("roles: SRR leads, SRR2K follows on the right")
                series = {}
                for kind, distance_m, label, key in ((Cmd.KIND_DRIVE, 3.0, "drive 300 cm", "drive"),
                                                     (Cmd.KIND_CRAB, -0.8, "crab -80 cm", "crab")):
                    record, series[key] = _motion(link, recorder, kind, distance_m, label)
                    result_seqs.append(record["seq"])
                    summary["motions"].append(record)
                    if record["status"] != Result.STATUS_DONE:
                        code = 1
                        break
            finally:
                recorder.close()
                link.stop_heartbeat()
    except RuntimeError as error:
        print(f"rcc run: {error}", file=sys.stderr)
        code = 1
    finally:
        exit_code = processes.stop_process(executive)
        missing = wait_until_logged(log_path, link.session_id, set(result_seqs))
        if missing:
            print(f"rcc run: warning: the LCM log lacks the results of seq {sorted(missing)}", file=sys.stderr)
        logger.send_signal(signal.SIGINT)
        logger.wait(timeout=10)
    summary["executive_exit_code"] = exit_code
    (run_dir / "summary.json").write_text(json.dumps(summary, indent=2) + "\n")
    written = [log_path, run_dir / "summary.json"]
    for key, title in (("drive", "velocity, 300 cm drive with velocity control"),
                       ("crab", "velocity, -80 cm crab with velocity control")):
        if key in series:
            written.append(figures.velocity_figure(series[key], run_dir / f"velocity_{key}.png", title))
    written += plot_log(str(log_path), str(run_dir))
    print(f"run folder {run_dir}: " + ", ".join(p.name for p in written))
    return code if exit_code == 0 else 1
