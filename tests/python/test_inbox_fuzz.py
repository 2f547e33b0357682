"""A seeded smoke of the supervisor's fuzz harness (tests/fuzz/fuzz_supervisor_inbox.py): random
and mutated raw bytes on every channel, through the real handlers; none raises, and none that
the harness did not sign is taken. The long run is atheris' (the harness's own main)."""

from __future__ import annotations

import random
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "tests" / "fuzz"))
from fuzz_supervisor_inbox import CHANNELS, Harness  # noqa: E402

import rcc  # noqa: E402


def mutated(rng: random.Random, seed: bytes) -> bytes:
    data = bytearray(seed)
    for _ in range(rng.randint(1, 8)):
        if data and rng.random() < 0.6:
            data[rng.randrange(len(data))] = rng.randrange(256)
        elif rng.random() < 0.5:
            data[rng.randrange(len(data) + 1):0] = rng.randbytes(rng.randint(1, 16))
        elif data:
            del data[rng.randrange(len(data))]
    return bytes(data)


def test_twenty_thousand_raw_inputs_on_every_channel_raise_nothing_and_no_unsigned_one_is_taken():
    rng = random.Random(34)
    harness = Harness()
    # Seeds: each type's genuine encoding, zero-filled (decodes), for the mutations to start from.
    seeds = [rcc.command_ack_t().encode(), rcc.heartbeat_t().encode(),
             rcc.fiducial_observation_t().encode(), rcc.rover_status_t().encode()]
    for i in range(20_000):
        if i % 2:
            body = mutated(rng, rng.choice(seeds))
            data = bytes([rng.randrange(len(CHANNELS)), rng.randrange(8)]) + body[8:]
        else:
            data = rng.randbytes(rng.randint(0, 300))
        harness.one_input(data)
    assert harness.inputs == 20_000
    inbox = harness.link.inbox
    assert inbox.total("malformed") > 0 and inbox.total("forged") > 0
    assert inbox.total("long_term_key") > 0  # answers signed with the long-term key, refused
    signed = harness.signed
    # No observe command was sent: no observation is bound to one, signed or not.
    assert harness.client._observations == {}
    # Heartbeats, truth and status are taken only from what the harness signed.
    assert harness.link.counters.executive_heartbeats <= signed.get("RCC_HEARTBEAT_EXECUTIVE", 0)
    assert harness.truth.samples <= signed.get("SIM_TRUTH", 0)
    assert harness.take_status() <= signed.get("RCC_ROVER_STATUS_SRR", 0) + signed.get("RCC_ROVER_STATUS_SRR2K", 0)
