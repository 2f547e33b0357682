#!/usr/bin/env python3
"""CPU per junk packet of the supervisor's receive path, this process alone: tools/lcm_flood.py
(pinned to one CPU) sends junk round-robin to the eight channels either side subscribes to, and
this process receives the six the supervisor subscribes to (acks, results, the executive's
heartbeats, both observations, truth) with one of
  gate    the supervisor's receive gate (gated_lcm.py: C++ checks on its own udpm socket);
  python  lcm.LCM with a Python handler per channel calling Inbox.check (the checks in Python).
Prints one JSON line per run: packets sent, dropped (and why), CPU seconds (user, system) of this
process over the flood and its tail, and CPU microseconds per dropped packet.

    .venv/bin/python tools/receive_cost.py --lcm-port 13301 --seconds 8 --rate 50000 gate python
"""

from __future__ import annotations

import argparse
import json
import resource
import subprocess
import sys
from pathlib import Path

import lcm

import rcc
from rcc_supervisor import _channels as channels
from rcc_supervisor.executive_link import QUEUE_CAPACITY, with_receive_buffer
from rcc_supervisor.gated_lcm import GatedLcm
from rcc_supervisor.inbox import Inbox

FLOOD = Path(__file__).with_name("lcm_flood.py")
KEY = bytes(range(32))
SUPERVISOR_SUBSCRIBES = [channels.RCC_COMMAND_ACK, channels.RCC_MOTION_RESULT,
                         channels.RCC_HEARTBEAT_EXECUTIVE, channels.RCC_OBSERVATION_SRR,
                         channels.RCC_OBSERVATION_SRR2K, channels.SIM_TRUTH]


def receiver(kind: str, url: str):
    """(lc, drops) for the kind: drops() gives channel -> reason -> count."""
    if kind == "gate":
        lc = GatedLcm(with_receive_buffer(url), KEY)
        for channel in SUPERVISOR_SUBSCRIBES:
            lc.subscribe(channel, lambda _c, _d: None).set_queue_capacity(QUEUE_CAPACITY)
        return lc, lc.drops
    inbox = Inbox(KEY)
    lc = lcm.LCM(with_receive_buffer(url))
    for channel in SUPERVISOR_SUBSCRIBES:
        message_type = getattr(rcc, channels.TYPES[channel])
        handler = (lambda t: lambda c, data: inbox.check(c, t, data))(message_type)
        lc.subscribe(channel, handler).set_queue_capacity(QUEUE_CAPACITY)
    return lc, inbox.summary


def cpu_s() -> tuple[float, float]:
    usage = resource.getrusage(resource.RUSAGE_SELF)
    return usage.ru_utime, usage.ru_stime


def measure(kind: str, url: str, seconds: float, rate: float, payload: str, cpu: int) -> dict:
    lc, drops = receiver(kind, url)
    flooder = subprocess.Popen([sys.executable, str(FLOOD), "--lcm-url", url, "--rate", str(rate),
                                "--payload", payload, "--seconds", str(seconds), "--cpu", str(cpu)],
                               stdout=subprocess.PIPE, text=True)
    user0, system0 = cpu_s()
    while flooder.poll() is None:
        lc.handle_timeout(50)
    for _ in range(20):  # the tail: what is still queued
        lc.handle_timeout(50)
    user1, system1 = cpu_s()
    sent = json.loads(flooder.stdout.read())
    flooder.stdout.close()
    dropped = drops()
    total = sum(sum(reasons.values()) for reasons in dropped.values())
    used = (user1 - user0) + (system1 - system0)
    return {"receiver": kind, "payload": payload, "sent": sent["packets"], "packets_per_s": sent["packets_per_s"],
            "dropped": total, "reasons": sorted({r for reasons in dropped.values() for r in reasons}),
            "cpu_s": round(used, 2), "user_s": round(user1 - user0, 2), "system_s": round(system1 - system0, 2),
            "us_per_dropped": round(used / max(total, 1) * 1e6, 2)}


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("receivers", nargs="+", choices=("gate", "python"))
    parser.add_argument("--lcm-port", type=int, required=True)
    parser.add_argument("--seconds", type=float, default=8.0)
    parser.add_argument("--rate", type=float, default=50000.0)
    parser.add_argument("--payload", default="garbage", choices=("garbage", "typed"))
    parser.add_argument("--cpu", type=int, default=1, help="the flooder's CPU")
    args = parser.parse_args(argv)
    url = f"udpm://239.255.76.67:{args.lcm_port}?ttl=0"
    for kind in args.receivers:
        print(json.dumps(measure(kind, url, args.seconds, args.rate, args.payload, args.cpu)), flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
