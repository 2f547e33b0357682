"""The supervisor and the executive on two "hosts": network namespaces the test makes itself, one
veth port each on a Linux bridge (tools/netns_team.py), LCM udpm multicast with ttl=1 across it,
an attacker on a third port. The executive answers the supervisor across the bridge; the
attacker's forged commands and answers change nothing; `rcc run` flies the mission across it
with the same decisions as on loopback, and a table1 campaign gives the loopback campaign's rows.
Needs root (network namespaces): skipped otherwise."""

from __future__ import annotations

import json
import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(REPO / "tools"))  # noqa: E402
import netns_team  # noqa: E402

# Each test's namespaces, bridge and subnet are named from its own LCM port, and nothing outside
# them changes, so the tests run beside the rest; none of them compares wall-clock behaviour.
pytestmark = [pytest.mark.integration,
              pytest.mark.skipif(os.geteuid() != 0, reason="network namespaces need root (ip netns add)")]

TOOLS = REPO / "tools"
SUPERVISOR = Path(__file__).with_name("netns_supervisor.py")


@pytest.fixture
def team(lcm_url):
    """Three namespaces on a bridge, names and subnet of this test's own (its LCM port)."""
    port = int(re.search(r":(\d+)\?", lcm_url).group(1))
    made = netns_team.up(netns_team.Team(f"rt{port}", 100 + port % 150))
    try:
        yield made, f"udpm://239.255.76.67:{port}?ttl=1"
    finally:
        netns_team.down(made)


def in_ns(team, host, *command, timeout=120, **kwargs):
    return subprocess.run(team.exec(host, *command), capture_output=True, text=True, timeout=timeout,
                          env=os.environ, **kwargs)


def rcc_executive() -> str:
    from rcc_supervisor import processes

    return processes.find_executive()


def test_the_executive_answers_across_the_bridge_and_the_attacker_changes_nothing(team, tmp_path):
    made, url = team
    log = open(tmp_path / "executive.log", "w")
    executive = subprocess.Popen(made.exec("exe", rcc_executive(), "--lcm-url", url, "--set", "world.start_x_m=3.0"),
                                 stdout=log, stderr=subprocess.STDOUT, env=os.environ)
    stop_file = tmp_path / "stop"
    attacker = subprocess.Popen(made.exec("atk", sys.executable, str(TOOLS / "lcm_attack.py"), url, str(stop_file)),
                                stdout=subprocess.PIPE, text=True, env=os.environ)
    try:
        done = in_ns(made, "sup", sys.executable, str(SUPERVISOR), url)
    finally:
        stop_file.touch()
        attack = json.loads(attacker.communicate(timeout=60)[0] or "{}")
        executive.terminate()
        executive.wait(timeout=10)
        log.close()
    assert done.returncode == 0, done.stdout + done.stderr + (tmp_path / "executive.log").read_text()
    seen = json.loads(done.stdout)
    assert all(2.0 < r < 2.7 for r in seen["observed_range_m"].values()), seen  # the real structure
    assert seen["forged_taken"] == 0 and seen["unmatched_acks"] == 0
    # Every forged answer that crossed the bridge is counted on its channel as forged.
    assert attack["commands_seen"] >= 3, attack
    for channel, sent in attack["forged_answers"].items():
        if channel.startswith("replayed "):
            assert seen["dropped"][channel.split()[1]]["replayed"] >= sent, (channel, seen, attack)
        else:
            assert seen["dropped"][channel]["forged"] == sent, (channel, seen, attack)
    assert seen["executive_auth_rejected"] == attack["forged_commands"] > 0


@pytest.mark.slow
def test_rcc_run_flies_the_mission_across_the_bridge_as_on_loopback(team, tmp_path, mission_run):
    # The loopback run is the suite's shared `rcc run` (conftest.mission_run: the same default
    # mission, seed and configuration), flown once per test run.
    made, url = team
    wrapper = netns_team.executive_wrapper(made, rcc_executive(), tmp_path)
    env = {**os.environ, "RCC_EXECUTIVE": str(wrapper)}
    folder = tmp_path / "bridge"
    done = subprocess.run(["ip", "netns", "exec", made.ns("sup"), sys.executable, "-m", "rcc_supervisor.cli", "run",
                           "--lcm-url", url, "--runs-dir", str(folder)], capture_output=True, text=True, timeout=600,
                          env=env)
    assert done.returncode == 0, done.stdout + done.stderr
    (summary_path,) = folder.glob("*/summary.json")
    runs = {"bridge": json.loads(summary_path.read_text()),
            "loopback": json.loads((mission_run / "summary.json").read_text())}
    for where, summary in runs.items():
        assert summary["outcome"] == "success" and summary["seated"] and summary["seated_by_truth"], where
    assert runs["bridge"]["decisions"] == runs["loopback"]["decisions"]
    assert runs["bridge"]["alignment_error_m"] == runs["loopback"]["alignment_error_m"]


@pytest.mark.slow
def test_a_table1_campaign_across_the_bridge_gives_the_loopback_campaigns_rows(team, tmp_path, port_base):
    from rcc_supervisor.campaign.store import read_table

    made, _url = team
    wrapper = netns_team.executive_wrapper(made, rcc_executive(), tmp_path)

    def campaign(folder, port, ttl, prefix=(), env=None):
        done = subprocess.run([*prefix, sys.executable, "-m", "rcc_supervisor.cli", "campaign", "run", "table1",
                               "--trials", "1", "--seed", "90210", "--workers", "1", "--lcm-ttl", str(ttl),
                               "--lcm-port-base", str(port), "--out-dir", str(folder), "--quiet"],
                              capture_output=True, text=True, timeout=600, env=env or os.environ)
        assert done.returncode == 0, done.stdout + done.stderr
        volatile = {"wall_s", "worker", "attempts", "campaign"}
        return [{k: v for k, v in r.items() if k not in volatile}
                for r in sorted(read_table(folder).to_pylist(), key=lambda r: r["trial"])]

    across = campaign(tmp_path / "bridge", port_base, 1, ("ip", "netns", "exec", made.ns("sup")),
                      {**os.environ, "RCC_EXECUTIVE": str(wrapper)})
    local = campaign(tmp_path / "loopback", port_base + 10, 0)
    assert len(across) == len(local) > 0
    assert all(r["outcome"] in ("ok", "failure") for r in across), [r["reason"] for r in across]
    assert repr(across) == repr(local)  # NaN fields compare equal as text
