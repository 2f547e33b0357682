"""The single-beam mission one step at a time, then its outcome, from Python.

    .venv/bin/python examples/mission_steps.py [--lcm-url URL]

The same steps as `rcc run` (storage alignment, grasp, transport, alignment phases 1 and 2,
placement, the vision check, departure), each called on its own.
"""

import argparse

from rcc_supervisor import STEPS, Team

parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument("--lcm-url", default=None, help="LCM URL for the executive (default: a quiet port)")
args = parser.parse_args()

with Team.start(args.lcm_url, seed=7, progress=print) as team:
    for step in STEPS:
        team.step(step)
        print(f"step {step}: done at {team.time_s:.1f} s simulated")
    trips = team.status("srr2k")["tripped"].sum()
print(f"mission: all {len(STEPS)} steps done; SRR2K ticks tripped: {trips}")
