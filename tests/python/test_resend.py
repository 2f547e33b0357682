"""Re-sent commands over LCM (executive_node.h, answer_resend): a re-send of the owner's last
accepted command (the same bytes, or the same content signed afresh) gets its original ack (and
result) again, never a second execution."""

from __future__ import annotations

import lcm
import pytest

import rcc

Ack = rcc.command_ack_t
Cmd = rcc.command_t
Result = rcc.motion_result_t

pytestmark = pytest.mark.integration


def test_identical_resend_of_a_drive_executes_once_and_gets_the_original_ack(link):
    link.start_heartbeat()
    observer = lcm.LCM(link.lcm_url)
    acks, results, statuses = [], [], []
    observer.subscribe("RCC_COMMAND_ACK", lambda _c, d: acks.append(Ack.decode(d)))
    observer.subscribe("RCC_MOTION_RESULT", lambda _c, d: results.append(Result.decode(d)))
    observer.subscribe("RCC_LOOP_STATUS", lambda _c, d: statuses.append(rcc.loop_status_t.decode(d)))
    drive = link.request(Cmd.KIND_DRIVE, distance_m=0.1, velocity_control=True, leader_delay_s=0.0)
    assert drive.ack.accepted
    link.publish_raw("RCC_COMMAND", drive.encoded)  # byte for byte the same, while it runs
    link.spin(0.05)
    link.resend(drive)   # signed afresh, while it runs
    link.spin(0.05)
    result = link.wait_result(drive, 120.0)
    link.resend(drive)   # after its result: the result again
    link.spin(0.3)
    while observer.handle_timeout(0) > 0:
        pass
    statuses.clear()
    while not statuses:
        observer.handle_timeout(100)
    link.stop_heartbeat()
    mine = [a for a in acks if a.session_id == link.session_id and a.seq == drive.command.seq]
    assert len(mine) == 4  # the original and three re-sends
    assert all(a.accepted and a.reason_code == Ack.REASON_NONE and a.kind == Cmd.KIND_DRIVE for a in mine)
    executions = {(r.utime, r.duration_s, r.srr_achieved_m) for r in results if r.seq == drive.command.seq}
    assert len(executions) == 1, executions  # one execution, its result published again
    assert result.status == Result.STATUS_DONE
    assert result.srr_achieved_m == pytest.approx(0.1, abs=0.01)  # not 0.2: driven once
    assert statuses[-1].commands_resent == 3
    assert link.counters.resends == 2
