"""`rcc run`: the main job. Starts rcc-executive, finds it over LCM, and runs the mission.

At this stage of the project the executive has no plant yet, so the mission is the handshake:
the supervisor finds the executive, measures the command round trip, takes ownership with a
set-roles command, and checks that a motion command is refused with its reason; later stages
turn this into the full mission without changing the command.
"""

from __future__ import annotations

import statistics
import sys

import rcc

from .. import processes
from ..config import load_config
from ..executive_link import ExecutiveLink, LcmUnavailable, NoExecutive


def main(args) -> int:
    load_config(args.config, args.overrides)  # refuse a bad config before starting anything
    try:
        link = ExecutiveLink(args.lcm_url)
        link.self_test()
    except LcmUnavailable as error:
        print(f"rcc run: {error}", file=sys.stderr)
        return 3
    executive = processes.start_executive(args.lcm_url, args.config, args.overrides)
    try:
        with link:
            try:
                beat = link.wait_for_executive(args.timeout_s)
            except NoExecutive as error:
                print(f"rcc run: {error}", file=sys.stderr)
                return 1
            print(f"supervisor session {link.session_id:#x}: found rcc-executive {beat.version} "
                  f"on {args.lcm_url}")
            link.start_heartbeat()
            round_trips = [link.request(rcc.command_t.KIND_PING).round_trip_s for _ in range(20)]
            print(f"command round trip: median {statistics.median(round_trips) * 1e3:.3f} ms, "
                  f"max {max(round_trips) * 1e3:.3f} ms over {len(round_trips)} pings")
            roles = link.request(rcc.command_t.KIND_SET_ROLES, leader="srr")
            result = link.wait_result(roles, 2.0)
            print(f"set roles: ack accepted={roles.ack.accepted}; result: {result.reason}")
            drive = link.request(rcc.command_t.KIND_DRIVE, distance_m=3.0, velocity_control=True)
            print(f"drive 300 cm: accepted={drive.ack.accepted} ({drive.ack.reason})")
            link.stop_heartbeat()
    finally:
        code = processes.stop_process(executive)
    print(f"rcc-executive exited with code {code}")
    return 0 if code == 0 else 1
