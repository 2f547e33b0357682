"""The --fast co-simulation runs in lockstep with the supervisor (executive/lockstep.h): a stalled
supervisor changes nothing in a run's numbers, and a killed one stops both rovers within 0.5 s of
simulated time (from SIM_TRUTH); in --realtime the wall-clock watchdog stops them."""

from __future__ import annotations

import subprocess
import sys
import textwrap
import time

import numpy as np
import pytest

import rcc
from rcc_supervisor import processes
from rcc_supervisor.executive_link import QUEUE_CAPACITY, ExecutiveLink

Cmd = rcc.command_t
pytestmark = pytest.mark.integration
STILL_MPS = 0.005  # a chassis slower than 5 mm/s is at rest (as in test_executive_motion.py)


def drive(link: ExecutiveLink, stall_after_s: float | None = None) -> rcc.motion_result_t:
    """A 40 cm velocity-controlled drive from a rebuilt world (seed 5); optionally the supervisor
    stops handling LCM for 2 s of wall time after `stall_after_s` (its heartbeat thread goes on)."""
    reset = link.request(Cmd.KIND_RESET_WORLD, timeout_s=5.0, world_seed=5, formation_error_x_m=0.002)
    link.wait_result(reset, 30.0)
    exchange = link.request(Cmd.KIND_DRIVE, timeout_s=5.0, distance_m=0.4, velocity_control=True,
                            leader_delay_s=1.0)
    if stall_after_s is not None:
        link.spin(stall_after_s)
        time.sleep(2.0)  # the stall: nothing handled, nothing echoed
    return link.wait_result(exchange, 120.0)


def loop_status(link: ExecutiveLink) -> rcc.loop_status_t:
    statuses = []
    subscription = link.lc.subscribe("RCC_LOOP_STATUS", lambda _c, data: statuses.append(rcc.loop_status_t.decode(data)))
    link.spin(0.6)
    link.lc.unsubscribe(subscription)
    return statuses[-1]


def test_a_supervisor_stalled_for_2_s_mid_drive_changes_nothing(link):
    link.start_heartbeat()
    steady = drive(link)
    waits_before = loop_status(link).lockstep_waits
    stalled = drive(link, stall_after_s=0.05)
    assert loop_status(link).lockstep_waits > waits_before, "the world never waited for the stalled supervisor"
    assert steady.status == stalled.status == rcc.motion_result_t.STATUS_DONE, (steady.reason, stalled.reason)
    for name in ("torque_z_mean_nm", "torque_z_std_nm", "force_y_mean_n", "force_y_std_n", "stats_ticks"):
        assert list(getattr(stalled, name)) == list(getattr(steady, name)), name
    assert stalled.srr_achieved_m == steady.srr_achieved_m
    assert stalled.srr2k_achieved_m == steady.srr2k_achieved_m
    assert stalled.duration_s == steady.duration_s


SUPERVISOR = textwrap.dedent("""
    import sys, time
    import rcc
    from rcc_supervisor.executive_link import ExecutiveLink
    link = ExecutiveLink(sys.argv[1], heartbeat_period_s=0.1)
    link.start_heartbeat()
    exchange = link.request(rcc.command_t.KIND_DRIVE, timeout_s=5.0, distance_m=4.0, velocity_control=True,
                            leader_delay_s=0.0)
    print("driving", flush=True)
    link.spin(600.0)
""")


def kill_mid_drive(lcm_url: str, moving_for_s: float):
    """Starts a supervisor process that commands a 4 m drive, SIGKILLs it once the rovers have
    moved for `moving_for_s` of wall time, and records everything until the motion's result.
    Returns (truth messages, supervisor heartbeats, result, wall time of the kill, and the
    (wall time received, simulated utime) of every truth message)."""
    truths, beats, results, statuses = [], [], [], []

    def on_truth(_channel, data):
        truth = rcc.sim_truth_t.decode(data)
        truths.append(truth)
        statuses.append((time.monotonic(), truth.utime))

    with ExecutiveLink(lcm_url) as observer:
        # The supervisor echoes every lockstep beacon (hundreds of heartbeats per second of wall
        # time in --fast): LCM's default queue of 30 per subscription would drop the newest of
        # them whenever this observer waits for a core.
        for channel, handler in (("SIM_TRUTH", on_truth),
                                 ("RCC_HEARTBEAT_SUPERVISOR", lambda _c, d: beats.append(rcc.heartbeat_t.decode(d))),
                                 ("RCC_MOTION_RESULT", lambda _c, d: results.append(rcc.motion_result_t.decode(d)))):
            observer.lc.subscribe(channel, handler).set_queue_capacity(QUEUE_CAPACITY)
        supervisor = subprocess.Popen([sys.executable, "-c", SUPERVISOR, lcm_url], stdout=subprocess.PIPE, text=True)
        assert supervisor.stdout.readline().strip() == "driving"
        observer.spin(moving_for_s)
        supervisor.kill()
        killed_at = time.monotonic()
        supervisor.wait()
        supervisor.stdout.close()
        deadline = time.monotonic() + 30.0
        while not results and time.monotonic() < deadline:
            observer.spin(0.05)
        observer.spin(0.3)
    assert results, "the executive never ended the motion of a dead supervisor"
    return truths, beats, results[-1], killed_at, statuses


def last_motion_utime(truths: list) -> int:
    """The last SIM_TRUTH time at which either chassis moved faster than STILL_MPS."""
    moving = [t.utime for t in truths
              if any(np.linalg.norm(t.linear_velocity_mps[i][:2]) > STILL_MPS
                     for i, name in enumerate(t.body_names) if name.endswith("/chassis"))]
    return max(moving)


def test_a_killed_supervisor_stops_both_rovers_within_half_a_second_of_simulated_time(lcm_url, executives):
    executives.start(lcm_url)
    # 0.3 s of wall time: in --fast a 4 m drive at 2.6 cm/s (154 s simulated) must still be under
    # way when the supervisor dies (the executive runs >100x real time when unhindered).
    truths, beats, result, _killed_at, _ = kill_mid_drive(lcm_url, moving_for_s=0.3)
    assert result.reason_code == rcc.motion_result_t.REASON_WATCHDOG, result.reason
    assert "declared dead" in result.reason
    acknowledged = max(b.utime for b in beats)  # the last simulated time the supervisor vouched for
    ran_on_s = (last_motion_utime(truths) - acknowledged) * 1e-6
    assert 0.0 < ran_on_s <= 0.5, (f"rovers moved {ran_on_s:.3f} s of simulated time after the last heartbeat "
                                   f"({len(beats)} heartbeats and {len(truths)} truths seen)")


@pytest.mark.serial
def test_a_killed_supervisor_stops_both_rovers_within_half_a_second_of_wall_time_in_realtime(lcm_url, tmp_path):
    log = open(tmp_path / "executive.log", "w")
    executive = processes.start_executive(lcm_url, extra=["--realtime", "1"], stdout=log, stderr=subprocess.STDOUT)
    try:
        with ExecutiveLink(lcm_url) as probe:
            probe.wait_for_executive(30.0)
        _truths, _beats, result, killed_at, statuses = kill_mid_drive(lcm_url, moving_for_s=1.5)
    finally:
        processes.stop_process(executive)
        log.close()
    assert result.reason_code == rcc.motion_result_t.REASON_WATCHDOG, result.reason
    assert "heartbeat silent" in result.reason
    # At 1x real time the simulated clock is the wall clock: the kill, on the world's clock, is
    # the truth last received before it.
    killed_utime = max(utime for at, utime in statuses if at <= killed_at)
    ran_on_s = (last_motion_utime(_truths) - killed_utime) * 1e-6
    assert 0.0 < ran_on_s <= 0.5, f"rovers moved {ran_on_s:.3f} s after the kill"
