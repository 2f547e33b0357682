"""`rcc view RUN --web PORT` serves a run's recording to a browser, checked without one: the page at
the printed address is Rerun's web viewer and its wasm module is served (HTTP, the WebAssembly
magic), and a Rerun client on the printed gRPC address (`rerun download`, the wheel's own binary)
receives the whole recording: every entity with as many rows as the .rrd on disk. Whether a
browser then draws it is test_rerun_web.py's (marker `browser`). SIGTERM stops the server too."""

from __future__ import annotations

import collections
import re
import signal
import subprocess
import sys
import time
import urllib.parse
import urllib.request
import warnings

import psutil
import pytest
import rerun as rr

from conftest import next_port
from rcc_supervisor.viewers.rerun_view import rerun_binary
from small_log import write_small_log
from test_rerun_web import fetch_when_up

pytestmark = pytest.mark.integration


def rows_of(rrd) -> collections.Counter:
    """Rows per entity of an .rrd (one still being written, or cut off, reads as far as it goes)."""
    rows = collections.Counter()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")   # a streamed download has no footer
        for chunk in rr.chunk.RrdReader(rrd).stream():
            rows[chunk.entity_path] += chunk.num_rows
    rows.pop("/__properties", None)        # the recording's properties, written by each writer
    return rows


def test_rcc_view_web_serves_the_viewer_and_streams_the_whole_recording(tmp_path):
    run = tmp_path / "run"
    run.mkdir()
    write_small_log(run / "rcc.lcmlog", images=True)
    web_port = next_port(4)
    view = subprocess.Popen([sys.executable, "-m", "rcc_supervisor.cli", "view", str(run), "--web", str(web_port)],
                            stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    download = None
    try:
        lines = [view.stdout.readline(), view.stdout.readline()]
        match = re.search(r"to a browser: (http://\S+)", lines[1])
        assert match, lines
        page = fetch_when_up(f"http://127.0.0.1:{web_port}/", timeout_s=60).decode()
        assert "re_viewer" in page and "re_viewer_bg.wasm" in page
        wasm = fetch_when_up(f"http://127.0.0.1:{web_port}/re_viewer_bg.wasm", timeout_s=10)
        assert wasm[:4] == b"\0asm" and len(wasm) > 1_000_000
        # The page's ?url= is where the browser streams from; a Rerun client there gets it all.
        grpc_url = urllib.parse.parse_qs(urllib.parse.urlparse(match.group(1)).query)["url"][0]
        assert grpc_url == f"rerun+http://127.0.0.1:{web_port + 1}/proxy"
        (server,) = psutil.Process(view.pid).children()
        expected = rows_of(run / "rcc.rrd")
        download = subprocess.Popen([rerun_binary(), "download", grpc_url, "-o", str(tmp_path / "got")],
                                    stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        got, deadline = collections.Counter(), time.monotonic() + 90
        while got != expected and time.monotonic() < deadline:   # the proxy's stream never ends
            time.sleep(1.0)
            try:
                got = rows_of(tmp_path / "got" / "output.rrd")
            except Exception:  # not written yet, or mid-chunk
                continue
        assert got == expected, f"streamed {sum(got.values())} of {sum(expected.values())} rows"
        assert {"/camera/srr/left", "/frames/srr2k/gripper", "/plots/srr/torque_z_nm"} <= set(got)
    finally:
        if download is not None:
            download.terminate()
            download.wait(timeout=30)
        view.send_signal(signal.SIGTERM)
        view.wait(timeout=30)
        view.stdout.close()
    assert view.returncode == 143
    assert not server.is_running() or server.status() == psutil.STATUS_ZOMBIE, "the Rerun server outlived rcc view"
