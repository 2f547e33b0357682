"""What an ExecutiveLink keeps of its exchanges with the executive: one `Exchange` per command
(the command, its encoding, re-sends, its ack and result), and `LinkCounters`, the link's
tallies; the forgeries and junk among them are read from the link's inbox (inbox.py), which
holds the receive gate's counts too (gated_lcm.py)."""

from __future__ import annotations

from dataclasses import dataclass, field

import rcc

from . import _channels as channels
from .inbox import Inbox


@dataclass
class Exchange:
    """One command and what came back for it."""

    command: rcc.command_t
    sent_monotonic_s: float
    encoded: bytes = b""
    resends: int = 0            # times the same bytes were published again (a lost ack or result)
    ack: rcc.command_ack_t | None = None
    ack_monotonic_s: float | None = None
    result: rcc.motion_result_t | None = None

    @property
    def round_trip_s(self) -> float | None:
        if self.ack_monotonic_s is None:
            return None
        return self.ack_monotonic_s - self.sent_monotonic_s


@dataclass
class LinkCounters:
    unmatched_acks: int = 0
    duplicate_acks: int = 0
    duplicate_results: int = 0
    resends: int = 0
    executive_heartbeats: int = 0
    errors: list[str] = field(default_factory=list)  # authentic messages that did not decode
    inbox: Inbox | None = field(default=None, repr=False, compare=False)

    # What the gate and the inbox dropped on the link's own channels (inbox.py).
    @property
    def forged_acks(self) -> int:
        """Acks whose mac is not the executive's key's (or the long-term key's for a session's)."""
        return self.inbox.count_of(channels.RCC_COMMAND_ACK, "forged", "long_term_key")

    @property
    def forged_results(self) -> int:
        return self.inbox.count_of(channels.RCC_MOTION_RESULT, "forged", "long_term_key")

    @property
    def forged_heartbeats(self) -> int:
        """Executive heartbeats forged, or replayed (not newer than the last)."""
        return self.inbox.count_of(channels.RCC_HEARTBEAT_EXECUTIVE, "forged", "long_term_key", "replayed")

    @property
    def decode_errors(self) -> int:
        """Acks, results and heartbeats that were not their type or did not decode."""
        return sum(self.inbox.count_of(channel, "malformed") for channel in
                   (channels.RCC_COMMAND_ACK, channels.RCC_MOTION_RESULT, channels.RCC_HEARTBEAT_EXECUTIVE))
