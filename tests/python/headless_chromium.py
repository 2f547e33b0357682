"""Debian's Chromium, headless, driven over the DevTools protocol (a plain WebSocket client): open
a page, keep its console, and take screenshots until a condition on them holds. WebGL runs on
SwiftShader (software), so a WebGL page draws without a GPU, slowly."""

from __future__ import annotations

import asyncio
import base64
import io
import json
import shutil
import subprocess
import time
import urllib.request

FLAGS = ["--headless", "--no-sandbox", "--use-angle=swiftshader", "--enable-unsafe-swiftshader",
         "--window-size=1280,800"]


def chromium() -> str | None:
    return shutil.which("chromium")


async def _session(url: str, debug_port: int, done, timeout_s: float, period_s: float):
    import websockets
    from PIL import Image

    browser = subprocess.Popen([chromium(), *FLAGS, f"--remote-debugging-port={debug_port}", "about:blank"],
                               stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    console, shot = [], None
    try:
        page = None
        for _ in range(150):
            try:
                with urllib.request.urlopen(f"http://127.0.0.1:{debug_port}/json/list") as answer:
                    page = next(t for t in json.load(answer) if t["type"] == "page")
                break
            except (OSError, StopIteration):
                time.sleep(0.2)
        assert page is not None, "headless Chromium did not open its DevTools port"
        async with websockets.connect(page["webSocketDebuggerUrl"], max_size=None) as ws:
            ids = iter(range(1, 1_000_000))

            async def call(method, **params) -> int:
                number = next(ids)
                await ws.send(json.dumps({"id": number, "method": method, "params": params}))
                return number

            await call("Runtime.enable")
            await call("Page.navigate", url=url)
            deadline, next_shot, pending = time.monotonic() + timeout_s, time.monotonic() + period_s, None
            while time.monotonic() < deadline:
                if pending is None and time.monotonic() >= next_shot:
                    pending = await call("Page.captureScreenshot", format="png")
                try:
                    message = json.loads(await asyncio.wait_for(ws.recv(), 1.0))
                except asyncio.TimeoutError:
                    continue
                if message.get("method") == "Runtime.consoleAPICalled":
                    console.append(" ".join(str(a.get("value", "")) for a in message["params"]["args"]))
                elif pending is not None and message.get("id") == pending:
                    shot = Image.open(io.BytesIO(base64.b64decode(message["result"]["data"]))).convert("RGB")
                    pending, next_shot = None, time.monotonic() + period_s
                    if done(shot, console):
                        break
    finally:
        browser.terminate()
        browser.wait(timeout=30)
    return shot, console


def watch_page(url: str, debug_port: int, done, timeout_s: float = 240.0, period_s: float = 10.0):
    """(the last screenshot as a PIL image, the console's lines) once done(screenshot, console)
    holds or timeout_s has passed."""
    return asyncio.run(_session(url, debug_port, done, timeout_s, period_s))
