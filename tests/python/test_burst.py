"""A command burst over LCM: every command is acked exactly once or counted as lost (the
executive's seq gaps on RCC_LOOP_STATUS, or an ack the supervisor never got), and the supervisor's
re-send closes every gap (executive_node.h, seq_gaps.h, ExecutiveLink.wait_ack)."""

from __future__ import annotations

import time

import lcm
import pytest

import rcc
from rcc_supervisor.executive_link import ExecutiveLink

Cmd = rcc.command_t

pytestmark = pytest.mark.integration

BURST = 10_000


def loop_status(url: str) -> rcc.loop_status_t:
    observer = lcm.LCM(url)
    got = []
    observer.subscribe("RCC_LOOP_STATUS", lambda _c, d: got.append(rcc.loop_status_t.decode(d)))
    deadline = time.monotonic() + 5.0
    while not got and time.monotonic() < deadline:
        observer.handle_timeout(100)
    assert got, "no RCC_LOOP_STATUS"
    return got[0]


@pytest.mark.parametrize("executive_buffer", ["8 MB", "16 KB"])
def test_burst_every_command_acked_once_or_counted_lost_and_the_retry_closes_the_gap(
        executives, lcm_url, executive_buffer):
    # With a 16 KB kernel receive buffer the executive must lose part of the burst: the loss is
    # then counted (seq gaps, receive overruns) and closed by the re-sends. Without the channel
    # filter: with it the kernel counts its filter's drops with a full buffer's (overruns -1).
    small = executive_buffer == "16 KB"
    executives.start(lcm_url + ("&recv_buf_size=16384" if small else ""),
                     overrides=["executive.channel_filter=false"])
    link = ExecutiveLink(lcm_url)
    try:
        check_burst(link, small)
    finally:
        link.close()


def check_burst(link, small: bool):
    exchanges = []
    started = time.monotonic()
    for _ in range(BURST):  # as fast as this process can sign and publish, reading nothing
        exchanges.append(link.send(link.make_command(Cmd.KIND_PING)))
    rate = BURST / (time.monotonic() - started)
    link.spin(1.0)
    acked = sum(e.ack is not None for e in exchanges)
    first = loop_status(link.lcm_url)
    print(f"burst of {BURST} at {rate:.0f}/s: {acked} acked; executive: seq gaps {first.seq_gaps} "
          f"(open {first.seq_gaps_open}), receive overruns {first.receive_overruns}")
    assert link.counters.duplicate_acks == 0 and link.counters.unmatched_acks == 0
    # What the executive never received is counted there; the rest of the unacked lost their ack.
    assert first.seq_gaps_open <= BURST - acked
    assert first.seq_gaps_open == first.seq_gaps - first.seq_gaps_recovered
    assert first.receive_overruns >= 0, "without the channel filter the overruns are known"
    # The supervisor's retry, a few at a time (16 KB holds about 16 commands); a time limit only.
    assert link.resend_unacked(30.0, window=4 if small else 16) == []
    assert all(e.ack is not None and e.ack.accepted for e in exchanges)
    assert link.counters.duplicate_acks == 0
    after = loop_status(link.lcm_url)
    print(f"after {link.counters.resends} re-sends: open gaps {after.seq_gaps_open}, "
          f"recovered {after.seq_gaps_recovered} of {after.seq_gaps}")
    assert after.seq_gaps_open == 0
    assert after.seq_gaps_recovered == after.seq_gaps
    if small:
        assert first.seq_gaps > 0 and first.receive_overruns > 0
