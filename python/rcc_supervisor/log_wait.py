"""Waiting until lcm-logger has written a run's motion results (`rcc run`, before it stops the
logger), and knowing when waiting longer would not bring a missing one.

Contract:
  - wait_until_logged(log_path, session_id, seqs, mark, timeout_s) returns a LogWait: the seqs of
    `seqs` whose motion result (of `session_id`) the log still lacks, and whether a mark reached
    the log.
  - It reads the log every 0.2 s, each pass on from the end of the last whole event (a flood's log
    holds millions of events: each is read once). Junk on the results' channel is passed over; a
    partly written last event ends the pass, and the next pass reads it whole.
  - With a mark (LogMark), every pass first publishes one, and the wait ends at the first pass that
    finds a mark in the log. lcm-logger writes what its one socket receives, in order, and every
    result the supervisor holds was on the group before the first mark was published: a result
    the log lacks once a mark is in was lost on the way to the logger (a flood can fill its
    receive buffer), and waiting on would not bring it. Without a mark, or while none reaches the
    log, it waits up to timeout_s.
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from pathlib import Path

import lcm

import rcc

from . import __version__, auth
from . import _channels as channels

PASS_PERIOD_S = 0.2  # s between reads of the log (lcm-logger flushes every 0.1 s)
SUPERVISOR = "rcc-supervisor"


@dataclass(frozen=True)
class LogWait:
    missing: set[int]     # seqs whose result the log lacks
    mark_logged: bool     # a mark reached the log: the missing ones were lost, not late


class LogMark:
    """Heartbeats of the supervisor's session published after its mission, as marks in the run's
    log: on a publish-only LCM of the run's URL (no subscription, so no receive socket), each with
    a count above every heartbeat the session sent before, signed with its key. A mark is known by
    its sender, session, count and (with a key) its mac, so no junk or forgery passes for one."""

    def __init__(self, lcm_url: str, session_id: int, key: bytes | None, utime: int, first_count: int):
        self._lcm = lcm.LCM(lcm_url)
        self.session_id = session_id
        self.key = key
        self.utime = utime
        self.first_count = first_count
        self._next_count = first_count

    @classmethod
    def after(cls, link) -> LogMark:
        """Marks that follow everything `link` (an ExecutiveLink, open or closed) sent and received."""
        return cls(link.lcm_url, link.session_id, link.key, link.last_executive_utime, link.heartbeat_count + 1)

    def publish(self) -> None:
        beat = rcc.heartbeat_t()
        beat.utime = self.utime
        beat.wall_utime = time.time_ns() // 1000
        beat.sender = SUPERVISOR
        beat.version = __version__
        beat.session_id = self.session_id
        beat.count = self._next_count
        self._next_count += 1
        self._lcm.publish(channels.RCC_HEARTBEAT_SUPERVISOR, auth.sign(beat, self.key))

    def is_mark(self, data: bytes) -> bool:
        try:
            beat = rcc.heartbeat_t.decode(data)
        except ValueError:
            return False
        return (beat.sender == SUPERVISOR and beat.session_id == self.session_id
                and beat.count >= self.first_count and (self.key is None or auth.verify(data, self.key)))


def wait_until_logged(log_path: Path, session_id: int, seqs: set[int], mark: LogMark | None = None,
                      timeout_s: float = 10.0) -> LogWait:
    missing = set(seqs)
    read_to = 0  # bytes: the end of the last whole event read
    marked = False
    deadline = time.monotonic() + timeout_s
    while missing and not marked and time.monotonic() < deadline:
        if mark is not None:
            mark.publish()
        time.sleep(PASS_PERIOD_S)
        try:
            log = lcm.EventLog(str(log_path), "r")
        except OSError:
            continue  # not yet written
        try:
            log.seek(read_to)
            for event in log:
                read_to = log.tell()
                if event.channel == channels.RCC_MOTION_RESULT:
                    missing.discard(_result_seq(event.data, session_id))
                elif event.channel == channels.RCC_HEARTBEAT_SUPERVISOR and mark is not None:
                    marked = marked or mark.is_mark(event.data)
        except (OSError, ValueError):
            pass  # a partly written last event: read again from read_to
        finally:
            log.close()
    return LogWait(missing, marked)


def _result_seq(data: bytes, session_id: int) -> int | None:
    """The seq of a motion result of the session, None for junk or another session's."""
    try:
        result = rcc.motion_result_t.decode(data)
    except ValueError:
        return None
    return result.seq if result.session_id == session_id else None
