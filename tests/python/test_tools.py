"""The operator tools over LCM: rcc spy, rcc log summary/plot, rcc bench executive, and the
executive's --realtime pacing."""

from __future__ import annotations

import json
import re
import signal
import subprocess
import sys
import time

import lcm
import pytest

import rcc
from logger_ready import wait_until_logging
from rcc_supervisor import processes
from rcc_supervisor.executive_link import with_receive_buffer
from rcc_supervisor.executive_link import ExecutiveLink

pytestmark = pytest.mark.integration


def rcc_cli(*args, timeout=120):
    return subprocess.run([sys.executable, "-m", "rcc_supervisor.cli", *args], capture_output=True,
                          text=True, timeout=timeout)


def test_spy_shows_every_channel_decoded(executive):
    done = rcc_cli("spy", "--lcm-url", executive.lcm_url, "--duration-s", "1.5")
    assert done.returncode == 0, done.stderr
    lines = [line for line in done.stdout.splitlines() if line.startswith("RCC_")]
    heartbeat = next(line for line in lines if line.startswith("RCC_HEARTBEAT_EXECUTIVE"))
    assert "sender=rcc-executive" in heartbeat
    assert any(line.startswith("RCC_LOOP_STATUS") and "mode=" in line for line in lines)


def test_spy_sees_an_observations_images_and_the_messages_around_them_with_enums_by_name(executive, tmp_path):
    """The full-size images of an observation arrive as one burst of fragments; the spy keeps them
    and the observation and result right after them, and names each enumeration's value."""
    spy = subprocess.Popen([sys.executable, "-m", "rcc_supervisor.cli", "spy", "--lcm-url", executive.lcm_url,
                            "--duration-s", "30"], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    time.sleep(3.0)
    observed = rcc_cli("observe", "--lcm-url", executive.lcm_url, "--rover", "both", "--out-dir", str(tmp_path))
    assert observed.returncode in (0, 1), observed.stderr   # 1: a rover does not see the structure
    out, err = spy.communicate(timeout=60)
    assert spy.returncode == 0, err
    lines = {line.split()[0]: line for line in out.splitlines() if line.startswith("RCC_")}
    for channel in ("RCC_IMAGE_SRR", "RCC_IMAGE_SRR2K", "RCC_OBSERVATION_SRR", "RCC_OBSERVATION_SRR2K",
                    "RCC_MOTION_RESULT"):
        assert channel in lines, f"{channel} not seen by rcc spy:\n{out}"
    for channel in ("RCC_IMAGE_SRR", "RCC_IMAGE_SRR2K"):
        assert int(lines[channel].split()[2]) == 2, lines[channel]   # left and right, count column
    assert "kind=OBSERVE" in lines["RCC_MOTION_RESULT"]                       # command_t.KIND_OBSERVE, by name
    assert re.search(r"status=(DONE|FAILED) reason_code=[A-Z_]+", lines["RCC_MOTION_RESULT"])


def test_log_summary_and_plot_read_a_logged_drive(executive, link, tmp_path):
    log_file = tmp_path / "drive.lcmlog"
    logger = subprocess.Popen([processes.find_lcm_tool("lcm-logger"),
                               f"--lcm-url={with_receive_buffer(executive.lcm_url)}", "--quiet", str(log_file)],
                              stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        wait_until_logging(log_file)
        link.start_heartbeat()
        exchange = link.request(rcc.command_t.KIND_DRIVE, distance_m=0.2, velocity_control=True)
        result = link.wait_result(exchange, 120.0)
        link.stop_heartbeat()
        time.sleep(1.0)
    finally:
        logger.send_signal(signal.SIGINT)
        logger.wait(timeout=10)
    assert result.status == rcc.motion_result_t.STATUS_DONE, result.reason
    summary = rcc_cli("log", "summary", str(log_file))
    assert summary.returncode == 0, summary.stderr
    assert "RCC_WRENCH_SRR2K" in summary.stdout and "F/T samples" in summary.stdout
    assert f"seq {exchange.command.seq:>4} drive" in summary.stdout
    # Rates in simulated time: the action rate of the status (10 Hz), whatever the wall clock did.
    status = next(line.split() for line in summary.stdout.splitlines() if line.startswith("RCC_ROVER_STATUS_SRR2K"))
    assert "sim Hz" in summary.stdout and float(status[2]) == pytest.approx(10.0, rel=0.03)
    # Every F/T sample of the motion is in the log: 200 Hz for the motion plus its settle.
    samples = sum(rcc.wrench_t.decode(e.data).n_samples for e in lcm.EventLog(str(log_file), "r")
                  if e.channel == "RCC_WRENCH_SRR2K")
    assert samples == pytest.approx((result.duration_s + 0.5) * 200, abs=25)
    plot = rcc_cli("log", "plot", str(log_file), "--out-dir", str(tmp_path / "plots"))
    assert plot.returncode == 0, plot.stderr
    assert (tmp_path / "plots" / "wrench.png").stat().st_size > 10_000
    assert (tmp_path / "plots" / "velocity.png").stat().st_size > 10_000


def test_bench_executive_writes_the_real_time_factor(lcm_url, tmp_path):
    out = tmp_path / "bench.json"
    done = rcc_cli("bench", "executive", "--lcm-url", lcm_url, "--distance-m", "0.2", "--json", str(out))
    assert done.returncode == 0, done.stdout + done.stderr
    figures = json.loads(out.read_text())
    assert set(figures) >= {"real_time_factor", "physics_dt_s", "us_per_physics_step"}
    assert figures["physics_dt_s"] == 0.005
    assert figures["real_time_factor"] > 0 and figures["us_per_physics_step"] > 0


@pytest.mark.serial
def test_realtime_mode_paces_the_loop_and_reports_it(lcm_url, tmp_path):
    from rcc_supervisor import processes

    log = open(tmp_path / "realtime.log", "w")
    process = processes.start_executive(lcm_url, extra=["--realtime", "4"], stdout=log,
                                        stderr=subprocess.STDOUT)
    statuses = []
    try:
        with ExecutiveLink(lcm_url) as link:
            link.lc.subscribe("RCC_LOOP_STATUS", lambda _c, d: statuses.append(rcc.loop_status_t.decode(d)))
            link.wait_for_executive(30.0)
            link.start_heartbeat()
            started = time.monotonic()
            exchange = link.request(rcc.command_t.KIND_DRIVE, distance_m=0.04, velocity_control=True)
            result = link.wait_result(exchange, 60.0)
            wall = time.monotonic() - started
            link.spin(0.6)
            link.stop_heartbeat()
    finally:
        assert processes.stop_process(process) == 0
        log.close()
    assert result.status == rcc.motion_result_t.STATUS_DONE, result.reason
    # Paced at 4x: the motion cannot take less wall time than a quarter of its simulated time.
    assert wall >= 0.9 * result.duration_s / 4
    last = statuses[-1]
    assert last.mode == rcc.loop_status_t.MODE_REALTIME and last.realtime_factor_target == 4
    assert last.period_p50_s > 0 and last.period_max_s >= last.period_p99_s >= last.period_p50_s
    assert last.overruns >= 0


@pytest.mark.slow
def test_rcc_run_writes_a_run_folder_with_log_summary_and_plots(mission_run):
    run_dir = mission_run
    stdout, stderr = (run_dir / "rcc-run.stdout").read_text(), (run_dir / "rcc-run.stderr").read_text()
    assert "outcome: success" in stdout and "[phase2]" in stdout
    summary = json.loads((run_dir / "summary.json").read_text())
    assert summary["outcome"] == "success" and summary["executive_exit_code"] == 0
    for name in ("rcc.lcmlog", "map_topdown.png", "wrench_phases.png", "state_timeline.png"):
        assert (run_dir / name).stat().st_size > 1000, name
    events = list(lcm.EventLog(str(run_dir / "rcc.lcmlog"), "r"))
    results = [rcc.motion_result_t.decode(e.data) for e in events if e.channel == "RCC_MOTION_RESULT"]
    states = [rcc.supervisor_state_t.decode(e.data) for e in events if e.channel == "RCC_SUPERVISOR_STATE"]
    # lcm-logger is a UDP receiver: on a loaded machine it can miss a message of a --fast burst.
    # rcc run then says so, and the summary (from the supervisor's own link) stays complete.
    if len(results) < summary["commands"]["answered"]:
        assert "the LCM log lacks the results" in stderr
    assert any(s.fsm_state == "ALIGNED" and s.mission_step == "phase2" for s in states)


def test_a_logged_event_decodes_by_its_channel_and_junk_or_another_type_there_to_none():
    from rcc_supervisor.lcm_decode import decode

    ack = rcc.command_ack_t()
    ack.seq = 7
    data = ack.encode()
    assert decode("RCC_COMMAND_ACK", data).seq == 7
    assert decode("AN_UNKNOWN_CHANNEL", data).seq == 7          # by its fingerprint
    assert decode("RCC_COMMAND_ACK", rcc.heartbeat_t().encode()) is None  # another type's bytes
    assert decode("RCC_COMMAND_ACK", b"\x00\x01") is None       # shorter than a fingerprint
    assert decode("RCC_COMMAND_ACK", data[:12]) is None         # the fingerprint, then too little
