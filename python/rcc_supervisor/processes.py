"""Starting and stopping rcc-executive and lcm-logger as child processes (for `rcc run`,
experiments, tests).

Children started with `exit_with_parent` never outlive this process, however it ends (SIGKILL
included): the kernel sends them a signal when it dies (prctl PR_SET_PDEATHSIG: SIGTERM to the
executive, which stops the rovers first; SIGINT to lcm-logger, which closes its log), and the
executive also stops when its stdin pipe from this process closes (--exit-with-stdin). They run
in process groups of their own, so that a Ctrl-C at the terminal reaches this process alone, which
stops the rovers, then the executive, then the logger, in that order."""

from __future__ import annotations

import ctypes
import os
import shutil
import signal
import subprocess
import sys
import threading
from pathlib import Path


def find_executive() -> str:
    """Path of rcc-executive: $RCC_EXECUTIVE, else beside this Python (the venv's bin/), else PATH."""
    explicit = os.environ.get("RCC_EXECUTIVE")
    if explicit:
        return explicit
    beside = Path(sys.executable).parent / "rcc-executive"
    if beside.exists():
        return str(beside)
    found = shutil.which("rcc-executive")
    if found:
        return found
    raise FileNotFoundError(
        "rcc-executive not found: not in $RCC_EXECUTIVE, beside "
        f"{sys.executable}, nor on PATH (run `make` to build and install it)")


def find_lcm_tool(name: str) -> str:
    """The real binary of an LCM tool (lcm-logger, lcm-spy, ...) shipped in the lcm wheel, not the
    venv's Python shim: a signal to the shim would not reach the binary it starts (an orphan)."""
    import lcm

    binary = Path(lcm.__file__).resolve().parent.parent / "bin" / name
    if binary.exists():
        return str(binary)
    found = shutil.which(name)
    if found:
        return found
    raise FileNotFoundError(f"{name} not found beside the lcm package ({binary}) nor on PATH")


PR_SET_PDEATHSIG = 1


def _death_signal(sig: int):
    """A preexec_fn: the child gets `sig` when this process dies (Linux prctl). The kernel sends it
    when the *thread* that forked exits, so only the main thread asks for it (a Dask worker's task
    thread may end before its process; there the stdin pipe alone ties the executive to it)."""
    if threading.current_thread() is not threading.main_thread():
        return None

    def set_death_signal() -> None:
        libc = ctypes.CDLL(None, use_errno=True)
        if libc.prctl(PR_SET_PDEATHSIG, int(sig), 0, 0, 0) != 0:
            raise OSError(ctypes.get_errno(), "prctl(PR_SET_PDEATHSIG) failed")
    return set_death_signal


def start_logger(lcm_url: str, log_path, exit_with_parent: bool = True) -> subprocess.Popen:
    """The real lcm-logger binary writing `log_path`; with `exit_with_parent` it gets SIGINT (a
    clean close of the log) when this process dies."""
    return subprocess.Popen([find_lcm_tool("lcm-logger"), f"--lcm-url={lcm_url}", "--quiet", str(log_path)],
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, stdin=subprocess.DEVNULL,
                            preexec_fn=_death_signal(signal.SIGINT) if exit_with_parent else None,
                            process_group=0 if exit_with_parent else None)


def executive_command(lcm_url: str, config_files: list[str] | None = None,
                      overrides: list[str] | None = None, extra: list[str] | None = None) -> list[str]:
    command = [find_executive(), "--lcm-url", lcm_url]
    for path in config_files or []:
        command += ["--config", str(path)]
    for assignment in overrides or []:
        command += ["--set", assignment]
    return command + list(extra or [])


def start_executive(lcm_url: str, config_files=None, overrides=None, extra=None,
                    stdout=None, stderr=None, exit_with_parent: bool = False) -> subprocess.Popen:
    """Start rcc-executive. With `exit_with_parent` its stdin is a pipe held by this process and
    it runs with --exit-with-stdin: when this process ends, however it ends (SIGKILL included),
    the pipe closes and the executive stops the rovers and exits - never an orphan."""
    if exit_with_parent:
        extra = [*(extra or []), "--exit-with-stdin"]
    return subprocess.Popen(executive_command(lcm_url, config_files, overrides, extra),
                            stdout=stdout, stderr=stderr,
                            stdin=subprocess.PIPE if exit_with_parent else subprocess.DEVNULL,
                            preexec_fn=_death_signal(signal.SIGTERM) if exit_with_parent else None,
                            process_group=0 if exit_with_parent else None)


def stop_process(process: subprocess.Popen, timeout_s: float = 5.0,
                 sig: int = signal.SIGTERM) -> int:
    """Signal the process and wait; kill it if it has not exited after timeout_s."""
    if process.poll() is None:
        process.send_signal(sig)
        try:
            process.wait(timeout=timeout_s)
        except subprocess.TimeoutExpired:
            process.kill()
            process.wait()
    if process.stdin is not None:  # the --exit-with-stdin pipe
        process.stdin.close()
    return process.returncode
