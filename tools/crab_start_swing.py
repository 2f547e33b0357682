#!/usr/bin/env python3
"""The follower's and the leader's F_Y swing as a carried crab starts, per Table II world.

Law: a crab steers every wheel to 90° before it rolls (cpp/executive/src/rover_stack.cc: the
wheels roll only once steered, and the follower's law waits for them). With the beam held, the
steering turns each wheel about its contact patch, which pushes the chassis sideways against the
wrist's slide, and the slide's F_Y carries it. This measures that through the real executive
(fast mode), in Table II's worlds (`beam_carry.world_of`: the campaign's draw for --seed, row by
row): the world reset with its formation error, one controlled crab of ±80 cm with the paper's
2 s leader delay, and every raw 200 Hz F_Y of both wrists (RCC_WRENCH_*). Per crab it prints the
largest |F_Y − F_Y0| in the first --window-s after the crab command (F_Y0: each rover's reference
of Eq. 6, from its first status tick of the crab; the delay and the steering included) and over
the rest of the crab, both against the 44.6 N stop (safety.max_force_y_n).

    .venv/bin/python tools/crab_start_swing.py --lcm-url 'udpm://239.255.76.67:7930?ttl=0' --runs 4
"""

from __future__ import annotations

import sys
from pathlib import Path

import executive_tool

ROOT = Path(__file__).resolve().parents[1]
ROVERS = ("srr", "srr2k")


def one_crab(link, rcc, beam_carry, world, distance_cm: int, window_s: float) -> dict:
    cmd, result_t = rcc.command_t, rcc.motion_result_t
    reset = beam_carry.execute(link, cmd.KIND_RESET_WORLD, 60.0, world_seed=world.seed,
                               formation_error_x_m=world.formation_error_x_m,
                               formation_error_y_m=world.formation_error_y_m)
    if reset.status != result_t.STATUS_DONE:
        raise RuntimeError(f"world seed {world.seed}: reset failed: {reset.reason}")
    link.spin(0.2)
    samples = {r: [] for r in ROVERS}  # (time_s, F_Y) of every raw sample

    def on_wrench(_channel, data):
        message = rcc.wrench_t.decode(data)
        if message.rover in samples:
            samples[message.rover].extend((message.sample_utime[i] * 1e-6, message.force_n[i][1])
                                          for i in range(message.n_samples))

    references = {}  # rover -> F_Y0 of its first status tick in the crab

    def on_status(_channel, data):
        message = rcc.rover_status_t.decode(data)
        references.setdefault(message.rover, message.reference_force_y_n)

    subscription = link.lc.subscribe("RCC_WRENCH_SRR.*", on_wrench)
    subscription.set_queue_capacity(100000)
    status_subscription = link.lc.subscribe("RCC_ROVER_STATUS_SRR.*", on_status)
    result = beam_carry.execute(link, cmd.KIND_CRAB, 1800.0, distance_m=distance_cm / 100.0,
                                velocity_control=True, leader_delay_s=2.0)
    link.spin(0.2)
    link.lc.unsubscribe(subscription)
    link.lc.unsubscribe(status_subscription)
    row = {"seed": world.seed, "distance_cm": distance_cm, "done": result.status == result_t.STATUS_DONE}
    for rover in ROVERS:
        crab = sorted(samples[rover])
        if len(crab) < 40 or rover not in references:
            raise RuntimeError(f"world seed {world.seed}: {rover}: {len(crab)} F/T samples and "
                               f"{'a' if rover in references else 'no'} status tick in the crab: are "
                               "RCC_WRENCH_* and RCC_ROVER_STATUS_* published?")
        f_y0 = references[rover]
        t0 = crab[0][0]
        early = [abs(f - f_y0) for t, f in crab if t - t0 < window_s]
        late = [abs(f - f_y0) for t, f in crab if t - t0 >= window_s]
        row[rover] = (max(early), max(late) if late else float("nan"))
    return row


def main() -> int:
    parser = executive_tool.parser(__doc__)
    parser.add_argument("--seed", type=int, default=90210, help="the campaign seed whose Table II worlds are used")
    parser.add_argument("--runs", type=int, default=4, help="worlds per distance (default 4)")
    parser.add_argument("--window-s", type=float, default=6.0, help="the crab's start: seconds after the command")
    args = parser.parse_args()
    import rcc  # noqa: PLC0415
    from rcc_supervisor import _core  # noqa: PLC0415
    from rcc_supervisor.experiments import beam_carry  # noqa: PLC0415

    files = executive_tool.config_files(args)
    stop_n = _core.load_config([str(ROOT / "config" / "rcc.toml"), *files]).safety.max_force_y_n
    rows = []
    with executive_tool.session(args) as session:
        print(f"controlled crabs, 2 s leader delay, config {files or 'default'}; largest |F_Y - F_Y0| (N) "
              f"in the first {args.window_s:.0f} s / after, srr and srr2k; the stop is {stop_n:.1f} N")
        for distance_cm in beam_carry.TABLE_II.distances_cm:
            for repetition in range(args.runs):
                world = beam_carry.world_of(args.seed, beam_carry.TABLE_II, distance_cm, repetition)
                row = one_crab(session.link, rcc, beam_carry, world, distance_cm, args.window_s)
                rows.append(row)
                print(f"  {distance_cm:+4d} cm, world seed {row['seed']}: {'done' if row['done'] else 'stopped'}; "
                      + "; ".join(f"{r} {row[r][0]:.1f} / {row[r][1]:.1f}" for r in ROVERS), flush=True)
    early = max(max(row[r][0] for r in ROVERS) for row in rows)
    late = max(max(row[r][1] for r in ROVERS) for row in rows)
    print(f"largest in the first {args.window_s:.0f} s: {early:.1f} N ({100 * early / stop_n:.0f} % of the stop); "
          f"after: {late:.1f} N; stopped {sum(not r['done'] for r in rows)} of {len(rows)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
