"""Shared fixtures: LCM URLs of the tests' own, and a real rcc-executive process."""

from __future__ import annotations

import itertools
import os
import re
import subprocess
import tempfile
from dataclasses import dataclass
from pathlib import Path

import pytest

from rcc_supervisor import auth, processes
from rcc_supervisor.executive_link import ExecutiveLink

# `make test` passes RCC_TEST_LCM_URL (its own port, never the default 7667 of `make run`);
# each test that needs isolation takes the next port above it.
_BASE_URL = os.environ.get("RCC_TEST_LCM_URL", "udpm://239.255.76.67:7669?ttl=0")
_PORTS = itertools.count(1)

# The tests' own HMAC key (never the user's): every executive, supervisor and `rcc` process this
# run starts finds it through $RCC_KEY_FILE (auth.py, executive/message_auth.h).
TEST_KEY_FILE, _ = auth.keygen(Path(tempfile.mkdtemp(prefix="rcc-test-key-")) / "rcc.key")
os.environ["RCC_KEY_FILE"] = str(TEST_KEY_FILE)


def _url_with_port_offset(url: str, offset: int) -> str:
    match = re.match(r"^(udpm://[^:]+):(\d+)(.*)$", url)
    if not match:
        return url
    return f"{match.group(1)}:{int(match.group(2)) + offset * 2}{match.group(3)}"


@pytest.fixture
def lcm_url() -> str:
    """An LCM URL no other test in this run uses."""
    return _url_with_port_offset(_BASE_URL, next(_PORTS))


@dataclass
class RunningExecutive:
    process: subprocess.Popen
    lcm_url: str

    def stop(self, sig=None) -> int:
        kwargs = {} if sig is None else {"sig": sig}
        return processes.stop_process(self.process, **kwargs)


class ExecutiveFactory:
    """Starts real rcc-executive processes (with config overrides) and stops them at teardown,
    checking that each exited cleanly."""

    def __init__(self, tmp_path):
        self.tmp_path = tmp_path
        self.started: list[tuple[RunningExecutive, object, object]] = []

    def start(self, lcm_url: str, overrides: list[str] | None = None,
              extra: list[str] | None = None) -> RunningExecutive:
        log_path = self.tmp_path / f"executive-{len(self.started)}.log"
        log = open(log_path, "w")
        process = processes.start_executive(lcm_url, overrides=overrides, extra=extra, stdout=log,
                                            stderr=subprocess.STDOUT)
        running = RunningExecutive(process, lcm_url)
        self.started.append((running, log, log_path))
        with ExecutiveLink(lcm_url) as probe:
            probe.wait_for_executive(30.0)
        return running

    def stop_all(self) -> None:
        failures = []
        for running, log, log_path in self.started:
            code = running.stop()
            log.close()
            if code != 0:
                failures.append(f"rcc-executive exited with {code}:\n{log_path.read_text()}")
        assert not failures, "\n".join(failures)


@pytest.fixture
def executives(tmp_path):
    factory = ExecutiveFactory(tmp_path)
    try:
        yield factory
    finally:
        factory.stop_all()


@pytest.fixture
def executive(lcm_url, executives):
    """A real rcc-executive on this test's LCM URL, found over LCM before the test starts."""
    return executives.start(lcm_url)


@pytest.fixture
def link(executive):
    """A supervisor session talking to the executive fixture."""
    with ExecutiveLink(executive.lcm_url, heartbeat_period_s=0.1) as session:
        yield session


@pytest.fixture(scope="session")
def mission_run(tmp_path_factory):
    """One `rcc run` (the `make run` mission, with its images) per test session, for the tests
    that read a run folder (exports, Rerun, animation, gaps); the path of its run folder."""
    import sys
    from pathlib import Path

    runs = tmp_path_factory.mktemp("mission-run")
    url = _url_with_port_offset(_BASE_URL, next(_PORTS))
    done = subprocess.run([sys.executable, "-m", "rcc_supervisor.cli", "run", "--lcm-url", url,
                           "--runs-dir", str(runs)], capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, done.stdout[-3000:] + done.stderr[-3000:]
    (run_dir,) = list(Path(runs).iterdir())
    run_dir.joinpath("rcc-run.stderr").write_text(done.stderr)
    return run_dir
