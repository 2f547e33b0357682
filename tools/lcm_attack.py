#!/usr/bin/env python3
"""An attacker on the LCM group without the key: it sniffs every command on RCC_COMMAND and at
once answers it as the executive would - an accepted ack, a "done" result, valid observations of
a structure FORGED_RANGE_M ahead, a heartbeat with a far-future clock, a truth sample with a
seated beam - each twice (a zero mac, a wrong key's mac); it replays the executive's last
heartbeats verbatim; and it sends a forged drive under the sniffed session (both macs). Used by
tests/python/test_trust.py (in-process) and test_two_hosts.py (from a third network namespace):

    .venv/bin/python tools/lcm_attack.py 'udpm://239.255.76.67:36000?ttl=1' STOP_FILE

runs until STOP_FILE exists, then prints one JSON line: commands seen, forged answers sent (per
channel), forged commands sent.
"""

from __future__ import annotations

import json
import sys
import threading
import time
from collections import Counter
from pathlib import Path

import lcm

import rcc
from rcc_supervisor import _channels as channels
from rcc_supervisor import auth

Cmd = rcc.command_t
Result = rcc.motion_result_t
WRONG_KEY = bytes(range(32))
FORGED_RANGE_M = 0.123   # what the forged observations claim
FORGED_UTIME = 10**13    # the forged heartbeats' clock, µs
FORGED_SEQ_OFFSET = 1000  # forged commands take the sniffed seq plus this


def now_utime() -> int:
    return time.time_ns() // 1000


def forged_truth() -> rcc.sim_truth_t:
    truth = rcc.sim_truth_t()
    truth.n_bodies, truth.body_names, truth.seated = 1, ["beam9/free"], [True]
    truth.position_m, truth.quaternion_wxyz = [[0.0] * 3], [[1.0, 0.0, 0.0, 0.0]]
    truth.linear_velocity_mps, truth.angular_velocity_radps = [[0.0] * 3], [[0.0] * 3]
    return truth


def forged_observation(command: Cmd, rover: str) -> rcc.fiducial_observation_t:
    o = rcc.fiducial_observation_t()
    o.session_id, o.seq, o.rover, o.valid = command.session_id, command.seq, rover, True
    o.range_x_m, o.lateral_y_m, o.delta_y_t_m, o.line_direction = FORGED_RANGE_M, 0.0, 0.5, [0.0, 1.0, 0.0]
    o.n_points, o.points_m = 1, [[FORGED_RANGE_M, 0.0, 0.0]]
    return o


class Attacker:
    """Runs on its own thread from construction until close()."""

    def __init__(self, url: str, forge_commands: bool = True):
        self.lc = lcm.LCM(url)
        self.forge_commands = forge_commands
        self.kinds: list[int] = []        # of every command answered (re-sends included)
        self.answers: Counter = Counter()  # forged answers sent, per channel
        self.forged_commands = 0
        self.captured_beats: list[bytes] = []
        self._stop = threading.Event()
        self.lc.subscribe(channels.RCC_COMMAND, self._on_command)
        self._own: set[bytes] = set()  # what it sent itself (multicast loops it back)
        self.lc.subscribe(channels.RCC_HEARTBEAT_EXECUTIVE, self._capture)
        self._thread = threading.Thread(target=self._run, daemon=True)
        self._thread.start()

    def _run(self) -> None:
        while not self._stop.is_set():
            self.lc.handle_timeout(20)

    def _capture(self, _channel: str, data: bytes) -> None:
        if data not in self._own:
            self.captured_beats.append(data)

    def _answer(self, channel: str, message) -> None:
        for key in (None, WRONG_KEY):
            data = auth.sign(message, key, wall_utime=now_utime())
            if channel == channels.RCC_HEARTBEAT_EXECUTIVE:
                self._own.add(data)
            self.lc.publish(channel, data)
            self.answers[channel] += 1

    def _on_command(self, _channel: str, data: bytes) -> None:
        try:
            command = Cmd.decode(data)
        except Exception:
            return
        if command.seq >= FORGED_SEQ_OFFSET:
            return  # its own
        self.kinds.append(command.kind)
        ack = rcc.command_ack_t()
        ack.session_id, ack.seq, ack.kind, ack.accepted = command.session_id, command.seq, command.kind, True
        self._answer(channels.RCC_COMMAND_ACK, ack)
        if command.kind == Cmd.KIND_OBSERVE:
            self._answer(channels.RCC_OBSERVATION_SRR, forged_observation(command, "srr"))
            self._answer(channels.RCC_OBSERVATION_SRR2K, forged_observation(command, "srr2k"))
        result = Result()
        result.session_id, result.seq, result.kind = command.session_id, command.seq, command.kind
        result.status, result.reason = Result.STATUS_DONE, "forged"
        self._answer(channels.RCC_MOTION_RESULT, result)
        beat = rcc.heartbeat_t()
        beat.sender, beat.utime, beat.session_id, beat.count = "rcc-executive", FORGED_UTIME, command.session_id, 10**9
        self._answer(channels.RCC_HEARTBEAT_EXECUTIVE, beat)
        self._answer(channels.SIM_TRUTH, forged_truth())
        for beat_bytes in self.captured_beats[-3:]:  # the executive's own, replayed verbatim
            self.lc.publish(channels.RCC_HEARTBEAT_EXECUTIVE, beat_bytes)
            self.answers["replayed " + channels.RCC_HEARTBEAT_EXECUTIVE] += 1
        if self.forge_commands:
            drive = Cmd()
            drive.session_id, drive.seq, drive.kind = command.session_id, command.seq + FORGED_SEQ_OFFSET, Cmd.KIND_DRIVE
            drive.distance_m, drive.leader_delay_s = 1.0, -1.0
            for key in (None, WRONG_KEY):
                self.lc.publish(channels.RCC_COMMAND, auth.sign(drive, key, wall_utime=now_utime()))
                self.forged_commands += 1

    def close(self) -> dict:
        self._stop.set()
        self._thread.join()
        return {"commands_seen": len(self.kinds), "forged_answers": dict(self.answers),
                "forged_commands": self.forged_commands}


def main(argv=None) -> int:
    args = sys.argv[1:] if argv is None else argv
    if len(args) != 2:
        print(__doc__, file=sys.stderr)
        return 2
    url, stop_file = args[0], Path(args[1])
    attacker = Attacker(url)
    while not stop_file.exists():
        time.sleep(0.05)
    print(json.dumps(attacker.close()), flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
