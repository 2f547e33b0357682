"""A link outlives its team clients (a campaign worker runs every trial on one link): a closed
TeamClient receives no more observations, so trials do not pile up handlers and the
observations they keep (mission/team_client.py, TeamClient.close). Real LCM, in-process
(memq://), with the generated observation type."""

from __future__ import annotations

from types import SimpleNamespace

import lcm

import rcc
from rcc_supervisor import _channels as channels
from rcc_supervisor import auth
from rcc_supervisor.inbox import Inbox
from rcc_supervisor.mission.team_client import TeamClient

KEY = bytes(range(1, 33))

VALUES = {"alignment": {"observe_repeats": 5}, "mission": {"leader_delay_s": 0.5},
          "control": {"drive": {"base_speed_cmps": 2.4}, "crab": {"base_speed_cmps": 1.5}}}


def link():
    """The parts of an ExecutiveLink a TeamClient's observations use; every seq is an observe."""
    lc = lcm.LCM("memq://")
    observe = SimpleNamespace(command=SimpleNamespace(kind=rcc.command_t.KIND_OBSERVE))
    return SimpleNamespace(lc=lc, session_id=7, inbox=Inbox(KEY), subscribe=lc.subscribe,
                           exchange=lambda seq: observe)


def publish_observation(shared, seq):
    o = rcc.fiducial_observation_t()
    o.session_id, o.seq, o.rover = shared.session_id, seq, "srr"
    shared.lc.publish(channels.RCC_OBSERVATION_SRR, auth.sign(o, KEY, wall_utime=1))
    shared.lc.handle_timeout(100)


def test_a_closed_client_keeps_no_later_observation_and_the_open_one_gets_it():
    shared = link()
    earlier = TeamClient.from_settings(shared, VALUES)
    publish_observation(shared, 1)
    assert list(earlier._observations) == [(1, "srr")]
    earlier.close()
    assert earlier._observations == {}
    current = TeamClient.from_settings(shared, VALUES)
    publish_observation(shared, 2)
    assert earlier._observations == {}
    assert list(current._observations) == [(2, "srr")]
    current.close()

