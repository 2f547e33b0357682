"""Cooperative transport through the real executive over LCM (§3.2.2): formation motions with the
follower's velocity control, the safety stop through the beam, the watchdog, stop and busy
handling, role swaps and determinism."""

from __future__ import annotations

import math
import signal
import subprocess
import sys
import textwrap
import time

import lcm
import pytest

import rcc
from rcc_supervisor.executive_link import ExecutiveLink

Ack = rcc.command_ack_t
Cmd = rcc.command_t
Event = rcc.safety_event_t
Result = rcc.motion_result_t

pytestmark = pytest.mark.integration

SRR, SRR2K = 0, 1


@pytest.fixture
def team(link):
    """The supervisor link with its heartbeat running (the executive's watchdog needs it)."""
    link.start_heartbeat()
    yield link
    link.stop_heartbeat()


def run_motion(link, kind, timeout_s=300.0, **fields):
    exchange = link.request(kind, **fields)
    assert exchange.ack.accepted, exchange.ack.reason
    return link.wait_result(exchange, timeout_s)


def test_controlled_drive_reaches_its_target_in_formation(team):
    result = run_motion(team, Cmd.KIND_DRIVE, distance_m=0.6, velocity_control=True)
    assert result.status == Result.STATUS_DONE, result.reason
    # The leader ends its motion at its target, within 1 cm by its own odometry.
    assert result.srr_achieved_m == pytest.approx(0.6, abs=0.01)
    # The follower stays in formation by the paper's measure, its mean T_Z (below). Its odometry
    # differs from the leader's by the two rovers' different slip on this sand, so it only has
    # to agree roughly.
    assert result.stats_ticks[SRR2K] > 50
    assert result.srr2k_achieved_m == pytest.approx(result.srr_achieved_m, abs=0.1)
    # A fifth of the 4 N·m stop: the P-only law holds a standing error Δv/K_P that grows with V_B.
    assert abs(result.torque_z_mean_nm[SRR2K]) < 0.8
    assert result.first_tripped_rover == ""
    # σ over the raw 200 Hz samples against σ over the tick means (20 samples each) of the same
    # window. Law of total variance: raw² (n-1)/n = means² (N-1)/N + W, W the mean variance within
    # a tick, which holds at least the sensor's white noise, (19/20) σ_noise² in expectation
    # (config/world.toml [world.ft_sensor]: 0.1 N and 0.005 N·m per sample at 200 Hz).
    for rover in (SRR, SRR2K):
        ticks = result.stats_ticks[rover]
        samples = 20 * ticks
        for raw, means, noise in ((result.force_y_raw_std_n[rover], result.force_y_std_n[rover], 0.1),
                                  (result.torque_z_raw_std_nm[rover], result.torque_z_std_nm[rover], 0.005)):
            within = raw**2 * (samples - 1) / samples - means**2 * (ticks - 1) / ticks
            assert within >= 0.8 * (19 / 20) * noise**2, (rover, raw, means)


def test_the_drive_statistics_keep_the_laws_error_apart_from_the_lateral_force_torque(executives, lcm_url):
    """Eq. 5: E_D = T_Z - T_Z0 - T_FY, T_FY = l·F_Y. The drive law regulates E_D, and the sensor's
    T_Z - T_Z0 carries T_FY besides it. With each rover's steering ~1° off (seeded) the two
    rovers drive on diverging lines and, under the paper's law (speed only), load the slides along
    the beam (F_Y of several N); the
    result's two statistics then differ by l·F_Y over the same ticks, with l and its sign those
    of control.lateral_force_lever_arm_m (+0.04 m, config/rcc.toml)."""
    executives.start(lcm_url, ["world.kinematic_error.steering_offset_sigma_rad=0.02"])
    with ExecutiveLink(lcm_url) as link:
        link.start_heartbeat()
        reset = run_motion(link, Cmd.KIND_RESET_WORLD, world_seed=5)
        assert reset.status == Result.STATUS_DONE, reset.reason
        references = []
        subscription = link.lc.subscribe(
            "RCC_ROVER_STATUS_SRR2K",
            lambda _c, d: references.append(rcc.rover_status_t.decode(d).reference_force_y_n))
        result = run_motion(link, Cmd.KIND_DRIVE, distance_m=1.0, velocity_control=True, leader_delay_s=2.0,
                            formation_law=Cmd.FORMATION_PAPER)
        link.lc.unsubscribe(subscription)
        link.stop_heartbeat()
    assert result.status == Result.STATUS_DONE, result.reason
    assert abs(result.force_y_mean_n[SRR2K]) > 5.0, "the diverging lines load the slides"
    force_y_n = result.force_y_mean_n[SRR2K] + references[-1]  # the follower's F_Y itself, mean
    lateral_torque_nm = result.torque_z_mean_nm[SRR2K] - result.drive_error_mean_nm[SRR2K]
    assert lateral_torque_nm == pytest.approx(0.04 * force_y_n, abs=1e-9)
    assert abs(lateral_torque_nm) > 0.2, "the lateral force shows in T_Z, not in the law's error"
    assert result.drive_error_std_nm[SRR2K] > 0.0


def test_controlled_crab_moves_the_team_sideways(team):
    result = run_motion(team, Cmd.KIND_CRAB, distance_m=-0.3, velocity_control=True)
    assert result.status == Result.STATUS_DONE, result.reason
    assert result.srr_achieved_m == pytest.approx(0.3, abs=0.01)  # progress along the crab
    assert result.srr2k_achieved_m == pytest.approx(result.srr_achieved_m, abs=0.03)
    assert abs(result.force_y_mean_n[SRR2K]) < 10.0


def mismatched_drive(executives, lcm_url, overrides=()):
    """The follower's wheels are 15 % larger than it believes: open loop it runs ahead until a
    monitor trips. Returns the result and the safety events by rover."""
    executives.start(lcm_url, ["world.srr2k.wheel_radius_bias=0.15", *overrides])
    events = {}
    with ExecutiveLink(lcm_url) as link:
        link.lc.subscribe("RCC_SAFETY_EVENT", lambda _c, d: events.setdefault(rcc.safety_event_t.decode(d).rover,
                                                                              rcc.safety_event_t.decode(d)))
        link.start_heartbeat()
        result = run_motion(link, Cmd.KIND_DRIVE, distance_m=2.0, velocity_control=False,
                            leader_delay_s=0.0)
        link.spin(0.2)
        link.stop_heartbeat()
    assert result.status == Result.STATUS_FAILED
    assert result.reason_code == Result.REASON_SAFETY_STOP
    assert result.first_tripped_rover in ("srr", "srr2k")
    assert result.srr_achieved_m < 2.0 and result.srr2k_achieved_m < 2.0, "neither covered the distance"
    return result, events


def test_forced_speed_mismatch_trips_one_rover_and_the_other_stops_within_two_ticks(executives, lcm_url):
    # The beam's twist reaches both wrists: the other rover trips on its own monitor in the same
    # tick or is told over the link (a fault on one sensor alone: tests/python/test_faults.py).
    result, events = mismatched_drive(executives, lcm_url)
    first = SRR if result.first_tripped_rover == "srr" else SRR2K
    other_name = ("srr", "srr2k")[1 - first]
    assert events[result.first_tripped_rover].cause in (Event.CAUSE_TORQUE_Z, Event.CAUSE_FORCE_Y)
    assert events[other_name].cause in (Event.CAUSE_TORQUE_Z, Event.CAUSE_FORCE_Y, Event.CAUSE_PARTNER_STOPPED)
    # Told over the link: the trip at an F/T sample inside tick k goes out with tick k + 1's
    # message and arrives link.latency_s (0.02 s) later, read at tick k + 2.
    assert 0 <= result.trip_tick[1 - first] - result.trip_tick[first] <= 2, tuple(result.trip_tick)


def test_with_the_radio_down_from_the_start_the_follower_never_moves_and_the_leader_stops(executives, lcm_url):
    # The link is out before the leader's first message: the follower never gets the motion's
    # sync, so it never starts, and the leader drives alone into the held beam until its own wrist
    # trips (6.4 cm, 2.9 s at seed 1). Nothing moves after the trip.
    result, events = mismatched_drive(executives, lcm_url, ["faults.link_outage.start_s=0.0",
                                                            "faults.link_outage.duration_s=600.0",
                                                            "link.silence_timeout_s=60.0"])
    assert result.first_tripped_rover == "srr"
    assert events["srr"].cause in (Event.CAUSE_TORQUE_Z, Event.CAUSE_FORCE_Y), events["srr"].description
    assert abs(result.srr2k_achieved_m) < 0.001, "the follower never started"
    assert 0.0 < result.srr_achieved_m < 0.2, "the leader stopped within centimetres of the held beam's pull"


def test_with_the_radio_down_under_way_the_beam_stops_the_other_rover(executives, lcm_url):
    # The link goes out 0.5 s into the drive, after the follower has the sync, and the silence
    # check waits 60 s (the mismatch trips a rover long before): the tripped rover cannot tell its
    # partner, which must stop through the beam alone.
    result, events = mismatched_drive(executives, lcm_url, ["faults.link_outage.start_s=0.5",
                                                            "faults.link_outage.duration_s=600.0",
                                                            "link.silence_timeout_s=60.0"])
    assert result.srr_achieved_m > 0.1 and result.srr2k_achieved_m > 0.1, "both were under way"
    first = SRR if result.first_tripped_rover == "srr" else SRR2K
    other_name = ("srr", "srr2k")[1 - first]
    assert events[other_name].cause in (Event.CAUSE_TORQUE_Z, Event.CAUSE_FORCE_Y), events[other_name].description
    # Bound: the other rover trips through the beam within 100 action ticks (10 s) of the first.
    # Worst case, the leading rover trips first (at +4 N·m): the trailing one, still driving at
    # 2 cm/s, has to turn the twist to -4 N·m - 8 N·m at ~0.6 N·m per cm of relative travel,
    # ~14 cm, ~7 s. When the trailing rover trips first, the leading one follows within ticks.
    assert 0 <= result.trip_tick[1 - first] - result.trip_tick[first] <= 100, tuple(result.trip_tick)


@pytest.mark.serial
def test_supervisor_that_dies_mid_motion_leaves_both_rovers_stopped(executive, tmp_path):
    script = tmp_path / "supervisor.py"
    script.write_text(textwrap.dedent(f"""
        import sys, time, rcc
        from rcc_supervisor.executive_link import ExecutiveLink
        link = ExecutiveLink({executive.lcm_url!r})
        link.start_heartbeat()
        exchange = link.request(rcc.command_t.KIND_DRIVE, distance_m=5.0, velocity_control=True)
        print("accepted" if exchange.ack.accepted else exchange.ack.reason, flush=True)
        time.sleep(600)
    """))
    observer = lcm.LCM(executive.lcm_url)
    results, truths = [], []
    observer.subscribe("RCC_MOTION_RESULT", lambda _c, d: results.append((time.monotonic(), Result.decode(d))))
    truth_sub = observer.subscribe("SIM_TRUTH", lambda _c, d: truths.append(rcc.sim_truth_t.decode(d)))
    truth_sub.set_queue_capacity(100000)
    supervisor = subprocess.Popen([sys.executable, str(script)], stdout=subprocess.PIPE, text=True)
    try:
        assert supervisor.stdout.readline().strip() == "accepted"
        observer.handle_timeout(300)
        killed_at = time.monotonic()
        supervisor.send_signal(signal.SIGKILL)
        supervisor.wait()
        deadline = time.monotonic() + 10.0
        while not results and time.monotonic() < deadline:
            observer.handle_timeout(50)
    finally:
        supervisor.kill()
        supervisor.stdout.close()
    assert results, "no motion result after the supervisor died"
    arrived_at, result = results[0]
    assert result.status == Result.STATUS_FAILED
    assert result.reason_code == Result.REASON_WATCHDOG, result.reason
    # --fast: the world waits in lockstep for the dead supervisor, which is declared dead after
    # executive.liveness_timeout_s (5 s wall); then one action tick and the 0.5 s simulated settle
    # (and, on a machine at load 10, up to ~2 s of scheduling: the bound allows 3 s).
    assert "declared dead" in result.reason
    assert 4.5 <= arrived_at - killed_at < 5.0 + 3.0  # the last heartbeat came just before the kill
    observer.handle_timeout(200)
    last = truths[-1]
    for body in ("srr/chassis", "srr2k/chassis"):
        velocity = last.linear_velocity_mps[last.body_names.index(body)]
        assert max(abs(v) for v in velocity[:2]) < 0.005, f"{body} still moving: {velocity}"


def test_stop_command_ends_the_motion_and_busy_executive_refuses_motions(team):
    drive = team.request(Cmd.KIND_DRIVE, distance_m=5.0, velocity_control=True)
    assert drive.ack.accepted
    second = team.request(Cmd.KIND_CRAB, distance_m=0.1)
    assert not second.ack.accepted and second.ack.reason_code == Ack.REASON_BUSY
    assert team.request(Cmd.KIND_PING).ack.accepted
    stop = team.request(Cmd.KIND_STOP)
    assert stop.ack.accepted
    assert team.wait_result(stop, 5.0).status == Result.STATUS_DONE
    result = team.wait_result(drive, 30.0)
    assert result.status == Result.STATUS_STOPPED
    assert result.reason_code == Result.REASON_STOP_COMMAND
    assert result.srr_achieved_m < 5.0


def test_another_session_may_stop_the_rovers(executive, team):
    drive = team.request(Cmd.KIND_DRIVE, distance_m=5.0, velocity_control=True)
    assert drive.ack.accepted
    with ExecutiveLink(executive.lcm_url) as console:
        stop = console.request(Cmd.KIND_STOP)
        assert stop.ack.accepted, stop.ack.reason
        assert console.request(Cmd.KIND_SET_ROLES, leader="srr2k").ack.reason_code == Ack.REASON_WRONG_SESSION
    result = team.wait_result(drive, 30.0)
    assert result.status == Result.STATUS_STOPPED


def test_roles_swap_between_motions(team):
    swap = run_motion(team, Cmd.KIND_SET_ROLES, timeout_s=10.0, leader="srr2k")
    assert swap.status == Result.STATUS_DONE
    result = run_motion(team, Cmd.KIND_DRIVE, distance_m=0.5, velocity_control=True)
    assert result.status == Result.STATUS_DONE, result.reason
    # SRR2K now leads: it ends at its own target; SRR (on the left) follows, in formation (its
    # mean T_Z under a quarter of the 4 N·m stop; slip on this sand is in its odometry).
    assert result.srr2k_achieved_m == pytest.approx(0.5, abs=0.01)
    assert result.stats_ticks[SRR] > 50
    assert abs(result.torque_z_mean_nm[SRR]) <= 1.0, result.torque_z_mean_nm
    assert result.srr_achieved_m == pytest.approx(0.5, abs=0.1)


def test_same_seed_gives_the_same_motion_bit_for_bit(executives, lcm_url):
    outcomes = []
    for _ in range(2):
        running = executives.start(lcm_url, ["world.seed=11"])
        with ExecutiveLink(lcm_url) as link:
            link.start_heartbeat()
            result = run_motion(link, Cmd.KIND_DRIVE, distance_m=0.4, velocity_control=True)
            link.stop_heartbeat()
        running.stop()
        outcomes.append((result.duration_s, result.srr_achieved_m, result.srr2k_achieved_m,
                         tuple(result.torque_z_mean_nm), tuple(result.torque_z_std_nm),
                         tuple(result.force_y_mean_n), tuple(result.force_y_std_n)))
    assert outcomes[0] == outcomes[1]


def test_a_quiet_executive_sends_truth_at_the_motions_ends_only_and_moves_the_same(executives, lcm_url):
    """motion.telemetry=false, truth_every_ticks=0 (a campaign's executives): no wrench or status
    stream, SIM_TRUTH exactly at the motion's first and last tick, and the same motion to the bit
    as with every stream on: what the executive publishes changes nothing in the world."""
    quiet = ["motion.telemetry=false", "motion.truth_every_ticks=0"]
    outcomes, counts, truth_times = [], [], []
    for overrides in (quiet, []):
        running = executives.start(lcm_url, ["world.seed=11", *overrides])
        seen: dict[str, int] = {}
        times: list[int] = []
        with ExecutiveLink(lcm_url) as link:
            def count(channel, data):
                seen[channel] = seen.get(channel, 0) + 1
                if channel == "SIM_TRUTH":
                    times.append(rcc.sim_truth_t.decode(data).utime)
            subscription = link.lc.subscribe("RCC_WRENCH_.*|RCC_ROVER_STATUS_.*|SIM_TRUTH", count)
            link.start_heartbeat()
            result = run_motion(link, Cmd.KIND_DRIVE, distance_m=0.4, velocity_control=True)
            link.stop_heartbeat()
            link.lc.unsubscribe(subscription)
        running.stop()
        outcomes.append((result.duration_s, result.srr_achieved_m, result.srr2k_achieved_m,
                         tuple(result.torque_z_mean_nm), tuple(result.torque_z_std_nm),
                         tuple(result.force_y_mean_n), tuple(result.force_y_std_n)))
        counts.append(seen)
        truth_times.append(times)
    assert counts[0] == {"SIM_TRUTH": 2}, counts[0]
    assert truth_times[0] == [truth_times[1][0], truth_times[1][-1]], "start and end as in the full stream"
    assert truth_times[0][1] > truth_times[0][0]
    assert counts[1]["RCC_WRENCH_SRR"] > 50 and counts[1]["RCC_ROVER_STATUS_SRR2K"] > 50, counts[1]
    assert outcomes[0] == outcomes[1]


def _yaw(quaternion_wxyz):
    w, x, y, z = quaternion_wxyz
    return math.atan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z))


def test_ackermann_turn_yaws_the_team_about_the_beam_midpoint(team):
    truths = []
    subscription = team.lc.subscribe("SIM_TRUTH", lambda _c, d: truths.append(rcc.sim_truth_t.decode(d)))
    subscription.set_queue_capacity(100000)
    result = run_motion(team, Cmd.KIND_TURN, angle_rad=0.1, velocity_control=False)
    team.spin(0.2)
    team.lc.unsubscribe(subscription)
    assert result.status == Result.STATUS_DONE, result.reason
    assert result.achieved_angle_rad == pytest.approx(0.1, abs=0.01)
    first, last = truths[0], truths[-1]
    index = {name: i for i, name in enumerate(first.body_names)}
    for rover in ("srr", "srr2k"):
        i = index[f"{rover}/chassis"]
        turned = _yaw(last.quaternion_wxyz[i]) - _yaw(first.quaternion_wxyz[i])
        assert turned == pytest.approx(0.1, abs=0.02), rover  # both chassis yaw by the angle
    # The beam's midpoint is the centre of the turn: it moves far less than the rovers do.
    mid = [0.5 * (first.position_m[index["srr/gripper"]][k] + first.position_m[index["srr2k/gripper"]][k])
           for k in range(2)]
    mid_end = [0.5 * (last.position_m[index["srr/gripper"]][k] + last.position_m[index["srr2k/gripper"]][k])
               for k in range(2)]
    moved = sum((a - b) ** 2 for a, b in zip(mid, mid_end)) ** 0.5
    srr_moved = sum((first.position_m[index["srr/chassis"]][k] - last.position_m[index["srr/chassis"]][k]) ** 2
                    for k in range(2)) ** 0.5
    assert moved < 0.3 * srr_moved


def test_independent_drives_move_each_rover_its_own_distance(team):
    result = run_motion(team, Cmd.KIND_INDEPENDENT_DRIVE, srr_distance_m=0.02, srr2k_distance_m=-0.01)
    assert result.status == Result.STATUS_DONE, result.reason
    assert result.srr_achieved_m == pytest.approx(0.02, abs=0.003)
    assert result.srr2k_achieved_m == pytest.approx(0.01, abs=0.003)  # progress along its own -x


def released_motion(team, kind, **fields):
    """Both grippers released, then the motion: its result and the first and last SIM_TRUTH of
    it (the world as it starts and as it ends)."""
    released = run_motion(team, Cmd.KIND_RELEASE)
    assert released.status == Result.STATUS_DONE, released.reason
    truths = []
    subscription = team.lc.subscribe("SIM_TRUTH", lambda _c, d: truths.append(rcc.sim_truth_t.decode(d)))
    subscription.set_queue_capacity(100000)
    result = run_motion(team, kind, **fields)
    team.spin(0.2)
    team.lc.unsubscribe(subscription)
    assert result.status == Result.STATUS_DONE, result.reason
    return result, truths[0], truths[-1]


def test_independent_crabs_move_each_free_rover_its_own_distance_sideways(team):
    # Held, the beam ties the rovers: unequal crabs would shear it, and the executive refuses them
    # (test_executive_lcm.py). Released, each rover crabs its own distance along its own +y.
    result, first, last = released_motion(team, Cmd.KIND_INDEPENDENT_CRAB, srr_distance_m=0.04,
                                          srr2k_distance_m=-0.03)
    assert result.srr_achieved_m == pytest.approx(0.04, abs=0.003)    # progress along its own +y
    assert result.srr2k_achieved_m == pytest.approx(0.03, abs=0.003)  # ... and along its own -y
    index = {name: i for i, name in enumerate(first.body_names)}
    for rover, distance in (("srr", 0.04), ("srr2k", -0.03)):
        i = index[f"{rover}/chassis"]
        yaw = _yaw(first.quaternion_wxyz[i])
        dx, dy = (last.position_m[i][k] - first.position_m[i][k] for k in range(2))
        sideways = -dx * math.sin(yaw) + dy * math.cos(yaw)   # along the chassis' own +y (left)
        along = dx * math.cos(yaw) + dy * math.sin(yaw)
        assert sideways == pytest.approx(distance, abs=0.01), rover  # the sand's slip: 1 cm
        assert abs(along) < 0.01, rover


def test_independent_turns_yaw_each_free_rover_about_its_own_centre(team):
    _result, first, last = released_motion(team, Cmd.KIND_INDEPENDENT_TURN, srr_angle_rad=0.03,
                                           srr2k_angle_rad=-0.02)
    index = {name: i for i, name in enumerate(first.body_names)}
    for rover, angle in (("srr", 0.03), ("srr2k", -0.02)):
        i = index[f"{rover}/chassis"]
        turned = _yaw(last.quaternion_wxyz[i]) - _yaw(first.quaternion_wxyz[i])
        # counter-clockwise positive; ended by wheel odometry, which a point turn's skid on the
        # sand fools by a tenth (srr: 26.6 mrad of 30), as the team turn's 20 % above
        assert turned == pytest.approx(angle, rel=0.2), rover
        assert abs(turned) < abs(angle), rover  # the skid loses turn, it never adds it
        moved = math.dist(first.position_m[i][:2], last.position_m[i][:2])
        assert moved < 0.01, rover  # about its own centre, not the team's
