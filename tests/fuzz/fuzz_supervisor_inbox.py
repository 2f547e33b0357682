"""Fuzzing of the supervisor's decoders and verifiers over raw bytes, on every channel it
subscribes to (every channel of lcm_types/channels.txt): the bytes go through the real handlers
(ExecutiveLink's acks, results and heartbeats, TeamClient's observations, TruthMonitor,
StatusRecorder, the construction's WristWatch, the Team's Recorder, the inbox for every
executive type, rcc spy's decoder) on an in-process LCM (memq://), with the link's session key
set (session_key.py), as after a handshake. No input may raise out of a handler (lcm-python
passes a handler's exception out of handle_timeout: a crash).

The first byte chooses the channel; bit 0 of the second puts the channel's type fingerprint in
front (so the decoder runs), bit 1 signs the bytes with the long-term key, bit 2 with the
session key (so the mac passes where that key is the channel's, and the decoders see every shape
of authentic junk).

    nice -n 19 make fuzz-supervisor FUZZ_RUNS=1000000   # atheris, offline (the Makefile)
    one_input(bytes) is also what tests/python/test_inbox_fuzz.py drives, seeded, in the suite.
"""

from __future__ import annotations

import sys
from pathlib import Path

import lcm

import rcc
from rcc_supervisor import _channels as channels
from rcc_supervisor import auth, lcm_decode
from rcc_supervisor.api.records import Recorder
from rcc_supervisor.construction.formation_relief import WristWatch
from rcc_supervisor.executive_link import ExecutiveLink
from rcc_supervisor.mission.team_client import TeamClient
from rcc_supervisor.mission.truth import TruthMonitor
from rcc_supervisor.status_recorder import StatusRecorder

KEY = bytes(range(7, 39))
SESSION_KEY = bytes(range(100, 132))
CHANNELS = sorted(channels.TYPES)
VALUES = {"alignment": {"observe_repeats": 2}, "mission": {"leader_delay_s": 0.5},
          "control": {"drive": {"base_speed_cmps": 2.4}, "crab": {"base_speed_cmps": 1.5}}}


class Harness:
    def __init__(self):
        self.link = ExecutiveLink("memq://", key=KEY)
        self.link.use_session_key(SESSION_KEY)
        self.client = TeamClient.from_settings(self.link, VALUES)
        self.truth = TruthMonitor(self.link.lc, self.link.inbox)
        self.status = StatusRecorder(self.link.lc, self.link.inbox)
        self.wrists = WristWatch(self.link)
        self.records = Recorder(self.link.lc, self.link.inbox)
        self.sender = self.link.lc  # memq: one process, one LCM
        self.inputs = 0
        self.signed: dict[str, int] = {}  # inputs the harness signed, per channel

    def one_input(self, data: bytes) -> None:
        self.inputs += 1
        if len(data) < 2:
            return
        channel = CHANNELS[data[0] % len(CHANNELS)]
        message_type = getattr(rcc, channels.TYPES[channel])
        body = data[2:]
        if data[1] & 1:
            body = message_type._get_packed_fingerprint() + body
        if data[1] & 6:
            body = body + auth.mac_of(SESSION_KEY if data[1] & 4 else KEY, body)
            self.signed[channel] = self.signed.get(channel, 0) + 1
        self.sender.publish(channel, body)
        self.link.lc.handle_timeout(0)
        self.link.inbox.open(channel, message_type, body)
        lcm_decode.decode(channel, body)
        if self.inputs % 1000 == 0:  # what the handlers keep stays bounded
            self.take_status()

    def take_status(self) -> int:
        """Status ticks recorded since the last call (the Team's records decoded and dropped)."""
        self.records.clear()
        return sum(len(series.time_s) for series in self.status.take().values())


def seed(directory: Path) -> int:
    """Writes every channel's genuine encoding (its type's defaults) into an empty corpus
    directory, as inputs: plain, with the fingerprint, and signed with either key."""
    if any(directory.iterdir()):
        return 0
    for index, channel in enumerate(CHANNELS):
        message = getattr(rcc, channels.TYPES[channel])()
        if hasattr(message, "mac"):
            message.mac = auth.ZERO_MAC
        body = message.encode()[8:]
        body = body[:-auth.MAC_BYTES] if hasattr(message, "mac") else body
        for flags in (0, 1, 3, 5):
            (directory / f"seed-{channel}-{flags}").write_bytes(bytes([index, flags]) + body)
    return 4 * len(CHANNELS)


def main() -> None:
    import atheris

    for argument in sys.argv[1:]:
        if not argument.startswith("-") and Path(argument).is_dir():
            seed(Path(argument))
    atheris.instrument_all()  # coverage of every Python function loaded (the supervisor, rcc types)
    harness = Harness()
    atheris.Setup(sys.argv, harness.one_input)
    atheris.Fuzz()


if __name__ == "__main__":
    main()
