"""Drive the team 10 cm, crab 5 cm, turn 2 degrees and look at the stored beams, from Python.

    .venv/bin/python examples/drive_crab_turn.py [--lcm-url URL]

Starts an rcc-executive of its own in the mission's scenario (the team in front of the storage,
no beam held) and stops it at the end of the `with`.
"""

import argparse
import math

from rcc_supervisor import Team

parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument("--lcm-url", default=None, help="LCM URL for the executive (default: a quiet port)")
args = parser.parse_args()

with Team.start(args.lcm_url, seed=7) as team:
    drive = team.drive(0.10)                  # m, forward
    crab = team.crab(0.05)                    # m, to the left
    turn = team.turn(math.radians(2.0))       # counter-clockwise
    views = team.observe("storage")
    speed = team.status("srr")["actual_velocity_mps"]

print(f"drive: srr {drive.srr_achieved_m:.4f} m, srr2k {drive.srr2k_achieved_m:.4f} m in {drive.duration_s:.2f} s")
print(f"crab: srr {crab.srr_achieved_m:.4f} m, srr2k {crab.srr2k_achieved_m:.4f} m in {crab.duration_s:.2f} s")
print(f"turn: {math.degrees(turn.achieved_angle_rad):.3f} deg in {turn.duration_s:.2f} s")
for rover, view in views.items():
    print(f"observe {rover}: valid {view.valid}, range {view.range_x_m:.4f} m, lateral {view.lateral_y_m:+.4f} m")
print(f"status: {speed.size} srr ticks, top speed {abs(speed).max():.4f} m/s")
