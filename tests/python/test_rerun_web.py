"""`rcc view RUN --web PORT` serves a mission's recording to a browser: Debian's Chromium, headless,
opens the page it prints, the viewer streams the recording over gRPC (its console says so) and
draws it (WebGL on SwiftShader): the screenshot shows the 3D scene's sand and the camera images'
dark ground (the rendered scene's grey, [vision.render] background_level of the run's
config.toml), not the start-up splash. The screenshot and the page's console are kept beside the
test's files. Stopping `rcc view` (SIGTERM) stops the Rerun server child."""

from __future__ import annotations

import re
import signal
import subprocess
import sys
import time
import urllib.error
import urllib.request

import numpy as np
import psutil
import pytest

import headless_chromium
from conftest import next_port
from rcc_supervisor.viewers import scene

pytestmark = [pytest.mark.integration, pytest.mark.slow, pytest.mark.browser]
SAND = np.array([round(255 * c) for c in scene.COLOURS["terrain"][:3]])


def fetch_when_up(url: str, timeout_s: float) -> bytes:
    """The page once the server answers 200 (it starts listening a moment after it is started)."""
    deadline = time.monotonic() + timeout_s
    while True:
        try:
            with urllib.request.urlopen(url) as page:
                assert page.status == 200
                return page.read()
        except urllib.error.URLError:
            if time.monotonic() > deadline:
                raise
            time.sleep(0.5)


def pixels_near(image, rgb, tolerance: int = 12) -> int:
    a = np.asarray(image).astype(int).reshape(-1, 3)
    return int((np.abs(a - rgb).max(axis=1) <= tolerance).sum())


def image_ground(run_dir) -> np.ndarray:
    """The camera images' dark ground as RGB: the renderer's background grey (config.toml)."""
    import tomllib

    level = tomllib.loads((run_dir / "config.toml").read_text())["vision"]["render"]["background_level"]
    return np.array([round(level)] * 3)


def drawn_check(ground):
    def drawn(image, console) -> bool:
        streamed = any("Streaming messages from gRPC endpoint" in line for line in console)
        return streamed and pixels_near(image, SAND) > 2000 and pixels_near(image, ground, 3) > 20_000
    return drawn


@pytest.mark.skipif(headless_chromium.chromium() is None, reason="needs Debian's chromium (make test and make browser-check install it)")
def test_rcc_view_web_serves_the_recording_to_a_headless_browser(mission_run, tmp_path):
    web_port = next_port(4)
    view = subprocess.Popen([sys.executable, "-m", "rcc_supervisor.cli", "view", str(mission_run), "--out",
                             str(tmp_path / "run.rrd"), "--web", str(web_port)],
                            stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    try:
        lines = [view.stdout.readline(), view.stdout.readline()]
        match = re.search(r"to a browser: (http://\S+)", lines[1])
        assert match, lines
        assert b"re_viewer" in fetch_when_up(f"http://127.0.0.1:{web_port}/", timeout_s=60)
        (server,) = psutil.Process(view.pid).children()
        ground = image_ground(mission_run)
        drawn = drawn_check(ground)
        shot, console = headless_chromium.watch_page(match.group(1), web_port + 2, drawn, timeout_s=600, period_s=15)
        shot.save(tmp_path / "rerun-web.png")
        (tmp_path / "console.txt").write_text("\n".join(console))
        assert drawn(shot, console), (f"not drawn: sand {pixels_near(shot, SAND)} px, image ground "
                                      f"{pixels_near(shot, ground, 3)} px; console: {tmp_path / 'console.txt'}")
    finally:
        view.send_signal(signal.SIGTERM)
        view.wait(timeout=30)
        view.stdout.close()
    assert view.returncode == 143
    assert not server.is_running() or server.status() == psutil.STATUS_ZOMBIE, "the Rerun server outlived rcc view"
