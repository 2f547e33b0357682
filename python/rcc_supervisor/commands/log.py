"""`rcc log summary FILE`, `rcc log plot FILE` and `rcc log export FILE --mcap OUT`: read an
lcm-logger log with the generated types; print per-channel counts, the gaps (messages the log
lacks, by the messages' own counters: rcc_supervisor.log_gaps) and the motion results; plot
wrench and velocity against simulated time, with a break in each line where the log has a gap;
or export every channel to MCAP for Foxglove (rcc_supervisor.viewers.mcap_export).
A missing or malformed log is an error naming the file (exit 2), never a traceback."""

from __future__ import annotations

import collections
import sys
from pathlib import Path

import lcm

import rcc

from ..lcm_decode import decode
from ..log_gaps import break_indices, find_gaps, gap_lines

KIND_NAMES = {getattr(rcc.command_t, n): n[5:].lower() for n in dir(rcc.command_t) if n.startswith("KIND_")}
STATUS_NAMES = {getattr(rcc.motion_result_t, n): n[7:].lower() for n in dir(rcc.motion_result_t)
                if n.startswith("STATUS_")}


def read_log(path: str):
    """(channel, decoded message or None, timestamp µs) for every event of the log."""
    for event in lcm.EventLog(path, "r"):
        yield event.channel, decode(event.channel, event.data), event.timestamp


def summary(path: str) -> str:
    events = []
    counts = collections.Counter()
    samples = collections.Counter()
    undecoded = collections.Counter()
    first, last = {}, {}
    results = []
    for channel, message, stamp in read_log(path):
        events.append((channel, message))
        counts[channel] += 1
        first.setdefault(channel, stamp)
        last[channel] = stamp
        if message is None:
            undecoded[channel] += 1
        elif isinstance(message, rcc.wrench_t):
            samples[channel] += message.n_samples
        elif isinstance(message, rcc.motion_result_t):
            results.append(message)
    if not counts:
        from ..viewers.run_log import LogError

        raise LogError(f"{path}: the log holds no events (not an lcm-logger log?)")
    gaps = find_gaps(events)
    lines = [f"{path}: {sum(counts.values())} events on {len(counts)} channels", "",
             f"{'channel':<26} {'count':>8} {'wall Hz':>8} {'undecoded':>9} {'missing':>8}"]
    for channel in sorted(counts):
        span = (last[channel] - first[channel]) * 1e-6
        rate = (counts[channel] - 1) / span if span > 0 else 0.0
        missing = f"{gaps[channel].missing:8d}" if channel in gaps else f"{'-':>8}"
        line = f"{channel:<26} {counts[channel]:8d} {rate:8.1f} {undecoded[channel]:9d} {missing}"
        if samples[channel]:
            line += f"  ({samples[channel]} F/T samples)"
        lines.append(line)
    problems = gap_lines(gaps)
    lines += ["", "gaps (by the messages' counters; '-': no counter): " + ("none" if not problems else "")]
    lines += [f"  {line}" for line in problems]
    lines += ["", f"motion results ({len(results)}):"]
    for r in results:
        kind = KIND_NAMES.get(r.kind, str(r.kind))
        status = STATUS_NAMES.get(r.status, str(r.status))
        line = (f"  seq {r.seq:>4} {kind:<18} {status:<8} {r.duration_s:7.1f} s  "
                f"srr {r.srr_achieved_m * 100:7.2f} cm  srr2k {r.srr2k_achieved_m * 100:7.2f} cm")
        if r.stats_ticks[1] > 0:
            line += (f"  follower T_Z {r.torque_z_mean_nm[1]:+.2f}±{r.torque_z_std_nm[1]:.2f} N·m"
                     f"  F_Y {r.force_y_mean_n[1]:+.2f}±{r.force_y_std_n[1]:.2f} N")
        if r.reason:
            line += f"  ({r.reason})"
        lines.append(line)
    return "\n".join(lines)


def plot(path: str, out_dir: str) -> list[Path]:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    wrench = {"srr": ([], [], []), "srr2k": ([], [], [])}
    velocity = {"srr": ([], [], []), "srr2k": ([], [], [])}
    events = []
    for channel, message, _stamp in read_log(path):
        events.append((channel, message))
        if isinstance(message, rcc.wrench_t) and message.rover in wrench:
            t, tz, fy = wrench[message.rover]
            for i in range(message.n_samples):
                t.append(message.sample_utime[i] * 1e-6)
                tz.append(message.torque_nm[i][2])
                fy.append(message.force_n[i][1])
        elif isinstance(message, rcc.rover_status_t) and message.rover in velocity:
            t, vc, va = velocity[message.rover]
            t.append(message.utime * 1e-6)
            vc.append(message.commanded_velocity_mps * 100)
            va.append(message.actual_velocity_mps * 100)
    gaps = find_gaps(events)
    channel_of = {"srr": "SRR", "srr2k": "SRR2K"}
    for rover, series in wrench.items():
        _break_lines(series, gaps.get(f"RCC_WRENCH_{channel_of[rover]}"))
    for rover, series in velocity.items():
        _break_lines(series, gaps.get(f"RCC_ROVER_STATUS_{channel_of[rover]}"))
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    paths = []
    figure, (top, bottom) = plt.subplots(2, 1, figsize=(10, 6), sharex=True)
    for rover, (t, tz, fy) in wrench.items():
        top.plot(t, tz, linewidth=0.6, label=rover)
        bottom.plot(t, fy, linewidth=0.6, label=rover)
    top.set_ylabel("T_Z (N·m)")
    bottom.set_ylabel("F_Y (N)")
    bottom.set_xlabel("simulated time (s)")
    for axes in (top, bottom):
        axes.grid(True, alpha=0.3)
        axes.legend()
    figure.suptitle(f"wrist wrench, {Path(path).name}")
    figure.tight_layout()
    paths.append(out / "wrench.png")
    figure.savefig(paths[-1], dpi=110)
    plt.close(figure)
    figure, axes = plt.subplots(figsize=(10, 4))
    for rover, (t, vc, va) in velocity.items():
        axes.plot(t, vc, linewidth=0.9, label=f"{rover} commanded")
        axes.plot(t, va, ":", linewidth=0.9, label=f"{rover} odometry")
    axes.set_ylabel("velocity along the motion (cm/s)")
    axes.set_xlabel("simulated time (s)")
    axes.grid(True, alpha=0.3)
    axes.legend()
    figure.tight_layout()
    paths.append(out / "velocity.png")
    figure.savefig(paths[-1], dpi=110)
    plt.close(figure)
    return paths


def _break_lines(series: tuple[list, ...], gap_report) -> None:
    """Inserts a NaN after every sample that a gap follows, so matplotlib breaks the line there."""
    t = series[0]
    for i in reversed(break_indices([round(x * 1e6) for x in t], gap_report)):
        for column in series:
            column.insert(i + 1, float("nan"))


def export(path: str, out: str) -> int:
    from ..viewers.mcap_export import export_mcap
    from ..viewers.run_log import RunLog

    log = RunLog.load(path)
    counts = export_mcap(log, Path(out))
    raw = sum(n for topic, n in counts.items() if not topic.startswith("/"))
    print(f"wrote {out}: {len(counts)} topics, {raw} LCM messages on {len(log.channels)} channels "
          f"(+ {sum(counts.values()) - raw} derived: scene, transforms, images, plots, decisions); "
          f"configuration from {log.config_source}")
    print(f"wrote {Path(out).with_suffix('.layout.json')} (Foxglove: Layouts -> Import from file)")
    return 0


def main(args) -> int:
    from ..viewers.run_log import LogError

    if not Path(args.file).is_file():
        print(f"rcc log: {args.file}: no such file", file=sys.stderr)
        return 2
    try:
        if args.log_command == "summary":
            print(summary(args.file))
        elif args.log_command == "export":
            return export(args.file, args.mcap)
        else:
            for path in plot(args.file, args.out):
                print(f"wrote {path}")
    except LogError as error:
        print(f"rcc log: {error}", file=sys.stderr)
        return 2
    except (OSError, ValueError) as error:
        print(f"rcc log: {args.file}: not a readable LCM log ({error})", file=sys.stderr)
        return 2
    return 0
