#!/usr/bin/env python3
"""The mission (`rcc run`) clean, then under a junk flood (tools/lcm_flood.py pinned to one CPU),
on the same seed and port; prints one JSON document: each run's outcome, decisions, wall time and
CPU seconds (the mission's process tree: supervisor, executive, logger), the flooder's packets,
rate and CPU seconds, the supervisor's drops per channel (summary.json `dropped`), the
executive's counts (malformed_dropped, auth_rejected, receive_overruns of its last loop status
in the run's log) and how many REASON_MALFORMED acks it sent (none: junk is not answered).

    .venv/bin/python tools/flood_mission.py --lcm-port 36000 --rate 50000 --payload garbage --cpu 1
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import threading
import time
from pathlib import Path

import lcm

import rcc

FLOOD = Path(__file__).with_name("lcm_flood.py")


def _wait(process: subprocess.Popen) -> tuple[int, float]:
    """Exit code and CPU seconds (user + system, its waited-for children included)."""
    _pid, status, usage = os.wait4(process.pid, 0)
    process.returncode = os.waitstatus_to_exitcode(status)
    return process.returncode, usage.ru_utime + usage.ru_stime


def thread_schedstat(pid: int) -> dict[int, tuple[str, int, int]]:
    """Each thread of `pid`: its name, and the nanoseconds it ran and waited runnable for a CPU
    (/proc/PID/task/TID/schedstat: the scheduler's run time, run-queue wait, time slices)."""
    threads = {}
    try:
        tids = os.listdir(f"/proc/{pid}/task")
    except OSError:
        return threads
    for tid in tids:
        try:
            ran_ns, waited_ns, _slices = Path(f"/proc/{pid}/task/{tid}/schedstat").read_text().split()
            name = Path(f"/proc/{pid}/task/{tid}/comm").read_text().strip()
        except (OSError, ValueError):
            continue
        threads[int(tid)] = (name, int(ran_ns), int(waited_ns))
    return threads


class CpuSplit:
    """CPU seconds per process name of a process tree (/proc/PID/stat, sampled every 0.2 s until
    stop(): a process's last sample before it exits), and per thread of the executive and the
    supervisor the seconds it ran and the seconds it stood runnable without a CPU."""

    WATCHED = ("rcc-executive", "python", "python3", "python3.11", "rcc")

    def __init__(self, root_pid: int):
        self.root = root_pid
        self.seen: dict[int, tuple[str, float]] = {}
        self.threads: dict[tuple[int, int], tuple[str, str, int, int]] = {}
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._run, daemon=True)
        self._thread.start()

    @staticmethod
    def _stat(pid: int) -> tuple[str, int, float] | None:
        try:
            text = Path(f"/proc/{pid}/stat").read_text()
        except OSError:
            return None
        name = text[text.index("(") + 1:text.rindex(")")]
        fields = text[text.rindex(")") + 2:].split()
        ticks = os.sysconf("SC_CLK_TCK")
        return name, int(fields[1]), (int(fields[11]) + int(fields[12])) / ticks

    def _run(self) -> None:
        while not self._stop.wait(0.2):
            parents = {}
            for entry in os.listdir("/proc"):
                if entry.isdigit() and (stat := self._stat(int(entry))) is not None:
                    parents[int(entry)] = stat
            for pid, (name, _ppid, cpu) in parents.items():
                up = pid
                while up in parents and up != self.root:
                    up = parents[up][1]
                if up == self.root:
                    self.seen[pid] = (name, cpu)
                    if name in self.WATCHED:
                        for tid, (thread, ran, waited) in thread_schedstat(pid).items():
                            self.threads[(pid, tid)] = (name, thread, ran, waited)

    def stop(self) -> dict[str, float]:
        self._stop.set()
        self._thread.join()
        split: dict[str, float] = {}
        for name, cpu in self.seen.values():
            split[name] = round(split.get(name, 0.0) + cpu, 2)
        return split

    def thread_times(self) -> list[dict]:
        """The watched threads that ran at least 0.05 s, busiest first: process, thread, run and
        run-queue wait seconds."""
        rows = [{"process": process, "thread": thread, "ran_s": round(ran / 1e9, 3),
                 "runnable_waiting_s": round(waited / 1e9, 3)}
                for process, thread, ran, waited in self.threads.values() if ran >= 5e7]
        return sorted(rows, key=lambda row: -row["ran_s"])


def executive_counts(log_path: Path) -> dict:
    """The last RCC_LOOP_STATUS in the log and the acks that answered junk (REASON_MALFORMED)."""
    last, malformed_acks = None, 0
    log = lcm.EventLog(str(log_path), "r")
    for event in log:
        if event.channel == "RCC_LOOP_STATUS":
            try:
                last = rcc.loop_status_t.decode(event.data)
            except Exception:
                continue  # junk logged on the channel
        elif event.channel == "RCC_COMMAND_ACK":
            try:
                ack = rcc.command_ack_t.decode(event.data)
            except Exception:
                continue
            malformed_acks += ack.reason_code == rcc.command_ack_t.REASON_MALFORMED
    log.close()
    counts = {"malformed_acks_sent": malformed_acks}
    if last is not None:
        counts.update(malformed_dropped=last.malformed_dropped, auth_rejected=last.auth_rejected,
                      unauthenticated_unanswered=last.unauthenticated_unanswered,
                      receive_overruns=last.receive_overruns)
    return counts


def mission(url: str, folder: Path, flood: list[str] | None, overrides: list[str] | None = None) -> dict:
    flooder = subprocess.Popen([sys.executable, str(FLOOD), "--lcm-url", url, *flood],
                               stdout=subprocess.PIPE, text=True) if flood else None
    if flooder is not None:
        try:
            flooder.wait(timeout=0.3)  # a flooder that refuses its arguments exits at once
        except subprocess.TimeoutExpired:
            pass
        else:
            sys.exit(f"flood_mission: the flooder exited at once with {flooder.returncode} (its message above)")
    start = time.monotonic()
    run = subprocess.Popen([sys.executable, "-m", "rcc_supervisor.cli", "run", "--lcm-url", url,
                            "--runs-dir", str(folder),
                            *[arg for item in overrides or [] for arg in ("--set", item)]],
                           stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    split = CpuSplit(run.pid)
    output = run.stdout.read()
    run.stdout.close()
    code, cpu_s = _wait(run)
    wall_s = time.monotonic() - start
    figures = {"exit_code": code, "wall_s": round(wall_s, 2), "mission_cpu_s": round(cpu_s, 2),
               "cpu_s_by_process": split.stop(), "threads": split.thread_times()}
    if flooder is not None:
        flooder.terminate()
        flooder_out = flooder.stdout.read()
        flooder.stdout.close()
        _code, flooder_cpu = _wait(flooder)
        figures["flooder_cpu_s"] = round(flooder_cpu, 2)
        figures["flooder"] = json.loads(flooder_out) if flooder_out.strip() else None
    summaries = sorted(folder.glob("*/summary.json"))
    if not summaries:
        figures["output"] = output[-2000:]
        return figures
    summary = json.loads(summaries[-1].read_text())
    figures["warnings"] = [line for line in output.splitlines() if "warning" in line.lower()]
    figures.update(outcome=summary["outcome"], reason=summary["reason"], seated=summary["seated"],
                   seated_by_truth=summary.get("seated_by_truth"), mission_wall_s=summary["wall_s"],
                   decisions=summary.get("decisions"), dropped=summary.get("dropped"),
                   resends=summary.get("resends"))
    logs = sorted(summaries[-1].parent.glob("*.lcmlog"))
    if logs:
        figures["executive"] = executive_counts(logs[0])
    return figures


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--lcm-port", type=int, required=True)
    parser.add_argument("--rate", type=float, default=50000.0)
    parser.add_argument("--payload", default="garbage")
    parser.add_argument("--channels", default="subscribed")
    parser.add_argument("--cpu", type=int, default=1)
    parser.add_argument("--out", default=None, help="folder for both runs (default: a temporary one)")
    parser.add_argument("--no-clean", action="store_true", help="the flooded run only")
    parser.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                        help="a config override for both runs (rcc run --set; repeatable)")
    args = parser.parse_args(argv)
    url = f"udpm://239.255.76.67:{args.lcm_port}?ttl=0"
    out = Path(args.out or tempfile.mkdtemp(prefix="rcc-flood-"))
    clean = {} if args.no_clean else mission(url, out / "clean", None, args.set)
    flooded = mission(url, out / "flooded", ["--rate", str(args.rate), "--payload", args.payload,
                                             "--channels", args.channels, "--seconds", "3600",
                                             "--cpu", str(args.cpu)], args.set)
    report = {"clean": clean, "flooded": flooded, "cpus": os.cpu_count(), "overrides": args.set,
              "same_decisions": clean.get("decisions") == flooded.get("decisions")}
    if clean:
        report.update(wall_ratio=round(flooded["wall_s"] / clean["wall_s"], 2),
                      mission_wall_ratio=round(flooded["mission_wall_s"] / clean["mission_wall_s"], 2))
    for run in (clean, flooded):
        run.pop("decisions", None)
    (out / "report.json").write_text(json.dumps(report, indent=1) + "\n")
    print(json.dumps(report, indent=1))
    return 0 if report["same_decisions"] and flooded.get("outcome") == "success" else 1


if __name__ == "__main__":
    sys.exit(main())
