"""The safety latch (executive_node.h): after a safety stop, motions are refused until the
owner's authenticated KIND_RESET_LATCH; then a new motion (nothing resumes by itself)."""

from __future__ import annotations

import time

import pytest

import rcc
from rcc_supervisor import auth
from rcc_supervisor.executive_link import ExecutiveLink

Ack = rcc.command_ack_t
Cmd = rcc.command_t
Result = rcc.motion_result_t

pytestmark = pytest.mark.integration


def test_a_safety_stop_latches_until_an_authenticated_reset_then_a_new_motion(executives, lcm_url):
    # The follower's wheels are 15 % larger than it believes: open loop, a monitor trips.
    executives.start(lcm_url, ["world.srr2k.wheel_radius_bias=0.15"])
    with ExecutiveLink(lcm_url) as link:
        link.start_heartbeat()
        trip = link.request(Cmd.KIND_DRIVE, distance_m=2.0, velocity_control=False, leader_delay_s=0.0)
        result = link.wait_result(trip, 300.0)
        assert result.reason_code == Result.REASON_SAFETY_STOP, result.reason
        link.spin(0.6)
        assert link.last_executive_heartbeat.state == rcc.heartbeat_t.STATE_STOPPED
        for kind, fields in ((Cmd.KIND_DRIVE, {"distance_m": 0.05}), (Cmd.KIND_ARM, {"arm_reach_m": 0.5}),
                             (Cmd.KIND_RELEASE, {})):
            refused = link.request(kind, **fields)
            assert refused.ack.reason_code == Ack.REASON_LATCHED, refused.ack.reason
            assert "drive seq 1" in refused.ack.reason and "reset_latch" in refused.ack.reason
        # A reset without the key changes nothing.
        forged = Cmd()
        forged.session_id, forged.seq, forged.kind, forged.leader_delay_s = link.session_id, 10**6, Cmd.KIND_RESET_LATCH, -1.0
        link.publish_raw("RCC_COMMAND", auth.sign(forged, bytes(32), wall_utime=time.time_ns() // 1000))
        link.spin(0.3)
        assert link.request(Cmd.KIND_DRIVE, distance_m=0.05).ack.reason_code == Ack.REASON_LATCHED
        # The owner's reset, then a new motion is accepted.
        reset = link.request(Cmd.KIND_RESET_LATCH)
        assert reset.ack.accepted, reset.ack.reason
        assert "latch reset" in link.wait_result(reset, 5.0).reason
        link.spin(0.6)
        assert link.last_executive_heartbeat.state == rcc.heartbeat_t.STATE_IDLE
        again = link.request(Cmd.KIND_DRIVE, distance_m=0.05, velocity_control=False, leader_delay_s=0.0)
        assert again.ack.accepted, again.ack.reason
        link.wait_result(again, 120.0)
        link.stop_heartbeat()
