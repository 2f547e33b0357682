"""A session recorded by the real lcm-logger reads back with lcm.EventLog and the generated
types: every event decodes as the type its channel carries, and the acks match the commands."""

from __future__ import annotations

import signal
import subprocess

import lcm
import pytest

import rcc
from logger_ready import wait_until_logging
from rcc_supervisor import processes
from rcc_supervisor.executive_link import with_receive_buffer
from rcc_supervisor import _channels

pytestmark = pytest.mark.integration


def test_logged_session_decodes_with_generated_types(executive, link, tmp_path):
    logger_path = processes.find_lcm_tool("lcm-logger")  # the binary: a signal to the venv's shim would not reach it
    log_file = tmp_path / "session.lcmlog"
    logger = subprocess.Popen([str(logger_path), f"--lcm-url={with_receive_buffer(executive.lcm_url)}", "--quiet",
                               str(log_file)], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        wait_until_logging(log_file)
        link.start_heartbeat()
        pings = [link.request(rcc.command_t.KIND_PING) for _ in range(3)]
        roles = link.request(rcc.command_t.KIND_SET_ROLES, leader="srr2k")
        link.wait_result(roles, 2.0)
        link.spin(0.6)
        link.stop_heartbeat()
    finally:
        logger.send_signal(signal.SIGINT)
        logger.wait(timeout=10)

    decoded: dict[str, list] = {}
    for event in lcm.EventLog(str(log_file), "r"):
        type_name = _channels.TYPES.get(event.channel)
        if type_name is None:
            continue  # e.g. a self-test channel
        message = getattr(rcc, type_name).decode(event.data)
        decoded.setdefault(event.channel, []).append(message)

    commands = decoded["RCC_COMMAND"]
    acks = [a for a in decoded["RCC_COMMAND_ACK"] if a.session_id == link.session_id]
    assert [c.seq for c in commands] == [p.command.seq for p in pings] + [roles.command.seq]
    assert [a.seq for a in acks] == [c.seq for c in commands], "one ack per command, in order"
    assert all(a.accepted for a in acks)
    results = [r for r in decoded["RCC_MOTION_RESULT"] if r.session_id == link.session_id]
    assert [r.seq for r in results] == [roles.command.seq]
    assert results[0].reason == "leader = srr2k"
    assert any(b.sender == "rcc-executive" for b in decoded["RCC_HEARTBEAT_EXECUTIVE"])
    assert any(b.session_id == link.session_id for b in decoded["RCC_HEARTBEAT_SUPERVISOR"])
