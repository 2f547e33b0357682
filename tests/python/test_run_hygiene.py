"""Process hygiene of `rcc run` (commands/run.py, processes.py): the executive and the logger it
starts never outlive it; a lost executive is reported within 1 s and summary.json is written on
every exit path (executive lost, Ctrl-C, an executive that exits at start-up)."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import pytest

pytestmark = pytest.mark.integration


def children(pid: int) -> dict[int, str]:
    """Direct children of `pid`: {pid: command name}."""
    found = {}
    for entry in Path("/proc").iterdir():
        if not entry.name.isdigit():
            continue
        try:
            stat = (entry / "stat").read_text()
        except OSError:
            continue
        name = stat[stat.index("(") + 1:stat.rindex(")")]
        fields = stat[stat.rindex(")") + 2:].split()
        if int(fields[1]) == pid:
            found[int(entry.name)] = name
    return found


def alive(pid: int) -> bool:
    try:
        state = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0]
    except OSError:
        return False
    return state not in ("Z", "X")  # a zombie has exited (its new parent may not reap it at once)


def _as_in_a_terminal() -> None:
    """A foreground command's signals: SIGINT at its default even when this test runs in the
    background of a shell (which starts its jobs with SIGINT ignored, and Python keeps that)."""
    signal.signal(signal.SIGINT, signal.SIG_DFL)


class Run:
    """`rcc run` in a subprocess, its output lines time-stamped as they arrive. The mission is
    paced at 5x real time (over a minute of wall time), so that what a test does "mid-mission"
    happens mid-mission however fast or loaded the machine is."""

    def __init__(self, lcm_url: str, runs_dir: Path, env: dict | None = None):
        self.lines: list[tuple[float, str]] = []
        self.process = subprocess.Popen(
            [sys.executable, "-m", "rcc_supervisor.cli", "run", "--lcm-url", lcm_url, "--images", "none",
             "--realtime", "5", "--runs-dir", str(runs_dir)], stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
            env={**os.environ, "PYTHONUNBUFFERED": "1", **(env or {})}, preexec_fn=_as_in_a_terminal)
        self.reader = threading.Thread(target=self._read, daemon=True)
        self.reader.start()

    def _read(self):
        for line in self.process.stdout:
            self.lines.append((time.monotonic(), line.rstrip()))

    def wait_line(self, text: str, timeout_s: float) -> float:
        deadline = time.monotonic() + timeout_s
        while time.monotonic() < deadline:
            for at, line in list(self.lines):
                if text in line:
                    return at
            time.sleep(0.02)
        raise AssertionError(f"no line with {text!r} in {timeout_s} s:\n" + self.output())

    def output(self) -> str:
        return "\n".join(line for _, line in self.lines)

    def mid_mission(self) -> dict[int, str]:
        self.wait_line("supervisor session", 60.0)
        time.sleep(1.5)
        kids = children(self.process.pid)
        assert sorted(kids.values()) == ["lcm-logger", "rcc-executive"], kids
        return kids

    def finish(self, timeout_s: float = 60.0) -> int:
        code = self.process.wait(timeout=timeout_s)
        self.reader.join(timeout=5)
        return code

    def close(self) -> None:
        self.process.kill()
        self.process.wait()
        self.reader.join(timeout=5)
        self.process.stdout.close()


def summary_of(runs_dir: Path) -> dict:
    (run_dir,) = list(runs_dir.iterdir())
    return json.loads((run_dir / "summary.json").read_text())


def test_killed_supervisor_leaves_no_executive_or_logger(lcm_url, tmp_path):
    run = Run(lcm_url, tmp_path)
    try:
        kids = run.mid_mission()
        run.process.send_signal(signal.SIGKILL)
        run.finish()
        run.close()
        killed_at = time.monotonic()
        while any(alive(pid) for pid in kids) and time.monotonic() - killed_at < 3.0:
            time.sleep(0.05)
        left = {pid: name for pid, name in kids.items() if alive(pid)}
        print(f"children gone {time.monotonic() - killed_at:.2f} s after the kill")
    finally:
        for pid in kids:
            if alive(pid):
                os.kill(pid, signal.SIGKILL)
    assert left == {}, f"still running 3 s after the supervisor was killed: {left}"


@pytest.mark.serial
def test_killed_executive_is_reported_within_1_s_and_summary_written(lcm_url, tmp_path):
    run = Run(lcm_url, tmp_path)
    try:
        kids = run.mid_mission()
        (executive,) = [pid for pid, name in kids.items() if name == "rcc-executive"]
        os.kill(executive, signal.SIGKILL)
        killed_at = time.monotonic()
        reported_at = run.wait_line("executive lost", 5.0)
        code = run.finish()
    finally:
        run.close()
    print(f"'executive lost' {reported_at - killed_at:.3f} s after the kill")
    assert reported_at - killed_at < 1.0
    assert code == 1
    summary = summary_of(tmp_path)
    assert "executive lost" in summary["reason"] and summary["outcome"] != "success"
    assert summary["executive_exit_code"] == -signal.SIGKILL
    assert not any(alive(pid) for pid in kids), "the logger outlived rcc run"


def test_ctrl_c_stops_the_rovers_and_writes_the_summary(lcm_url, tmp_path):
    run = Run(lcm_url, tmp_path)
    try:
        kids = run.mid_mission()
        run.process.send_signal(signal.SIGINT)
        code = run.finish()
    finally:
        run.close()
    assert code == 130, run.output()
    summary = summary_of(tmp_path)
    assert "interrupted by SIGINT" in summary["reason"]
    assert summary["executive_exit_code"] == 0  # it stopped cleanly, after the rovers
    assert "could not confirm the stop" not in run.output()
    assert not any(alive(pid) for pid in kids)


def test_executive_that_exits_at_start_up_is_noticed_at_once(lcm_url, tmp_path):
    broken = tmp_path / "rcc-executive"
    broken.write_text("#!/bin/sh\necho 'rcc-executive: cannot start' >&2\nexit 4\n")
    broken.chmod(0o755)
    runs = tmp_path / "runs"
    started = time.monotonic()
    run = Run(lcm_url, runs, env={"RCC_EXECUTIVE": str(broken)})
    code = run.finish()
    elapsed_s = time.monotonic() - started
    run.close()
    print(f"start-up exit noticed; rcc run ended after {elapsed_s:.2f} s")
    assert code == 1
    assert elapsed_s < 15.0, elapsed_s  # the start-up timeout is 30 s: it did not wait for it
    summary = summary_of(runs)
    assert "exited with code 4 at start-up" in summary["reason"], summary["reason"]
