"""`rcc spy`: a live terminal view of every LCM channel (rate, count, last message decoded,
enumerations by name), for machines without a display. `--duration-s` stops after that long (for
scripts). It listens with a large kernel receive buffer (executive_link.with_receive_buffer): the
camera images of an observation arrive as one burst of fragments, which the default buffer drops,
and with them the observation and the result that come right after."""

from __future__ import annotations

import collections
import sys
import time

import lcm

from ..executive_link import with_receive_buffer
from ..lcm_decode import decode, describe


class ChannelStats:
    def __init__(self):
        self.count = 0
        self.undecodable = 0
        self.arrivals = collections.deque(maxlen=2000)
        self.last = None

    def rate_hz(self, now: float, window_s: float = 2.0) -> float:
        recent = [t for t in self.arrivals if now - t <= window_s]
        return len(recent) / window_s


def render(stats: dict[str, ChannelStats], width: int = 150) -> str:
    now = time.monotonic()
    lines = [f"{'channel':<26} {'rate Hz':>8} {'count':>8}  last message", "-" * min(width, 150)]
    for channel in sorted(stats):
        s = stats[channel]
        last = describe(s.last, width - 46) if s.last is not None else "(not an RCC message)"
        lines.append(f"{channel:<26} {s.rate_hz(now):8.1f} {s.count:8d}  {last}")
    if not stats:
        lines.append("(no messages yet)")
    return "\n".join(lines)


def main(args) -> int:
    lc = lcm.LCM(with_receive_buffer(args.lcm_url))
    stats: dict[str, ChannelStats] = collections.defaultdict(ChannelStats)

    def handle(channel, data):
        s = stats[channel]
        s.count += 1
        s.arrivals.append(time.monotonic())
        message = decode(channel, data)
        if message is None:
            s.undecodable += 1
        else:
            s.last = message

    subscription = lc.subscribe(".*", handle)
    subscription.set_queue_capacity(10000)
    tty = sys.stdout.isatty()
    end = time.monotonic() + args.duration_s if args.duration_s else None
    next_draw = time.monotonic()
    try:
        while end is None or time.monotonic() < end:
            lc.handle_timeout(50)
            if tty and time.monotonic() >= next_draw:
                next_draw += args.period_s
                screen = render(stats)
                sys.stdout.write("\x1b[H\x1b[2J")
                sys.stdout.write(f"rcc spy on {args.lcm_url}\n{screen}\n")
                sys.stdout.flush()
    except KeyboardInterrupt:
        pass
    finally:
        lc.unsubscribe(subscription)
    if not tty:
        print(render(stats))
    return 0
