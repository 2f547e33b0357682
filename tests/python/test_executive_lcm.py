"""The executive's command contract, exercised over real LCM against a real rcc-executive:
every command gets exactly one acknowledgement; bad input is rejected with a reason that names
what was wrong and changes nothing; the executive survives all of it."""

from __future__ import annotations

import math
import signal
import subprocess
import sys

import pytest

import rcc
from rcc_supervisor import processes

Ack = rcc.command_ack_t
Cmd = rcc.command_t
Result = rcc.motion_result_t

pytestmark = pytest.mark.integration


def assert_rejected(exchange, code, *words):
    assert exchange.ack is not None, "no acknowledgement"
    assert not exchange.ack.accepted, f"accepted: {exchange.command}"
    assert exchange.ack.reason_code == code, exchange.ack.reason
    for word in words:
        assert word in exchange.ack.reason, exchange.ack.reason


def executive_version() -> str:
    done = subprocess.run([processes.find_executive(), "--version"], capture_output=True, text=True,
                          timeout=10, check=True)
    return done.stdout.split()[-1]


def test_ping_is_acknowledged_once_with_the_executive_version(link):
    version = executive_version()
    exchanges = [link.request(Cmd.KIND_PING) for _ in range(5)]
    link.spin(0.3)  # anything late would show up as a duplicate
    for exchange in exchanges:
        assert exchange.ack.accepted
        assert exchange.ack.reason_code == Ack.REASON_NONE
        assert exchange.ack.executive_version == version
        assert exchange.ack.seq == exchange.command.seq
        assert exchange.result is None, "a ping has no motion result"
    assert link.counters.duplicate_acks == 0
    assert link.counters.unmatched_acks == 0


def test_accepted_command_gets_exactly_one_result(link):
    exchange = link.request(Cmd.KIND_SET_ROLES, leader="srr2k")
    result = link.wait_result(exchange, 2.0)
    link.spin(0.3)
    assert exchange.ack.accepted
    assert result.status == Result.STATUS_DONE
    assert "srr2k" in result.reason
    assert link.counters.duplicate_results == 0


@pytest.mark.parametrize(
    "kind, fields, code, words",
    [
        (Cmd.KIND_DRIVE, {"distance_m": math.nan}, Ack.REASON_NON_FINITE, ["distance_m", "nan"]),
        (Cmd.KIND_CRAB, {"speed_mps": math.inf}, Ack.REASON_NON_FINITE, ["speed_mps", "inf"]),
        (Cmd.KIND_TURN, {"angle_rad": -math.inf}, Ack.REASON_NON_FINITE, ["angle_rad", "-inf"]),
        # a field the kind does not use must still be finite
        (Cmd.KIND_STOP, {"arm_reach_m": math.nan}, Ack.REASON_NON_FINITE, ["arm_reach_m"]),
        (Cmd.KIND_DRIVE, {"distance_m": 25.0}, Ack.REASON_OUT_OF_RANGE, ["distance_m", "25", "[-20, 20]"]),
        (Cmd.KIND_TURN, {"angle_rad": 4.0}, Ack.REASON_OUT_OF_RANGE, ["angle_rad", "pi"]),
        (Cmd.KIND_DRIVE, {"distance_m": 1.0, "speed_mps": -0.1}, Ack.REASON_OUT_OF_RANGE, ["speed_mps"]),
        (Cmd.KIND_ARM, {"arm_reach_m": 2.0}, Ack.REASON_OUT_OF_RANGE, ["arm_reach_m"]),
        (Cmd.KIND_OBSERVE, {"observe_repeats": 1000}, Ack.REASON_OUT_OF_RANGE, ["observe_repeats"]),
        (42, {}, Ack.REASON_UNKNOWN_KIND, ["kind = 42"]),
        (Cmd.KIND_RESET_WORLD, {"world_seed": -1}, Ack.REASON_OUT_OF_RANGE, ["world_seed"]),
        (Cmd.KIND_RESET_WORLD, {"formation_error_x_m": 0.5}, Ack.REASON_OUT_OF_RANGE, ["formation_error_x_m"]),
        (-3, {}, Ack.REASON_UNKNOWN_KIND, ["kind = -3"]),
        (Cmd.KIND_GRIP, {"rover": "rover3"}, Ack.REASON_UNKNOWN_ROVER, ["rover3", "srr2k"]),
        (Cmd.KIND_SET_ROLES, {"leader": "bob"}, Ack.REASON_UNKNOWN_ROVER, ["bob"]),
        # the executive starts with the beam in both grippers: unequal crabs would shear it
        (Cmd.KIND_INDEPENDENT_CRAB, {"srr_distance_m": 0.03}, Ack.REASON_HOLDING_BEAM,
         ["independent_crab refused", "srr and srr2k hold a beam", "release first"]),
        (Cmd.KIND_INDEPENDENT_TURN, {"srr2k_angle_rad": 0.02}, Ack.REASON_HOLDING_BEAM,
         ["independent_turn refused", "srr and srr2k hold a beam"]),
    ],
)
def test_bad_command_is_rejected_with_its_reason_and_changes_nothing(link, kind, fields, code, words):
    bad = link.request(kind, **fields)
    assert_rejected(bad, code, *words)
    # Nothing changed: the rejected seq was not consumed, so the same seq is accepted next.
    retry = link.send(link.make_command(Cmd.KIND_SET_ROLES, seq=bad.command.seq, leader="srr"))
    link.wait_ack(retry, 2.0)
    assert retry.ack.accepted, retry.ack.reason
    link.spin(0.2)
    assert bad.result is None, "a rejected command must not produce a result"


def test_duplicate_and_stale_sequence_numbers_are_rejected(link):
    first = link.send(link.make_command(Cmd.KIND_SET_ROLES, seq=5, leader="srr"))
    link.wait_ack(first, 2.0)
    assert first.ack.accepted
    link.wait_result(first, 2.0)
    duplicate = link.send(link.make_command(Cmd.KIND_SET_ROLES, seq=5, leader="srr2k"))
    link.wait_ack(duplicate, 2.0)
    assert_rejected(duplicate, Ack.REASON_DUPLICATE_SEQ, "seq = 5", "> 5")
    stale = link.send(link.make_command(Cmd.KIND_SET_ROLES, seq=3, leader="srr2k"))
    link.wait_ack(stale, 2.0)
    assert_rejected(stale, Ack.REASON_STALE_SEQ, "seq = 3", "stale")
    after = link.send(link.make_command(Cmd.KIND_SET_ROLES, seq=6, leader="srr2k"))
    link.wait_ack(after, 2.0)
    assert after.ack.accepted
    assert link.wait_result(after, 2.0).reason == "leader = srr2k"


def test_session_zero_is_rejected(link):
    acks = []
    subscription = link.lc.subscribe("RCC_COMMAND_ACK", lambda _c, data: acks.append(Ack.decode(data)))
    command = link.make_command(Cmd.KIND_STOP)
    command.session_id = 0
    link.send(command)
    link.spin(0.5)
    link.lc.unsubscribe(subscription)
    assert len(acks) == 1
    assert not acks[0].accepted
    assert acks[0].reason_code == Ack.REASON_WRONG_SESSION
    assert "session_id = 0" in acks[0].reason


def test_second_live_session_is_refused_and_may_still_ping(executive, link):
    from rcc_supervisor.executive_link import ExecutiveLink

    link.start_heartbeat()
    owner = link.request(Cmd.KIND_SET_ROLES, leader="srr")
    assert owner.ack.accepted
    with ExecutiveLink(executive.lcm_url) as intruder:
        refused = intruder.request(Cmd.KIND_SET_ROLES, leader="srr2k")
        assert_rejected(refused, Ack.REASON_WRONG_SESSION, f"session {link.session_id}")
        assert intruder.request(Cmd.KIND_PING).ack.accepted
    link.stop_heartbeat()


def test_silent_owner_can_be_taken_over_after_the_session_timeout(executive, link):
    from rcc_supervisor.executive_link import ExecutiveLink

    assert link.request(Cmd.KIND_SET_ROLES, leader="srr").ack.accepted
    link.spin(2.2)  # executive.session_timeout_s = 2.0, no heartbeats from `link`
    with ExecutiveLink(executive.lcm_url) as successor:
        taken = successor.request(Cmd.KIND_SET_ROLES, leader="srr2k")
        assert taken.ack.accepted, taken.ack.reason


def loop_status_after(lc) -> rcc.loop_status_t:
    """The first RCC_LOOP_STATUS (4 Hz) published after this call, on raw LCM `lc`."""
    seen = []
    subscription = lc.subscribe("RCC_LOOP_STATUS", lambda _c, d: seen.append(rcc.loop_status_t.decode(d)))
    try:
        for _ in range(100):
            if seen:
                break
            lc.handle_timeout(50)
    finally:
        lc.unsubscribe(subscription)
    assert seen, "no RCC_LOOP_STATUS"
    return seen[0]


def send_junk_and_count_acks(link, payloads, channel="RCC_COMMAND"):
    """Publishes `payloads` on `channel`; (acks the executive sent in the next 0.5 s, the loop
    status's malformed_dropped before and after)."""
    import lcm

    listener = lcm.LCM(link.lcm_url)
    acks = []
    listener.subscribe("RCC_COMMAND_ACK", lambda _c, d: acks.append(Ack.decode(d)))
    before = loop_status_after(listener).malformed_dropped
    acks.clear()
    for payload in payloads:
        link.publish_raw(channel, payload)
    for _ in range(10):
        listener.handle_timeout(50)
    after = loop_status_after(listener).malformed_dropped
    return acks, before, after


@pytest.mark.parametrize("payload", [b"", b"\x00" * 3, b"garbage that is not a command_t" * 4])
def test_malformed_message_is_counted_not_answered_and_the_executive_keeps_serving(link, payload):
    acks, before, after = send_junk_and_count_acks(link, [payload] * 3)
    assert acks == [], "the executive answered junk"
    assert after - before == 3
    assert link.request(Cmd.KIND_PING).ack.accepted


def test_message_of_another_type_on_the_command_or_heartbeat_channel_is_malformed(link):
    beat = rcc.heartbeat_t()
    beat.sender = "not a command"
    acks, before, after = send_junk_and_count_acks(link, [beat.encode()])
    assert acks == [] and after - before == 1
    command = rcc.command_t()
    acks, before, after = send_junk_and_count_acks(link, [command.encode()], "RCC_HEARTBEAT_SUPERVISOR")
    assert acks == [] and after - before == 1


@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM])
def test_executive_exits_cleanly_on_signal(executive, sig):
    assert executive.stop(sig) == 0


@pytest.mark.parametrize(
    "override, words",
    [
        ("control.drive.kp_cmps_per_lbfin=-0.4", ["control.drive.kp_cmps_per_lbfin", "-0.4", "[0, 100]"]),
        ("safety.max_force_y_n=nan", ["safety.max_force_y_n", "nan"]),
        ("safety.sustain_samples=2.5", ["safety.sustain_samples", "integer"]),
        ("control.drive.gain=1", ["unknown key control.drive.gain"]),
    ],
)
def test_bad_config_stops_start_up_with_the_key_value_and_range(override, words):
    done = subprocess.run([processes.find_executive(), "--set", override], capture_output=True,
                          text=True, timeout=10)
    assert done.returncode == 2
    for word in words:
        assert word in done.stderr, done.stderr


def test_broken_config_file_is_refused(tmp_path):
    broken = tmp_path / "broken.toml"
    broken.write_text("[control.drive\nkp_cmps_per_lbfin = 0.4\n")
    done = subprocess.run([processes.find_executive(), "--config", str(broken)], capture_output=True,
                          text=True, timeout=10)
    assert done.returncode == 2
    assert "broken.toml" in done.stderr and "not valid TOML" in done.stderr


def test_help_lists_the_options():
    done = subprocess.run([processes.find_executive(), "--help"], capture_output=True, text=True,
                          timeout=10)
    assert done.returncode == 0
    for option in ("--config", "--set", "--lcm-url"):
        assert option in done.stdout


def test_rcc_ping_finds_the_executive(executive):
    done = subprocess.run([sys.executable, "-m", "rcc_supervisor.cli", "ping", "--lcm-url",
                           executive.lcm_url], capture_output=True, text=True, timeout=30)
    assert done.returncode == 0, done.stderr
    assert f"rcc-executive {executive_version()}" in done.stdout and "round trip" in done.stdout


def test_rcc_ping_without_executive_fails_clearly(lcm_url):
    done = subprocess.run([sys.executable, "-m", "rcc_supervisor.cli", "ping", "--lcm-url", lcm_url,
                           "--timeout-s", "0.5", "--count", "1"], capture_output=True, text=True,
                          timeout=30)
    assert done.returncode == 1
    assert "no rcc-executive answered" in done.stderr
