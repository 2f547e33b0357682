#!/usr/bin/env python3
"""Three "hosts" on one Linux bridge, in network namespaces: the supervisor's, the executive's and
an attacker's, each with one veth port on a bridge in a fourth namespace, an address in
10.<net>.0.0/24 and the multicast route (224.0.0.0/4) on its port, so that LCM udpm with ttl=1
crosses the bridge as it crosses a switch between machines. Nothing is added to the namespace
this runs in: every address and route lives inside the namespaces, which `down` deletes.

    sudo .venv/bin/python tools/netns_team.py up --name rcc34      # prints the namespaces as JSON
    sudo ip netns exec rcc34-exe .venv/bin/rcc-executive --lcm-url 'udpm://239.255.76.67:36000?ttl=1'
    sudo ip netns exec rcc34-sup .venv/bin/rcc ping --lcm-url 'udpm://239.255.76.67:36000?ttl=1'
    sudo .venv/bin/python tools/netns_team.py down --name rcc34

`rcc run` and campaigns in the supervisor's namespace start the executive in its own through
$RCC_EXECUTIVE naming `executive_wrapper(...)`'s script (`ip netns exec <exe> rcc-executive "$@"`).
Needs root (CAP_NET_ADMIN, CAP_SYS_ADMIN) and iproute2.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
from dataclasses import dataclass
from pathlib import Path

HOSTS = ("sup", "exe", "atk")  # the supervisor, the executive, the attacker


@dataclass(frozen=True)
class Team:
    name: str
    net: int  # the second octet of 10.<net>.0.0/24

    def ns(self, host: str) -> str:
        return f"{self.name}-{host}"

    @property
    def bridge_ns(self) -> str:
        return f"{self.name}-br"

    def address(self, host: str) -> str:
        return f"10.{self.net}.0.{HOSTS.index(host) + 1}"

    def exec(self, host: str, *command: str) -> list[str]:
        return ["ip", "netns", "exec", self.ns(host), *command]

    def describe(self) -> dict:
        return {"bridge": self.bridge_ns, **{host: {"netns": self.ns(host), "address": self.address(host)}
                                             for host in HOSTS}}


def _ip(*args: str) -> None:
    done = subprocess.run(["ip", *args], capture_output=True, text=True)
    if done.returncode != 0:
        raise RuntimeError(f"ip {' '.join(args)}: {done.stderr.strip()}")


def up(team: Team) -> Team:
    """Creates the namespaces, the bridge and the ports; on failure removes what it made."""
    try:
        _ip("netns", "add", team.bridge_ns)
        _ip("-n", team.bridge_ns, "link", "add", "br0", "type", "bridge", "mcast_snooping", "0")
        _ip("-n", team.bridge_ns, "link", "set", "br0", "up")
        for host in HOSTS:
            ns, port = team.ns(host), f"p-{host}"
            _ip("netns", "add", ns)
            _ip("-n", team.bridge_ns, "link", "add", port, "type", "veth", "peer", "name", "eth0", "netns", ns)
            _ip("-n", team.bridge_ns, "link", "set", port, "master", "br0", "up")
            _ip("-n", ns, "link", "set", "lo", "up")
            _ip("-n", ns, "addr", "add", f"{team.address(host)}/24", "dev", "eth0")
            _ip("-n", ns, "link", "set", "eth0", "up")
            _ip("-n", ns, "route", "add", "224.0.0.0/4", "dev", "eth0")
    except BaseException:
        down(team)
        raise
    return team


def down(team: Team) -> None:
    for ns in (*[team.ns(host) for host in HOSTS], team.bridge_ns):
        subprocess.run(["ip", "netns", "delete", ns], capture_output=True)


def executive_wrapper(team: Team, executive: str, folder: Path) -> Path:
    """A script that runs `executive` in the executive's namespace with the arguments it is
    given (for $RCC_EXECUTIVE): `ip netns exec` execs it, so it keeps the caller's pid, stdin pipe
    and parent-death signal (processes.py)."""
    script = folder / f"{team.name}-executive.sh"
    script.write_text(f"#!/bin/sh\nexec ip netns exec {team.ns('exe')} {executive} \"$@\"\n")
    script.chmod(0o700)
    return script


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("action", choices=("up", "down"))
    parser.add_argument("--name", default=f"rcc{os.getpid()}", help="namespace prefix")
    parser.add_argument("--net", type=int, default=77, help="second octet of 10.N.0.0/24")
    args = parser.parse_args(argv)
    team = Team(args.name, args.net)
    if args.action == "down":
        down(team)
        return 0
    try:
        up(team)
    except RuntimeError as error:
        print(f"netns_team: {error}", file=sys.stderr)
        return 1
    print(json.dumps(team.describe()))
    return 0


if __name__ == "__main__":
    sys.exit(main())
