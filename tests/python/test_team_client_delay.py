"""The supervisor's team motions while carrying: the follower's head start (the leader's start
delay, mission.leader_delay_s) is capped at half of a short move, and a long move keeps the
configured delay (mission/team_client.py). A recording stand-in for the executive link: this is
about which fields the supervisor sends, not about the executive."""

from __future__ import annotations

from types import SimpleNamespace

import pytest

import rcc
from rcc_supervisor.alignment import Crab, Drive, IndependentCrab, IndependentDrive, IndependentTurn, Turn
from rcc_supervisor.mission.team_client import HEAD_START_FRACTION, TeamClient

Cmd = rcc.command_t


class RecordingLink:
    session_id = 1

    def __init__(self):
        self.sent = []
        self.lc = SimpleNamespace(subscribe=lambda *_: None)
        self.subscribe = lambda *_: None
        self.counters = SimpleNamespace(decode_errors=0)

    def request(self, kind, timeout_s, resend_after_s, **fields):
        self.sent.append((kind, fields))
        return SimpleNamespace(ack=SimpleNamespace(accepted=True, reason=""))

    def wait_result(self, exchange, timeout_s, resend_after_s):
        result = rcc.motion_result_t()
        result.status = rcc.motion_result_t.STATUS_DONE
        return result


def client(carrying=True):
    link = RecordingLink()
    values = {"alignment": {"observe_repeats": 5}, "mission": {"leader_delay_s": 2.0},
              "formation": {"leader_delay_s": 9.0},  # the executive's default: not the mission's
              "control": {"drive": {"base_speed_cmps": 2.6}, "crab": {"base_speed_cmps": 2.0}}}
    c = TeamClient.from_settings(link, values)
    c.carrying = carrying
    return c, link


def test_a_short_carried_drive_gives_the_follower_a_head_start_of_half_the_move():
    c, link = client()
    c.act(Drive(0.05))                       # 5 cm at 2.6 cm/s: 1.9 s, under the 2 s delay
    kind, fields = link.sent[-1]
    assert kind == Cmd.KIND_DRIVE and fields["velocity_control"] is True
    assert fields["leader_delay_s"] == pytest.approx(HEAD_START_FRACTION * 0.05 / 0.026)
    assert fields["leader_delay_s"] * 0.026 <= 0.5 * 0.05 + 1e-12


def test_a_long_carried_drive_or_crab_keeps_the_configured_delay():
    c, link = client()
    c.act(Drive(-3.0))
    assert link.sent[-1][1]["leader_delay_s"] == 2.0
    c.act(Crab(0.8))                          # 0.5 * 0.8 m / 0.02 m/s = 20 s > 2 s
    assert link.sent[-1][0] == Cmd.KIND_CRAB and link.sent[-1][1]["leader_delay_s"] == 2.0
    c.act(Crab(-0.03))                        # 0.75 s
    assert link.sent[-1][1]["leader_delay_s"] == pytest.approx(0.75)


def test_without_a_beam_motions_start_together_open_loop_and_independent_drives_are_untouched():
    c, link = client(carrying=False)
    c.act(Drive(0.05))
    assert link.sent[-1][1]["leader_delay_s"] == 0.0 and link.sent[-1][1]["velocity_control"] is False
    c, link = client()
    c.act(IndependentDrive(0.02, 0.01))
    assert "leader_delay_s" not in link.sent[-1][1]


def test_independent_crabs_and_turns_go_out_as_one_command_with_each_rovers_own_value_open_loop():
    c, link = client(carrying=False)
    c.act(IndependentCrab(0.012, -0.008))
    kind, fields = link.sent[-1]
    assert kind == Cmd.KIND_INDEPENDENT_CRAB
    assert (fields["srr_distance_m"], fields["srr2k_distance_m"]) == (0.012, -0.008)
    assert fields["velocity_control"] is False and fields["leader_delay_s"] == 0.0
    c.act(IndependentTurn(0.01, -0.02))
    kind, fields = link.sent[-1]
    assert kind == Cmd.KIND_INDEPENDENT_TURN
    assert (fields["srr_angle_rad"], fields["srr2k_angle_rad"]) == (0.01, -0.02)
    assert fields["velocity_control"] is False and fields["leader_delay_s"] == 0.0


def test_an_unladen_leg_runs_at_the_speed_asked_and_a_carried_one_at_the_base_speed():
    free, link = client(carrying=False)
    free.act(Drive(4.0), 0.06)
    free.act(Turn(1.5), 0.06)
    assert [f.get("speed_mps") for _, f in link.sent] == [0.06, 0.06]
    free.act(Crab(0.2))                      # no speed asked: the executive's configured base speed
    assert "speed_mps" not in link.sent[-1][1]
    held, link = client(carrying=True)
    held.act(Drive(4.0), 0.06)               # with the beam held the follower's law sets the pace
    assert "speed_mps" not in link.sent[-1][1]
