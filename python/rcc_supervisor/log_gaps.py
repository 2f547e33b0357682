"""Log completeness: which messages an lcm-logger log lacks, per channel, from the messages' own
counters (lcm-logger is a UDP receiver and can miss messages of a --fast burst).

Counters used:
  heartbeat_t        count: +1 per heartbeat of that sender
  rover_status_t     tick: +1 per action tick
  wrench_t           first_sample_index: continues from the previous message's last sample
  command_ack_t      seq: one per command_t of the same session seen in the log
Channels without a counter are not judged; SIM_TRUTH's `step` is not a counter of messages (the
executive settles the world without publishing truth, e.g. when it captures the references). A counter that goes backwards means a new process
(or world), not a loss. `find_gaps(events)` takes (channel, decoded message) pairs and returns a
ChannelGaps per judged channel; `Gap.start_utime`/`end_utime` bracket each hole in simulated time.
"""

from __future__ import annotations

import collections
from dataclasses import dataclass, field

import rcc


@dataclass
class Gap:
    missing: int          # messages (wrench: F/T samples) that should have been there
    start_utime: int      # simulated time of the last message before the hole
    end_utime: int        # ... and of the first one after it


@dataclass
class ChannelGaps:
    channel: str
    counter: str
    received: int = 0
    gaps: list[Gap] = field(default_factory=list)

    @property
    def missing(self) -> int:
        return sum(g.missing for g in self.gaps)

    @property
    def longest_s(self) -> float:
        return max(((g.end_utime - g.start_utime) * 1e-6 for g in self.gaps), default=0.0)


def _counter(message):
    """(counter name, value, messages' worth of units this message covers) or None."""
    if isinstance(message, rcc.heartbeat_t):
        return "count", message.count, 1
    if isinstance(message, rcc.rover_status_t):
        return "tick", message.tick, 1
    if isinstance(message, rcc.wrench_t):
        return "F/T sample index", message.first_sample_index, message.n_samples
    return None


def find_gaps(events) -> dict[str, ChannelGaps]:
    """events: iterable of (channel, decoded message or None)."""
    series: dict[str, list] = collections.defaultdict(list)
    names: dict[str, str] = {}
    commands: dict[int, set[int]] = collections.defaultdict(set)
    acks: dict[int, list] = collections.defaultdict(list)
    for channel, message in events:
        if message is None:
            continue
        if isinstance(message, rcc.command_t):
            commands[message.session_id].add(message.seq)
            continue
        if isinstance(message, rcc.command_ack_t):
            acks[message.session_id].append(message)
            continue
        found = _counter(message)
        if found is not None:
            names[channel] = found[0]
            series[channel].append((found[1], found[2], message.utime))
    report: dict[str, ChannelGaps] = {}
    for channel, values in series.items():
        gaps = ChannelGaps(channel, names[channel], received=len(values))
        for (value, span, utime), (next_value, _span, next_utime) in zip(values, values[1:]):
            if next_value > value + span:
                gaps.gaps.append(Gap(next_value - value - span, utime, next_utime))
        report[channel] = gaps
    if commands or acks:
        ack_gaps = ChannelGaps("RCC_COMMAND_ACK", "seq of the logged RCC_COMMAND")
        for session, seqs in commands.items():
            answered = {a.seq for a in acks.get(session, [])}
            ack_gaps.received += len(answered & seqs)
            for _seq in sorted(seqs - answered):
                ack_gaps.gaps.append(Gap(1, 0, 0))
        report["RCC_COMMAND_ACK"] = ack_gaps
    return report


def gap_lines(report: dict[str, ChannelGaps]) -> list[str]:
    """Human-readable lines for the channels that have gaps (empty when the log is complete)."""
    lines = []
    for channel in sorted(report):
        g = report[channel]
        if g.gaps:
            lines.append(f"{channel}: {g.missing} missing in {len(g.gaps)} gap(s) by {g.counter}"
                         + (f", longest {g.longest_s:.2f} s simulated" if g.longest_s > 0 else ""))
    return lines


def break_indices(times_utime: list[int], report: ChannelGaps | None) -> list[int]:
    """Indices i of a series sampled at `times_utime` after which a gap of `report` falls, so that
    a plot can break its line there (insert NaN after sample i)."""
    if report is None or not report.gaps:
        return []
    import bisect

    out = []
    for gap in report.gaps:
        i = bisect.bisect_right(times_utime, gap.start_utime) - 1
        if 0 <= i < len(times_utime) - 1:
            out.append(i)
    return sorted(set(out))
