"""The supervisor's half of test_two_hosts.py, run in its own network namespace: set roles, an
observation of the structure and a 5 cm drive through the executive on the other "host", while
an attacker on a third forges answers; prints what it took and dropped as one JSON line."""

from __future__ import annotations

import json
import sys
import time

import rcc
from rcc_supervisor import _channels as channels
from rcc_supervisor.executive_link import ExecutiveLink
from rcc_supervisor.mission.team_client import TeamClient
from rcc_supervisor.mission.truth import TruthMonitor

Cmd = rcc.command_t
VALUES = {"alignment": {"observe_repeats": 2}, "mission": {"leader_delay_s": 0.5},
          "control": {"drive": {"base_speed_cmps": 2.4}, "crab": {"base_speed_cmps": 1.5}}}


def main(url: str) -> int:
    link = ExecutiveLink(url, heartbeat_period_s=0.1)
    link.self_test()
    truth = TruthMonitor(link.lc, link.inbox)  # before the hello: the attacker answers it too
    link.wait_for_executive(60.0)
    link.start_heartbeat()
    statuses = []
    link.subscribe(channels.RCC_LOOP_STATUS, lambda c, d: statuses.append(
        link.inbox.open(c, rcc.loop_status_t, d, fresh=True)))
    client = TeamClient.from_settings(link, VALUES)
    client.set_leader("srr")
    _views, raw = client.observe("structure")
    client.motion(Cmd.KIND_DRIVE, "drive 5 cm", distance_m=0.05)
    link.spin(1.0)  # the attacker's last forgeries, a loop status after them
    time.sleep(0.3)
    link.spin(0.5)
    status = next(s for s in reversed(statuses) if s is not None)
    latest = truth.latest
    dropped = link.inbox.summary()
    print(json.dumps({
        "observed_range_m": {rover: o.range_x_m for rover, o in raw.items()},
        "forged_taken": int(link.last_executive_utime >= 10**13)
        + int(latest is not None and "beam9/free" in latest.body_names),
        "dropped": dropped,
        "unmatched_acks": link.counters.unmatched_acks,
        "executive_auth_rejected": status.auth_rejected,
    }))
    client.close()
    link.stop_heartbeat()
    link.close()
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1]))
