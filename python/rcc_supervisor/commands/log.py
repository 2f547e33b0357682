"""`rcc log summary FILE`, `rcc log plot FILE` and `rcc log export FILE --out OUT.mcap`: read an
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
from ..log_gaps import find_gaps, gap_lines
from ..log_series import RoverSeries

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
    sim_first, sim_last = {}, {}
    results = []
    for channel, message, stamp in read_log(path):
        events.append((channel, message))
        counts[channel] += 1
        first.setdefault(channel, stamp)
        last[channel] = stamp
        utime = getattr(message, "utime", None)
        if isinstance(utime, int) and utime > 0:
            sim_first.setdefault(channel, utime)
            sim_last[channel] = utime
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
             "rates per second of simulated time (the messages' utime; '-': no simulated time) and of "
             "the logger's wall clock", "",
             f"{'channel':<26} {'count':>8} {'sim Hz':>8} {'wall Hz':>8} {'undecoded':>9} {'missing':>8}"]
    for channel in sorted(counts):
        span = (last[channel] - first[channel]) * 1e-6
        rate = (counts[channel] - 1) / span if span > 0 else 0.0
        sim_span = (sim_last.get(channel, 0) - sim_first.get(channel, 0)) * 1e-6
        sim_rate = f"{(counts[channel] - 1) / sim_span:8.1f}" if sim_span > 0 else f"{'-':>8}"
        missing = f"{gaps[channel].missing:8d}" if channel in gaps else f"{'-':>8}"
        line = f"{channel:<26} {counts[channel]:8d} {sim_rate} {rate:8.1f} {undecoded[channel]:9d} {missing}"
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
    from .. import figure_style as style

    plt = style.pyplot()
    series = RoverSeries()
    events = []
    for channel, message, _stamp in read_log(path):
        events.append((channel, message))
        series.add(message)
    series.break_at_gaps(find_gaps(events))
    wrench, velocity = series.wrench, series.velocity
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    paths = []
    figure, (top, bottom) = plt.subplots(2, 1, figsize=(10, 6), sharex=True, layout="constrained")
    for rover, (t, tz, fy) in wrench.items():
        top.plot(t, tz, linewidth=0.6, color=style.rover_colour(rover), label=style.ROVER_LABELS[rover])
        bottom.plot(t, fy, linewidth=0.6, color=style.rover_colour(rover), label=style.ROVER_LABELS[rover])
    top.set_ylabel("wrist T_Z (N·m)")
    bottom.set_ylabel("wrist F_Y (N)")
    bottom.set_xlabel("simulated time (s)")
    for axes in (top, bottom):
        axes.grid(True, alpha=0.3)
    figure.legend(handles=top.get_legend_handles_labels()[0], loc="outside right upper", frameon=False, title="rover")
    top.set_title(f"wrist wrench, {Path(path).name}")
    paths.append(style.save(plt, figure, out / "wrench.png"))
    figure, axes = plt.subplots(figsize=(10, 4), layout="constrained")
    for rover, (t, vc, va) in velocity.items():
        colour, label = style.rover_colour(rover), style.ROVER_LABELS[rover]
        axes.plot(t, vc, linewidth=0.9, color=colour, label=f"{label} commanded")
        axes.plot(t, va, ":", linewidth=0.9, color=colour, label=f"{label} odometry")
    axes.set_ylabel("velocity along the motion (cm/s)")
    axes.set_xlabel("simulated time (s)")
    axes.set_title(f"velocity, commanded and odometry, {Path(path).name}")
    axes.grid(True, alpha=0.3)
    figure.legend(loc="outside right upper", frameon=False)
    paths.append(style.save(plt, figure, out / "velocity.png"))
    return paths


def export(path: str, out: str) -> int:
    from ..viewers.mcap_export import export_mcap
    from ..viewers.run_log import RunLog

    log = RunLog.load(path)
    counts = export_mcap(log, Path(out))
    raw = sum(n for topic, n in counts.items() if not topic.startswith("/"))
    channels = sum(1 for topic in counts if not topic.startswith("/"))
    left_out = len(log.channels) - channels
    print(f"wrote {out}: {len(counts)} topics, {raw} LCM messages on {channels} channels "
          + (f"({left_out} self-test channel(s) left out) " if left_out else "") +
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
            return export(args.file, args.out)
        else:
            for path in plot(args.file, args.out_dir):
                print(f"wrote {path}")
    except LogError as error:
        print(f"rcc log: {error}", file=sys.stderr)
        return 2
    except (OSError, ValueError) as error:
        print(f"rcc log: {args.file}: not a readable LCM log ({error})", file=sys.stderr)
        return 2
    return 0
