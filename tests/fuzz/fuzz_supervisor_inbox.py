"""Fuzzing of the supervisor's decoders and verifiers over raw bytes, on every channel it
subscribes to: the bytes go through the real handlers (ExecutiveLink's acks, results and
heartbeats, TeamClient's observations, TruthMonitor, StatusRecorder, the inbox for every
executive type, rcc spy's decoder) on an in-process LCM (memq://). No input may raise out of a
handler (lcm-python passes a handler's exception out of handle_timeout: a crash).

The first byte chooses the channel; bit 0 of the second puts the channel's type fingerprint in
front (so the decoder runs), bit 1 signs the bytes with the key (so the mac passes and the
decoder sees every shape of authentic junk).

    .venv/bin/python tests/fuzz/fuzz_supervisor_inbox.py -atheris_runs=1000000   # atheris (offline)
    one_input(bytes) is also what tests/python/test_inbox_fuzz.py drives, seeded, in the suite.
"""

from __future__ import annotations

import sys

import lcm

import rcc
from rcc_supervisor import _channels as channels
from rcc_supervisor import auth, lcm_decode
from rcc_supervisor.executive_link import ExecutiveLink
from rcc_supervisor.mission.team_client import TeamClient
from rcc_supervisor.mission.truth import TruthMonitor
from rcc_supervisor.status_recorder import StatusRecorder

KEY = bytes(range(7, 39))
CHANNELS = sorted(channels.TYPES)
VALUES = {"alignment": {"observe_repeats": 2}, "mission": {"leader_delay_s": 0.5},
          "control": {"drive": {"base_speed_cmps": 2.4}, "crab": {"base_speed_cmps": 1.5}}}


class Harness:
    def __init__(self):
        self.link = ExecutiveLink("memq://", key=KEY)
        self.client = TeamClient.from_settings(self.link, VALUES)
        self.truth = TruthMonitor(self.link.lc, self.link.inbox)
        self.status = StatusRecorder(self.link.lc, self.link.inbox)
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
        if data[1] & 2:
            body = body + auth.mac_of(KEY, body)
            self.signed[channel] = self.signed.get(channel, 0) + 1
        self.sender.publish(channel, body)
        self.link.lc.handle_timeout(0)
        self.link.inbox.open(channel, message_type, body)
        lcm_decode.decode(channel, body)
        if self.inputs % 1000 == 0:  # what the handlers keep stays bounded
            self.take_status()

    def take_status(self) -> int:
        """Status ticks recorded since the last call."""
        return sum(len(series.time_s) for series in self.status.take().values())


def main() -> None:
    import atheris

    atheris.instrument_all()  # coverage of every Python function loaded (the supervisor, rcc types)
    harness = Harness()
    atheris.Setup(sys.argv, harness.one_input)
    atheris.Fuzz()


if __name__ == "__main__":
    main()
