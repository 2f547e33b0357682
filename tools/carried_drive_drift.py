#!/usr/bin/env python3
"""How the two wrists' T_Z drift in a long carried drive under velocity control, per world seed.

Law: in a team drive the follower holds its own T_Z at its reference by its speed (Eq. 4); the
leader's T_Z is the twist between its chassis and the beam. With the follower holding its own
twist, the leader's follows the difference of the two chassis' headings (120 N·m/rad of wrist
twist: 4 N·m, the stop, is 1.9°), and nothing in the drive law steers either rover. On the
default world's soft side slip the headings drift apart under the held beam; this
measures how far, through the real executive (fast mode): per world seed, the world reset with
the beam held, the formation references captured, one controlled drive of --distance-m (6.52 m:
the mission's transport) with the mission's leader delay. It prints per seed the outcome, both
wrists' T_Z mean and σ over the steady window, and each chassis' heading change (SIM_TRUTH).

    .venv/bin/python tools/carried_drive_drift.py --lcm-url 'udpm://239.255.76.67:7910?ttl=0'
    .venv/bin/python tools/carried_drive_drift.py --config config/scenarios/quickstep_world.toml ...
"""

from __future__ import annotations

import math
import statistics
import sys

import executive_tool


def one_drive(link, rcc, seed: int, distance_m: float, leader_delay_s: float) -> dict:
    from rcc_supervisor.experiments.beam_carry import execute  # noqa: PLC0415
    from rcc_supervisor.experiments.formation_trials import reset_and_capture  # noqa: PLC0415
    from rcc_supervisor.viewers.scene import yaw_of  # noqa: PLC0415

    cmd, result_t = rcc.command_t, rcc.motion_result_t
    reset_and_capture(link, seed)
    truths = []
    subscription = link.lc.subscribe("SIM_TRUTH", lambda _c, d: truths.append(rcc.sim_truth_t.decode(d)))
    subscription.set_queue_capacity(100000)
    result = execute(link, cmd.KIND_DRIVE, 1800.0, distance_m=distance_m, velocity_control=True,
                     leader_delay_s=leader_delay_s)
    link.spin(0.2)
    link.lc.unsubscribe(subscription)
    first, last = truths[0], truths[-1]
    index = {name: i for i, name in enumerate(first.body_names)}
    turned = {r: math.degrees(yaw_of(last.quaternion_wxyz[index[f"{r}/chassis"]])
                              - yaw_of(first.quaternion_wxyz[index[f"{r}/chassis"]]))
              for r in ("srr", "srr2k")}
    return {"seed": seed, "done": result.status == result_t.STATUS_DONE, "tripped": result.first_tripped_rover,
            "reason": result.reason, "achieved_m": result.srr_achieved_m,
            "mean_nm": tuple(result.torque_z_mean_nm), "std_nm": tuple(result.torque_z_std_nm), "turned_deg": turned}


def main() -> int:
    parser = executive_tool.parser(__doc__)
    parser.add_argument("--seeds", type=int, default=20, help="world seeds 1..N (default 20)")
    parser.add_argument("--distance-m", type=float, default=6.52, help="the drive (default: the mission's transport)")
    parser.add_argument("--leader-delay-s", type=float, default=0.5, help="default: mission.leader_delay_s")
    args = parser.parse_args()
    import rcc  # noqa: PLC0415

    files = executive_tool.config_files(args)
    rows = []
    with executive_tool.session(args) as session:
        print(f"controlled drive {args.distance_m:.2f} m, leader delay {args.leader_delay_s:.1f} s, "
              f"config {files or 'default'}; T_Z mean ± σ (N·m) srr / srr2k, chassis heading change (deg)")
        for seed in range(1, args.seeds + 1):
            row = one_drive(session.link, rcc, seed, args.distance_m, args.leader_delay_s)
            rows.append(row)
            outcome = "done" if row["done"] else f"stopped ({row['tripped'] or '-'} tripped first)"
            print(f"  seed {seed:3d}: {outcome:28s} T_Z {row['mean_nm'][0]:+.2f} ± {row['std_nm'][0]:.2f} / "
                  f"{row['mean_nm'][1]:+.2f} ± {row['std_nm'][1]:.2f}; heading srr {row['turned_deg']['srr']:+.2f}, "
                  f"srr2k {row['turned_deg']['srr2k']:+.2f}, apart {row['turned_deg']['srr'] - row['turned_deg']['srr2k']:+.2f}",
                  flush=True)
    stopped = [r for r in rows if not r["done"]]
    apart = [abs(r["turned_deg"]["srr"] - r["turned_deg"]["srr2k"]) for r in rows]
    print(f"stopped {len(stopped)} of {len(rows)} ({', '.join(str(r['seed']) for r in stopped) or 'none'}); "
          f"headings apart at the end: median {statistics.median(apart):.2f}°, largest {max(apart):.2f}°")
    for i, rover in enumerate(("srr", "srr2k")):
        means = [abs(r["mean_nm"][i]) for r in rows]
        sigmas = [r["std_nm"][i] for r in rows]
        print(f"  {rover:5s} T_Z |mean| median {statistics.median(means):.2f}, largest {max(means):.2f}; "
              f"σ median {statistics.median(sigmas):.2f}, largest {max(sigmas):.2f} N·m")
    return 0


if __name__ == "__main__":
    sys.exit(main())
