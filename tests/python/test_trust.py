"""Trust the other way: every message the supervisor acts on is the executive's. An attacker on
the LCM group (no key) sniffs each command's session and seq from RCC_COMMAND and answers it at
once - forged observations, acks, results, heartbeats, status and truth, before the real ones -
and a real rcc-executive answers too. The supervisor acts on the real answers only and counts
every forgery on its channel (inbox.py); the executive answers no junk and replays at no age."""

from __future__ import annotations

import sys
import time
from pathlib import Path

import lcm
import pytest

import rcc
from rcc_supervisor import _channels as channels
from rcc_supervisor import auth
from rcc_supervisor.executive_link import ExecutiveLink, with_receive_buffer
from rcc_supervisor.mission.team_client import TeamClient
from rcc_supervisor.mission.truth import TruthMonitor

Cmd = rcc.command_t
Result = rcc.motion_result_t

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "tools"))
from lcm_attack import FORGED_UTIME, WRONG_KEY, Attacker  # noqa: E402

pytestmark = pytest.mark.integration

VALUES = {"alignment": {"observe_repeats": 2}, "mission": {"leader_delay_s": 0.5},
          "control": {"drive": {"base_speed_cmps": 2.4}, "crab": {"base_speed_cmps": 1.5}}}


def now_utime() -> int:
    return time.time_ns() // 1000


def test_forged_answers_sent_before_the_real_ones_decide_nothing(executives, lcm_url):
    # The team 3 m from the beam's start, facing the structure: its near wall ~2.3 m ahead.
    executives.start(lcm_url, ["world.start_x_m=3.0"])
    with ExecutiveLink(lcm_url, heartbeat_period_s=0.1) as link:
        link.wait_for_executive(10.0)
        link.start_heartbeat()
        attacker = Attacker(lcm_url)
        deadline = time.monotonic() + 5.0
        while len(attacker.captured_beats) < 3 and time.monotonic() < deadline:
            link.spin(0.1)  # the attacker has real heartbeats to replay
        truth = TruthMonitor(link.lc, link.inbox)
        client = TeamClient.from_settings(link, VALUES)
        try:
            roles = client.execute(Cmd.KIND_SET_ROLES, "set roles", leader="srr")
            views, raw = client.observe("structure")
            link.spin(0.3)
        finally:
            attack = attacker.close()
            client.close()
        link.stop_heartbeat()
    assert roles.reason != "forged" and roles.status == Result.STATUS_DONE
    for rover in ("srr", "srr2k"):
        assert views[rover].sees, views[rover]
        assert 2.0 < raw[rover].range_x_m < 2.7, raw[rover].range_x_m  # the real structure, not 0.123
    assert link.last_executive_utime < FORGED_UTIME, "a forged heartbeat's clock was taken"
    assert link.counters.unmatched_acks == 0, "a forged command under the session was accepted"
    latest = truth.latest  # None when the executive published none (no motion ran)
    assert latest is None or "beam9/free" not in latest.body_names, "forged truth was taken"
    dropped = link.inbox.summary()
    # Each forgery counted on its channel: two (no mac, wrong key) per command the attacker saw.
    answered = len(attacker.kinds)
    observes = attacker.kinds.count(Cmd.KIND_OBSERVE)
    assert answered >= 2 and observes >= 1 and attack["forged_commands"] == 2 * answered, attack
    for channel in (channels.RCC_OBSERVATION_SRR, channels.RCC_OBSERVATION_SRR2K):
        assert dropped[channel] == {"forged": 2 * observes}, dropped
    for channel in (channels.RCC_COMMAND_ACK, channels.RCC_MOTION_RESULT, channels.SIM_TRUTH):
        assert dropped[channel] == {"forged": 2 * answered}, dropped
    assert dropped[channels.RCC_HEARTBEAT_EXECUTIVE]["forged"] == 2 * answered
    replayed = attack["forged_answers"]["replayed " + channels.RCC_HEARTBEAT_EXECUTIVE]
    assert replayed == 3 * answered and dropped[channels.RCC_HEARTBEAT_EXECUTIVE]["replayed"] >= replayed
    assert link.counters.forged_acks == 2 * answered and link.counters.forged_results == 2 * answered


def test_a_resend_outside_the_replay_window_is_refused_and_republishes_nothing(executives, lcm_url):
    executives.start(lcm_url, ["executive.auth_window_s=0.5"])
    with ExecutiveLink(lcm_url, heartbeat_period_s=0.1) as link:
        link.start_heartbeat()
        exchange = link.request(Cmd.KIND_SET_ROLES, leader="srr")
        assert link.wait_result(exchange, 5.0).status == Result.STATUS_DONE
        listener = lcm.LCM(lcm_url)
        acks, results = [], []
        listener.subscribe(channels.RCC_COMMAND_ACK, lambda _c, d: acks.append(rcc.command_ack_t.decode(d)))
        listener.subscribe(channels.RCC_MOTION_RESULT, lambda _c, d: results.append(d))
        # The owner's last command, captured as sent and replayed 0.7 s after it was signed.
        replay = auth.sign(exchange.command, link.key, wall_utime=now_utime() - 700_000)
        link.publish_raw(channels.RCC_COMMAND, replay)
        for _ in range(15):
            listener.handle_timeout(20)
        (expired,) = acks
        assert expired.reason_code == rcc.command_ack_t.REASON_EXPIRED and expired.session_id == 0
        assert results == [], "a stale re-send made the executive publish its result again"
        # Fresh, the same re-send is answered from the last exchange (never executed again).
        acks.clear()
        link.resend(exchange)
        for _ in range(15):
            listener.handle_timeout(20)
        assert [a.seq for a in acks] == [exchange.command.seq] and len(results) == 1
        link.stop_heartbeat()


def test_forged_commands_beyond_the_rate_limit_are_counted_not_answered(executives, lcm_url):
    executives.start(lcm_url, ["executive.unauthenticated_ack_rate_hz=5"])
    # The listener's socket also receives its own 200 commands (multicast loopback): a receive
    # buffer large enough that the acks behind them are not dropped by its kernel.
    listener = lcm.LCM(with_receive_buffer(lcm_url))
    acks, statuses = [], []
    listener.subscribe(channels.RCC_COMMAND_ACK, lambda _c, d: acks.append(rcc.command_ack_t.decode(d)))
    listener.subscribe(channels.RCC_LOOP_STATUS, lambda _c, d: statuses.append(rcc.loop_status_t.decode(d)))
    while not statuses:  # the listener receives (a loop status every 0.25 s)
        listener.handle_timeout(50)
    command = Cmd()
    command.session_id, command.seq, command.kind = 99, 1, Cmd.KIND_PING
    for _ in range(200):  # within ~10 ms: the bucket (5 acks, one second's worth) empties at once
        listener.publish(channels.RCC_COMMAND, auth.sign(command, WRONG_KEY, wall_utime=now_utime()))
    deadline = time.monotonic() + 2.0
    while time.monotonic() < deadline:
        listener.handle_timeout(20)
    answered = [a for a in acks if a.reason_code == rcc.command_ack_t.REASON_UNAUTHENTICATED]
    assert 5 <= len(answered) <= 5 + 2 * 5 + 1, len(answered)  # the burst, then at most 5/s refill
    assert "mac is wrong" in answered[0].reason
    last = statuses[-1]
    assert last.auth_rejected == 200
    assert last.unauthenticated_unanswered == 200 - len(answered)
