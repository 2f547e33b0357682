"""Per-session keys (session_key.py, cpp/executive/include/rcc/executive/session_keys.h): HKDF
against RFC 5869's test vector 1; on the supervisor's side, an answer signed with the long-term
key once the session has its own key is refused and counted; against a real rcc-executive over
LCM, the handshake, a session's messages taken only with its key, and a command captured in one
session refused in the next."""

from __future__ import annotations

import os
import time

import lcm
import pytest

import rcc
from rcc_supervisor import _channels as channels
from rcc_supervisor import auth, session_key
from rcc_supervisor.executive_link import ExecutiveLink
from rcc_supervisor.inbox import Inbox

Cmd = rcc.command_t
Ack = rcc.command_ack_t
LONG_TERM = bytes(range(1, 33))


def now_utime() -> int:
    return time.time_ns() // 1000


def test_hkdf_matches_rfc_5869_test_vector_1():
    okm = session_key.hkdf_sha256(bytes.fromhex("000102030405060708090a0b0c"), bytes([0x0B] * 22),
                                  bytes.fromhex("f0f1f2f3f4f5f6f7f8f9"), 42)
    assert okm.hex() == ("3cb25f25faacd57a90434f64d0362f2a2d2d0a90cf1a5a4c5db02d56ecc4c5bf"
                         "34007208d5b887185865")
    with pytest.raises(ValueError, match="accepted: 1 to 8160"):
        session_key.hkdf_sha256(b"", b"k", b"", 0)


def test_the_session_key_depends_on_both_nonces_and_the_session():
    key = session_key.derive(LONG_TERM, 7, bytes([1] * 16), bytes([2] * 16))
    assert len(key) == 32 and key != LONG_TERM
    assert key == session_key.derive(LONG_TERM, 7, bytes([1] * 16), bytes([2] * 16))
    others = {session_key.derive(LONG_TERM, 7, bytes([3] * 16), bytes([2] * 16)),
              session_key.derive(LONG_TERM, 7, bytes([1] * 16), bytes([3] * 16)),
              session_key.derive(LONG_TERM, 8, bytes([1] * 16), bytes([2] * 16))}
    assert key not in others and len(others) == 3


def test_a_nonce_travels_as_two_big_endian_halves():
    nonce = bytes(range(0xF0, 0x100))
    high, low = session_key.halves(nonce)
    assert (high & (2**64 - 1), low & (2**64 - 1)) == (0xF0F1F2F3F4F5F6F7, 0xF8F9FAFBFCFDFEFF)
    assert session_key.from_halves(high, low) == nonce


def ack(seq: int) -> rcc.command_ack_t:
    message = Ack()
    message.session_id, message.seq, message.accepted = 7, seq, True
    return message


def test_after_the_handshake_an_answer_with_the_long_term_key_is_refused_and_counted():
    inbox = Inbox(LONG_TERM)
    channel = channels.RCC_COMMAND_ACK
    assert inbox.open(channel, Ack, auth.sign(ack(1), LONG_TERM, wall_utime=1)) is not None
    session = session_key.derive(LONG_TERM, 7, bytes([1] * 16), bytes([2] * 16))
    inbox.session_key = session
    assert inbox.open(channel, Ack, auth.sign(ack(2), LONG_TERM, wall_utime=2)) is None
    assert inbox.last_reason == "long_term_key"
    other = session_key.derive(LONG_TERM, 7, bytes([3] * 16), bytes([2] * 16))  # another session's
    assert inbox.open(channel, Ack, auth.sign(ack(3), other, wall_utime=3)) is None
    assert inbox.last_reason == "forged"
    assert inbox.open(channel, Ack, auth.sign(ack(4), session, wall_utime=4)).seq == 4
    anonymous = ack(0)
    anonymous.session_id = 0  # an anonymous rejection: the long-term key's, whatever the session
    assert inbox.open(channel, Ack, auth.sign(anonymous, LONG_TERM, wall_utime=5)) is not None
    assert inbox.open(channel, Ack, auth.sign(anonymous, session, wall_utime=6)) is None
    open_stop = rcc.motion_result_t()  # an open stop's result: session 0, the long-term key's
    assert inbox.open(channels.RCC_MOTION_RESULT, rcc.motion_result_t,
                      auth.sign(open_stop, LONG_TERM, wall_utime=7)) is not None
    # Telemetry stays the long-term key's (every listener of the executive reads it).
    beat = rcc.heartbeat_t()
    assert inbox.open(channels.RCC_HEARTBEAT_EXECUTIVE, rcc.heartbeat_t, auth.sign(beat, LONG_TERM))
    assert inbox.summary() == {channel: {"long_term_key": 1, "forged": 2}}


class AckListener:
    """Every ack on the LCM URL, decoded (the link drops the anonymous ones: session 0)."""

    def __init__(self, lcm_url: str):
        self.lc = lcm.LCM(lcm_url)
        self.acks: list[rcc.command_ack_t] = []
        self.lc.subscribe(channels.RCC_COMMAND_ACK, lambda _c, d: self.acks.append(Ack.decode(d)))

    def anonymous_after(self, link: ExecutiveLink, data: bytes, timeout_s: float = 3.0) -> Ack:
        """Publishes `data` on RCC_COMMAND and returns the anonymous ack it gets."""
        before = len(self.acks)
        link.publish_raw(channels.RCC_COMMAND, data)
        deadline = time.monotonic() + timeout_s
        while time.monotonic() < deadline:
            self.lc.handle_timeout(20)
            link.spin(0.0)
            anonymous = [a for a in self.acks[before:] if a.session_id == 0]
            if anonymous:
                return anonymous[0]
        raise AssertionError(f"no anonymous ack within {timeout_s} s: {self.acks[before:]}")


@pytest.mark.integration
def test_after_the_hello_a_session_is_served_with_its_key_only(executive, lcm_url):
    listener = AckListener(lcm_url)
    with ExecutiveLink(lcm_url, heartbeat_period_s=0.1) as link:
        link.wait_for_executive(10.0)  # the hello: both nonces, the key derived on both sides
        assert link.session_key is not None and link.key == link.session_key != link.long_term_key
        link.start_heartbeat()
        first = link.request(Cmd.KIND_SET_ROLES, leader="srr")  # the session key's
        assert first.ack.accepted and link.wait_result(first, 5.0).status == rcc.motion_result_t.STATUS_DONE
        command = link.make_command(Cmd.KIND_SET_ROLES, leader="srr2k")
        refused = listener.anonymous_after(link, auth.sign(command, link.long_term_key, wall_utime=now_utime()))
        assert refused.reason_code == Ack.REASON_UNAUTHENTICATED
        assert "signed with the long-term key" in refused.reason and str(link.session_id) in refused.reason
        other = session_key.derive(link.long_term_key, link.session_id, os.urandom(16), os.urandom(16))
        refused = listener.anonymous_after(link, auth.sign(command, other, wall_utime=now_utime()))
        assert f"not session {link.session_id}'s session key" in refused.reason
        exchange = link.request(Cmd.KIND_SET_ROLES, leader="srr2k")
        assert exchange.ack.accepted, (exchange.ack.reason_code, exchange.ack.reason)
        assert link.wait_result(exchange, 5.0).status == rcc.motion_result_t.STATUS_DONE
        # Both refusals counted (loop status, every 0.25 s): nothing else was refused.
        statuses = []
        listener.lc.subscribe(channels.RCC_LOOP_STATUS, lambda _c, d: statuses.append(rcc.loop_status_t.decode(d)))
        for _ in range(200):  # at most 10 s
            if len(statuses) >= 2:
                break
            listener.lc.handle_timeout(50)
        assert statuses and statuses[-1].auth_rejected == 2
        link.stop_heartbeat()
    assert link.counters.unmatched_acks == 0 and link.inbox.total() == 0, link.inbox.summary()


@pytest.mark.integration
def test_a_command_captured_in_one_session_is_refused_in_the_next(executives, lcm_url):
    # A replay window of 10 minutes: the key, not the window, must refuse the replay.
    overrides = ["executive.auth_window_s=600"]
    first = executives.start(lcm_url, overrides)
    with ExecutiveLink(lcm_url) as session_a:
        session_a.wait_for_executive(10.0)
        captured = session_a.request(Cmd.KIND_SET_ROLES, leader="srr2k")
        assert captured.ack.accepted
    assert first.stop() == 0
    executives.start(lcm_url, overrides)  # the next session's executive, the same long-term key
    listener = AckListener(lcm_url)
    with ExecutiveLink(lcm_url) as session_b:
        session_b.wait_for_executive(10.0)
        refused = listener.anonymous_after(session_b, captured.encoded)
        assert refused.reason_code == Ack.REASON_UNAUTHENTICATED
        assert f"session {session_a.session_id} has no session key here" in refused.reason
        assert not [a for a in listener.acks if a.session_id == session_a.session_id]
        # The same command under the long-term key (which an attacker does not hold) is taken:
        # what refused the capture was its session's key.
        resigned = auth.sign(captured.command, session_b.long_term_key, wall_utime=now_utime())
        session_b.publish_raw(channels.RCC_COMMAND, resigned)
        deadline = time.monotonic() + 3.0
        while time.monotonic() < deadline and not [a for a in listener.acks if a.session_id == session_a.session_id]:
            listener.lc.handle_timeout(20)
        (taken,) = [a for a in listener.acks if a.session_id == session_a.session_id]
        assert taken.accepted, taken.reason
