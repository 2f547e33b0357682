#!/usr/bin/env python3
"""Flood an LCM udpm group with junk, as an attacker on the network would (no key).

Packets are LCM's own small-message framing (magic "LC02", a sequence number, the channel name
and its NUL, the payload: lcm/lcm_udpm.c), sent from a plain UDP socket to the group and port of
`--lcm-url`, round-robin over `--channels` (default: every channel the executive or the
supervisor subscribes to), at `--rate` packets per second (0: as fast as the socket takes them),
for `--seconds` (or until SIGTERM), pinned to CPU `--cpu`. Payloads (`--payload`):
  garbage      random bytes, 8-200 long;
  typed        the channel's own type fingerprint, then random bytes (decodes or not, mac wrong);
  padded       a fiducial_observation_t padded with 60 fiducial points, a random mac (1.5 kB).
Prints one JSON line: packets sent, seconds, packets per second reached, the CPU it ran on.

    .venv/bin/python tools/lcm_flood.py --lcm-url 'udpm://239.255.76.67:36000?ttl=0' \
        --rate 50000 --seconds 20 --cpu 1
"""

from __future__ import annotations

import argparse
import json
import os
import random
import re
import signal
import socket
import struct
import sys
import time

import rcc
from rcc_supervisor import _channels as channels

MAGIC_SHORT = 0x4C433032  # "LC02"
SUBSCRIBED = [  # what rcc-executive (first two) and the supervisor (`rcc run`) subscribe to
    channels.RCC_COMMAND, channels.RCC_HEARTBEAT_SUPERVISOR,
    channels.RCC_COMMAND_ACK, channels.RCC_MOTION_RESULT, channels.RCC_HEARTBEAT_EXECUTIVE,
    channels.RCC_OBSERVATION_SRR, channels.RCC_OBSERVATION_SRR2K, channels.SIM_TRUTH,
]


def group_of(url: str) -> tuple[str, int, int]:
    match = re.match(r"^udpm://([0-9.]+):(\d+)(?:\?(.*))?$", url)
    if not match:
        raise SystemExit(f"lcm_flood: not a udpm URL: {url}")
    ttl = re.search(r"ttl=(\d+)", match.group(3) or "")
    return match.group(1), int(match.group(2)), int(ttl.group(1)) if ttl else 0


def padded_observation(rng: random.Random) -> bytes:
    o = rcc.fiducial_observation_t()
    o.rover, o.valid, o.session_id, o.seq = "srr", True, rng.getrandbits(62), rng.getrandbits(20)
    o.n_points, o.points_m = 60, [[rng.random(), rng.random(), rng.random()] for _ in range(60)]
    o.mac = bytes(rng.getrandbits(8) for _ in range(32))
    return o.encode()


def payloads(kind: str, channel_list: list[str], rng: random.Random, n: int = 256) -> list[list[bytes]]:
    """Per channel, `n` payloads to cycle through (made once: the loop only sends)."""
    fingerprints = {name: getattr(rcc, channels.TYPES[name])._get_packed_fingerprint() for name in channel_list}
    made = []
    for name in channel_list:
        if kind == "garbage":
            made.append([rng.randbytes(rng.randint(8, 200)) for _ in range(n)])
        elif kind == "typed":
            made.append([fingerprints[name] + rng.randbytes(rng.randint(40, 400)) for _ in range(n)])
        else:
            made.append([padded_observation(rng) for _ in range(n)])
    return made


_stopping = []  # SIGTERM ends the flood and its report is still printed


def flood(url: str, channel_list: list[str], kind: str, rate: float, seconds: float) -> int:
    group, port, ttl = group_of(url)
    sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM, socket.IPPROTO_UDP)
    sock.setsockopt(socket.IPPROTO_IP, socket.IP_MULTICAST_TTL, ttl)
    sock.setsockopt(socket.IPPROTO_IP, socket.IP_MULTICAST_LOOP, 1)
    rng = random.Random(0)
    bodies = payloads(kind, channel_list, rng)
    heads = [name.encode() + b"\x00" for name in channel_list]
    sent, batch = 0, 100
    start = time.monotonic()
    end = start + seconds
    while not _stopping:
        now = time.monotonic()
        if now >= end:
            break
        if rate > 0 and sent > (now - start) * rate:
            time.sleep(min(0.001, end - now))
            continue
        for i in range(batch):
            c = (sent + i) % len(channel_list)
            packet = struct.pack(">II", MAGIC_SHORT, (sent + i) & 0xFFFFFFFF) + heads[c] + bodies[c][i & 255]
            try:
                sock.sendto(packet, (group, port))
            except OSError:  # a full socket buffer: the packet is lost, as on a real network
                pass
        sent += batch
    return sent


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--lcm-url", required=True)
    parser.add_argument("--channels", default="subscribed",
                        help="comma-separated channel names, or 'subscribed' (default)")
    parser.add_argument("--payload", choices=("garbage", "typed", "padded"), default="garbage")
    parser.add_argument("--rate", type=float, default=50000.0, help="packets/s (0: as fast as possible)")
    parser.add_argument("--seconds", type=float, default=10.0)
    parser.add_argument("--cpu", type=int, default=None, help="pin to this CPU (sched_setaffinity)")
    args = parser.parse_args(argv)
    if args.cpu is not None:
        os.sched_setaffinity(0, {args.cpu})
    signal.signal(signal.SIGTERM, lambda *_: _stopping.append(True))
    channel_list = SUBSCRIBED if args.channels == "subscribed" else args.channels.split(",")
    unknown = [c for c in channel_list if c not in channels.TYPES]
    if unknown:
        print(f"lcm_flood: unknown channel(s) {unknown} (lcm_types/channels.txt)", file=sys.stderr)
        return 2
    start = time.monotonic()
    sent = flood(args.lcm_url, channel_list, args.payload, args.rate, args.seconds)
    elapsed = time.monotonic() - start
    print(json.dumps({"packets": sent, "seconds": round(elapsed, 3), "packets_per_s": round(sent / elapsed),
                      "payload": args.payload, "channels": len(channel_list),
                      "cpu": sorted(os.sched_getaffinity(0))}), flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
