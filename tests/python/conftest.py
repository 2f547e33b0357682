"""Shared fixtures: LCM URLs of the tests' own, and a real rcc-executive process.

Tiers (pyproject.toml markers): `slow` tests are long physical runs (missions, campaigns, tables)
that `make check` leaves out and `make test` runs; `serial` tests compare wall-clock behaviour
and run alone after the parallel part (Makefile); `install` is the pip install of the package.
Under pytest-xdist every worker takes its own block of LCM ports (RCC_TEST_LCM_URL's port plus
PORTS_PER_WORKER times the worker's index), so no two tests ever share a port."""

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
# each test that needs isolation takes the next port above its worker's block.
PORTS_PER_WORKER = 2000
_WORKER = int(os.environ.get("PYTEST_XDIST_WORKER", "gw0").removeprefix("gw") or 0)
_PORTS = itertools.count(1)

# The tests' own HMAC key (never the user's): every executive, supervisor and `rcc` process this
# run starts finds it through $RCC_KEY_FILE (auth.py, executive/message_auth.h).
TEST_KEY_FILE, _ = auth.keygen(Path(tempfile.mkdtemp(prefix="rcc-test-key-")) / "rcc.key")
os.environ["RCC_KEY_FILE"] = str(TEST_KEY_FILE)


def _url_with_port(url: str, port: int) -> str:
    match = re.match(r"^(udpm://[^:]+):(\d+)(.*)$", url)
    if not match:
        return url
    return f"{match.group(1)}:{port}{match.group(3)}"


_BASE_URL = os.environ.get("RCC_TEST_LCM_URL", "udpm://239.255.76.67:7669?ttl=0")
_BASE_PORT = int(re.search(r":(\d+)", _BASE_URL.split("//", 1)[1]).group(1)) + PORTS_PER_WORKER * _WORKER


def next_port(span: int = 2) -> int:
    """The first of `span` LCM ports no other test in this run uses (this worker's block)."""
    first = next(_PORTS)
    for _ in range(max(1, span // 2) - 1):
        next(_PORTS)
    port = _BASE_PORT + first * 2
    assert port + span < _BASE_PORT + PORTS_PER_WORKER, "this worker's block of LCM ports is used up"
    return port


@pytest.fixture
def lcm_url() -> str:
    """An LCM URL no other test in this run uses."""
    return _url_with_port(_BASE_URL, next_port())


@pytest.fixture
def port_base() -> int:
    """A block of 20 LCM ports no other test uses, for a campaign (worker k takes base + 1 + k)."""
    return next_port(20)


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
        # An executive without a key signs nothing: only a keyless link takes its heartbeats.
        with ExecutiveLink(lcm_url, insecure_no_auth="--insecure-no-auth" in (extra or [])) as probe:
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


def shared_across_workers(tmp_path_factory, name: str, produce) -> Path:
    """The folder `name`, filled once per test run by `produce(folder, lcm_url)` and shared by
    every xdist worker: the first to ask runs it under a file lock, the others wait and read what
    it left (a long run costs one worker's time, not one per worker that needs it)."""
    from filelock import FileLock

    shared = tmp_path_factory.getbasetemp()
    if "PYTEST_XDIST_WORKER" in os.environ:
        shared = shared.parent  # the same for every worker of this run
    folder, done = shared / name, shared / f"{name}.done"
    with FileLock(str(shared / f"{name}.lock")):
        if not done.exists():
            folder.mkdir(exist_ok=True)
            produce(folder, _url_with_port(_BASE_URL, next_port()))
            done.write_text("done")
    return folder


@pytest.fixture(scope="session")
def mission_run(tmp_path_factory):
    """One `rcc run` (the `make run` mission, with its images) per test run, shared by every
    xdist worker, for the tests that read a run folder (the mission's outcome, exports, Rerun,
    animation, gaps); the path of its run folder, with the command's stdout, stderr and exit code
    beside the folder's own files."""
    import sys

    def produce(runs: Path, url: str) -> None:
        done = subprocess.run([sys.executable, "-m", "rcc_supervisor.cli", "run", "--lcm-url", url,
                               "--runs-dir", str(runs)], capture_output=True, text=True, timeout=600)
        (run_dir,) = list(runs.iterdir())
        run_dir.joinpath("rcc-run.stdout").write_text(done.stdout)
        run_dir.joinpath("rcc-run.stderr").write_text(done.stderr)
        run_dir.joinpath("rcc-run.exit").write_text(str(done.returncode))

    (run_dir,) = list(shared_across_workers(tmp_path_factory, "mission-run", produce).iterdir())
    code = int(run_dir.joinpath("rcc-run.exit").read_text())
    assert code == 0, run_dir.joinpath("rcc-run.stdout").read_text()[-3000:] + \
        run_dir.joinpath("rcc-run.stderr").read_text()[-3000:]
    return run_dir


@pytest.hookimpl(trylast=True)   # after -m and -k have deselected: the shares are of what runs
def pytest_collection_modifyitems(items):
    """The slow tests first (a stable sort), so that the parallel run does not end on one of them;
    under xdist each worker's share starts with one of the `longest` tests."""
    items.sort(key=lambda item: item.get_closest_marker("slow") is None)
    workers = int(os.environ.get("PYTEST_XDIST_WORKER_COUNT", "1"))
    if workers > 1:
        items[:] = longest_at_each_share(items, workers)


def longest_at_each_share(items: list, workers: int) -> list:
    """xdist's worksteal hands worker k the k-th of `workers` contiguous shares of the collection
    (share k: what is left // (workers - k) items) and lets the idle take from the others' ends.
    Put one `longest` test at the head of each share, so that they start at once on different
    workers instead of one after the other on the first; the rest keeps its order (tests of one
    file, sharing a fixture, stay together)."""
    longest = [item for item in items if item.get_closest_marker("longest") is not None]
    heads = longest[:workers]
    rest = [item for item in items if item not in heads]
    out, left, taken = [], len(items), 0
    for k in range(workers):
        size = left // (workers - k)
        head = heads[k:k + 1]
        out += head + rest[taken:taken + size - len(head)]
        taken += size - len(head)
        left -= size
    assert len(out) == len(items)
    return out
