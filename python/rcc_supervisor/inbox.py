"""What the executive sends, checked before the supervisor acts on it or reports from it.

Contract (lcm_types/*.lcm: every message the executive publishes ends with `byte mac[32]`, the
HMAC-SHA256 of the encoding before it with the shared key, cpp/executive/src/signed_publish.h):
  - `Inbox.check(channel, type, data)` is True for an authentic message of the type;
    `Inbox.open(channel, type, data)` returns the decoded message, or None after counting why on
    that channel: "malformed" (not the type's fingerprint, too short, or it does not decode),
    "forged" (the mac is not the key's), "long_term_key" (an answer signed with the long-term key
    once the session has its own key: session_key.py). The checks run cheapest first - length and the 8-byte
    fingerprint, then the mac, then the decode - so that junk costs a comparison, not a decode.
    Without a key (insecure) the mac is not checked.
  - Keys: answers to this session's commands (SESSION_CHANNELS: acks, results, observations,
    images) are checked with `session_key` once it is set, with the long-term `key` before; the
    executive's telemetry (heartbeats, truth, rover status, wrench, safety events, loop status,
    config) and its answers to no session (acks and results of session 0 - anonymous rejections,
    an open stop's result: the session id, bytes 16-23 after the fingerprint and utime, all zero)
    always with the long-term key.
  - `Inbox.fresh(channel, wall_utime)`: for messages that answer no command (heartbeats, truth,
    rover status, wrench, loop status), a message is taken only when its wall_utime is above the
    newest one taken on that channel; an older or repeated one is a replay ("replayed").
    Answers (acks, results, observations, images) are bound instead to the (session, seq) of a
    command this session sent (the caller's check, counted as "unbound" when it fails).
  - The link's receive gate (gated_lcm.py, `gate`) runs the same length, fingerprint and mac
    checks in C++ before a message reaches Python, with the rule `gate_rule(channel)` gives; what
    it drops never reaches `check` and is counted there. `dropped` maps channel -> reason ->
    count, this inbox's and the gate's together; `total()` sums them. Nothing here raises.
"""

from __future__ import annotations

from collections import defaultdict

import rcc

from . import _channels as channels
from . import auth

SIGNED_TAIL_BYTES = 8 + auth.MAC_BYTES  # wall_utime and mac: the last two fields
ANONYMOUS_SESSION = bytes(8)
ANONYMOUS_CHANNELS = frozenset({channels.RCC_COMMAND_ACK, channels.RCC_MOTION_RESULT})
SESSION_CHANNELS = frozenset({channels.RCC_COMMAND_ACK, channels.RCC_MOTION_RESULT,
                              channels.RCC_OBSERVATION_SRR, channels.RCC_OBSERVATION_SRR2K,
                              channels.RCC_IMAGE_SRR, channels.RCC_IMAGE_SRR2K})
SUPERVISOR_CHANNELS = frozenset({channels.RCC_COMMAND, channels.RCC_HEARTBEAT_SUPERVISOR,
                                 channels.RCC_SUPERVISOR_STATE})  # what the supervisor publishes


def gate_rule(channel: str) -> tuple[bytes | None, bool, bool]:
    """The receive gate's rule for a channel: the 8-byte fingerprint of the type the executive
    publishes on it (None for a channel it does not publish: passed unchecked), whether it carries
    this session's answers (SESSION_CHANNELS) and whether answers to no session too."""
    name = channels.TYPES.get(channel)
    if name is None or channel in SUPERVISOR_CHANNELS:
        return None, False, False
    fingerprint = getattr(rcc, name)._get_packed_fingerprint()
    return fingerprint, channel in SESSION_CHANNELS, channel in ANONYMOUS_CHANNELS


def wall_utime_of(data: bytes) -> int:
    """A signed message's wall_utime (big-endian int64 just before the mac)."""
    return int.from_bytes(data[-SIGNED_TAIL_BYTES:-auth.MAC_BYTES], "big", signed=True)


def anonymous(channel: str, data: bytes) -> bool:
    """An ack or result of session 0 (the long-term key's)."""
    return channel in ANONYMOUS_CHANNELS and data[16:24] == ANONYMOUS_SESSION


class Inbox:
    def __init__(self, key: bytes | None):
        self.key = key
        self.session_key: bytes | None = None  # set by the handshake (session_key.open_session)
        self.gate = None  # the link's GatedLcm, whose drops() join this inbox's counts
        self._counted: dict[str, dict[str, int]] = defaultdict(lambda: defaultdict(int))
        self._newest_wall_utime: dict[str, int] = {}
        self.last_reason = ""  # why the last message was dropped

    def count(self, channel: str, reason: str) -> None:
        self._counted[channel][reason] += 1
        self.last_reason = reason

    @property
    def dropped(self) -> dict[str, dict[str, int]]:
        """Channel -> reason -> count: this inbox's and the gate's."""
        merged: dict[str, dict[str, int]] = defaultdict(dict)
        for source in (self._counted, self.gate.drops() if self.gate is not None else {}):
            for channel, reasons in source.items():
                for reason, n in reasons.items():
                    merged[channel][reason] = merged[channel].get(reason, 0) + n
        return merged

    def check(self, channel: str, message_type, data: bytes, fresh: bool = False) -> bool:
        """True when the bytes are an authentic message of the type (and, with `fresh`, newer than
        the newest taken on the channel); else counted. Decodes nothing: with `fresh` wall_utime
        is read from its place, the 8 bytes before the mac (the types whose last fields are
        wall_utime and mac: observations, images, rover status, wrench, safety events, truth)."""
        if len(data) <= SIGNED_TAIL_BYTES or data[:8] != message_type._get_packed_fingerprint():
            self.count(channel, "malformed")
            return False
        if self.key is not None and not self.authentic(channel, data):
            return False
        return not fresh or self.fresh(channel, wall_utime_of(data))

    def authentic(self, channel: str, data: bytes) -> bool:
        """The mac is the channel's key's (see the contract); else counted."""
        if self.session_key is None or channel not in SESSION_CHANNELS or anonymous(channel, data):
            if auth.verify(data, self.key):
                return True
            self.count(channel, "forged")
            return False
        if auth.verify(data, self.session_key):
            return True
        self.count(channel, "long_term_key" if auth.verify(data, self.key) else "forged")
        return False

    def open(self, channel: str, message_type, data: bytes, fresh: bool = False):
        """The authentic message (with `fresh`, newer than the newest taken), or None (counted)."""
        if not self.check(channel, message_type, data):
            return None
        try:
            message = message_type.decode(data)
        except Exception:  # authentic but undecodable: never from a correct executive
            self.count(channel, "malformed")
            return None
        if fresh and not self.fresh(channel, message.wall_utime):
            return None
        return message

    def fresh(self, channel: str, wall_utime: int) -> bool:
        """True (and remembered) when wall_utime is above the newest taken on the channel."""
        newest = self._newest_wall_utime.get(channel)
        if newest is not None and wall_utime <= newest:
            self.count(channel, "replayed")
            return False
        self._newest_wall_utime[channel] = wall_utime
        return True

    def total(self, reason: str | None = None) -> int:
        return sum(n for reasons in self.dropped.values() for r, n in reasons.items()
                   if reason is None or r == reason)

    def count_of(self, channel: str, *reasons: str) -> int:
        """What was dropped on a channel for any of the reasons."""
        counts = self.dropped.get(channel, {})
        return sum(counts.get(reason, 0) for reason in reasons)

    def summary(self) -> dict[str, dict[str, int]]:
        """Channel -> reason -> count, for a run's summary.json."""
        return {channel: dict(reasons) for channel, reasons in sorted(self.dropped.items())}
