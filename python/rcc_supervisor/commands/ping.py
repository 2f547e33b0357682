"""`rcc ping`: find the executive over LCM, print its version and the command round trip."""

from __future__ import annotations

import statistics
import sys

import rcc

from ..executive_link import ExecutiveLink, LcmUnavailable, NoExecutive

ANSWER_TIMEOUT_S = 2.0   # s for one ping's acknowledgement, re-sent every 0.5 s (--timeout-s: finding the executive)


def main(args) -> int:
    try:
        link = ExecutiveLink(args.lcm_url)
        link.self_test()
    except LcmUnavailable as error:
        print(f"rcc ping: {error}", file=sys.stderr)
        return 3
    with link:
        round_trips = []
        version = None
        try:
            # An executive that is still starting hears nothing yet: wait for its first heartbeat,
            # and re-send a ping whose answer UDP lost.
            link.wait_for_executive(args.timeout_s)
            for _ in range(max(1, args.count)):
                exchange = link.request(rcc.command_t.KIND_PING, timeout_s=ANSWER_TIMEOUT_S, resend_after_s=0.5)
                version = exchange.ack.executive_version
                round_trips.append(exchange.round_trip_s)
        except NoExecutive as error:
            print(f"rcc ping: no rcc-executive answered ({error}); is it running, on this --lcm-url?",
                  file=sys.stderr)
            return 1
        median_ms = statistics.median(round_trips) * 1e3
        print(f"rcc-executive {version} on {args.lcm_url}: command round trip "
              f"{median_ms:.3f} ms (median of {len(round_trips)}, max {max(round_trips) * 1e3:.3f} ms)")
    return 0
