"""The supervisor takes only the executive's messages (inbox.py): in-process LCM (memq://), the
generated types, a key of the test's own. A forged observation that arrives first decides
nothing; junk, forgeries and replays of truth and status never stand in for the real ones; each
is counted on its channel."""

from __future__ import annotations

import os
from types import SimpleNamespace

import lcm

import rcc
from rcc_supervisor import _channels as channels
from rcc_supervisor import auth
from rcc_supervisor.inbox import Inbox, wall_utime_of
from rcc_supervisor.mission.team_client import TeamClient
from rcc_supervisor.mission.truth import TruthMonitor
from rcc_supervisor.status_recorder import StatusRecorder

KEY = bytes(range(1, 33))
WRONG_KEY = bytes(range(2, 34))
VALUES = {"alignment": {"observe_repeats": 5}, "mission": {"leader_delay_s": 0.5},
          "control": {"drive": {"base_speed_cmps": 2.4}, "crab": {"base_speed_cmps": 1.5}}}
OBSERVE_SEQ = 4


def fake_link():
    """What a TeamClient uses of an ExecutiveLink; seq 4 is this session's observe command."""
    lc = lcm.LCM("memq://")
    observe = SimpleNamespace(command=SimpleNamespace(kind=rcc.command_t.KIND_OBSERVE))
    return SimpleNamespace(lc=lc, session_id=7, inbox=Inbox(KEY), subscribe=lc.subscribe,
                           exchange=lambda seq: observe if seq == OBSERVE_SEQ else None)


def observation(range_x_m: float, seq: int = OBSERVE_SEQ, session_id: int = 7) -> rcc.fiducial_observation_t:
    o = rcc.fiducial_observation_t()
    o.session_id, o.seq, o.rover, o.valid, o.range_x_m = session_id, seq, "srr", True, range_x_m
    return o


def deliver(link, channel: str, data: bytes) -> None:
    link.lc.publish(channel, data)
    link.lc.handle_timeout(100)


def test_a_forged_observation_that_arrives_first_decides_nothing():
    link = fake_link()
    client = TeamClient.from_settings(link, VALUES)
    channel = channels.RCC_OBSERVATION_SRR
    genuine = auth.sign(observation(1.25), KEY, wall_utime=10)
    tampered = bytearray(genuine)
    tampered[40] ^= 0x01  # one bit of the payload flipped, mac kept
    for forged in (auth.sign(observation(0.10), None, wall_utime=10),       # no mac
                   auth.sign(observation(0.10), WRONG_KEY, wall_utime=10),  # another key
                   bytes(tampered)):
        deliver(link, channel, forged)
    assert client._observations == {}
    deliver(link, channel, genuine)
    assert client._observations[(OBSERVE_SEQ, "srr")].range_x_m == 1.25
    # A forgery after the real one does not replace it either.
    deliver(link, channel, auth.sign(observation(0.10), WRONG_KEY, wall_utime=11))
    assert client._observations[(OBSERVE_SEQ, "srr")].range_x_m == 1.25
    assert link.inbox.dropped[channel] == {"forged": 4}
    client.close()


def test_an_authentic_observation_for_no_command_of_this_session_is_dropped_as_unbound():
    link = fake_link()
    client = TeamClient.from_settings(link, VALUES)
    channel = channels.RCC_OBSERVATION_SRR2K
    deliver(link, channel, auth.sign(observation(1.0, seq=OBSERVE_SEQ + 1), KEY, wall_utime=10))
    deliver(link, channel, auth.sign(observation(1.0, session_id=8), KEY, wall_utime=11))
    assert client._observations == {}
    assert link.inbox.dropped[channel] == {"unbound": 1}  # the other session's is its own business
    client.close()


def test_junk_of_every_size_is_counted_as_malformed_and_never_decoded():
    inbox = Inbox(KEY)
    junk = [b"", b"\x00", os.urandom(40), os.urandom(41), os.urandom(3000)]
    junk.append(rcc.fiducial_observation_t._get_packed_fingerprint() + os.urandom(100))  # right type, wrong mac
    taken = [inbox.open("RCC_OBSERVATION_SRR", rcc.fiducial_observation_t, data) for data in junk]
    assert taken == [None] * len(junk)
    assert inbox.dropped["RCC_OBSERVATION_SRR"] == {"malformed": 5, "forged": 1}


def truth(seated: bool) -> rcc.sim_truth_t:
    t = rcc.sim_truth_t()
    t.n_bodies, t.body_names, t.seated = 1, ["beam1/free"], [seated]
    t.position_m, t.quaternion_wxyz = [[0.0, 0.0, 0.0]], [[1.0, 0.0, 0.0, 0.0]]
    t.linear_velocity_mps, t.angular_velocity_radps = [[0.0] * 3], [[0.0] * 3]
    return t


def test_truth_is_the_newest_authentic_sample_whatever_else_arrives():
    link = fake_link()
    monitor = TruthMonitor(link.lc, link.inbox)
    first = auth.sign(truth(False), KEY, wall_utime=100)
    seated = auth.sign(truth(True), KEY, wall_utime=200)
    assert wall_utime_of(seated) == 200
    deliver(link, channels.SIM_TRUTH, first)
    deliver(link, channels.SIM_TRUTH, seated)
    for data in (os.urandom(200), auth.sign(truth(False), None, wall_utime=300),
                 auth.sign(truth(False), WRONG_KEY, wall_utime=300), first, seated):
        deliver(link, channels.SIM_TRUTH, data)  # junk, forgeries, an old sample, the last again
    assert monitor.latest.seated == [True]
    assert monitor.samples == 2
    assert link.inbox.dropped[channels.SIM_TRUTH] == {"malformed": 1, "forged": 2, "replayed": 2}
    monitor.close()


def test_rover_status_keeps_only_authentic_fresh_ticks():
    link = fake_link()
    recorder = StatusRecorder(link.lc, link.inbox)
    status = rcc.rover_status_t()
    status.rover, status.utime = "srr", 1_000_000
    genuine = auth.sign(status, KEY, wall_utime=50)
    for data in (genuine, genuine, auth.sign(status, WRONG_KEY, wall_utime=60), os.urandom(80)):
        deliver(link, channels.RCC_ROVER_STATUS_SRR, data)
    assert recorder.take()["srr"].time_s == [1.0]
    assert link.inbox.dropped[channels.RCC_ROVER_STATUS_SRR] == {"replayed": 1, "forged": 1, "malformed": 1}
    recorder.close()
