"""Carry the beam 50 cm in formation and read the follower's wrist wrench as numpy arrays.

    .venv/bin/python examples/carry_wrench.py [--lcm-url URL] [--out FILE]

The executive's defaults (config/*.toml): the team holds a beam. The follower (SRR2K) runs the
velocity law of §3.2.2 on its wrist torque; its T_Z is printed, and plotted with --out.
"""

import argparse

from rcc_supervisor import Team
from rcc_supervisor.figure_style import rover_colour

parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument("--lcm-url", default=None, help="LCM URL for the executive (default: a quiet port)")
parser.add_argument("--out", default=None, metavar="FILE", help="plot the follower's T_Z into this PNG")
args = parser.parse_args()

with Team.start(args.lcm_url, scenario=None, seed=7) as team:
    result = team.drive(0.50)
    wrench = team.wrench("srr2k")             # samples at the F/T rate, wrist frame

torque_z = wrench.torque_nm[:, 2]
print(f"drive: srr {result.srr_achieved_m:.4f} m, srr2k {result.srr2k_achieved_m:.4f} m in {result.duration_s:.2f} s")
print(f"wrench: {torque_z.size} samples over {wrench.time_s[-1] - wrench.time_s[0]:.2f} s, "
      f"T_Z {torque_z.mean():+.3f} +- {torque_z.std():.3f} N·m, max |T_Z| {abs(torque_z).max():.3f} N·m")
if args.out:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6, 3), layout="constrained")
    ax.plot(wrench.time_s, torque_z, lw=0.8, color=rover_colour("srr2k"))
    ax.set(xlabel="simulated time (s)", ylabel="SRR2K wrist T_Z (N·m)", title="Follower torque, 50 cm carry")
    fig.savefig(args.out, dpi=120)
    print(f"wrote {args.out}")
