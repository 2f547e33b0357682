"""Waiting until a real lcm-logger records: a test that starts one must not publish what it means
to find in the log before the logger has subscribed (a fixed sleep is a guess that a loaded
machine breaks)."""

from __future__ import annotations

import time
from collections.abc import Callable
from pathlib import Path

import lcm


def wait_until_logging(path: Path, channel: str = "RCC_HEARTBEAT_EXECUTIVE", timeout_s: float = 20.0,
                       poke: Callable[[], None] | None = None) -> None:
    """Until the log at `path` holds an event on `channel` (by default the executive's heartbeat,
    which it publishes idle or not; with `poke`, called before each look, whatever it publishes);
    AssertionError after timeout_s."""
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        if poke is not None:
            poke()
        time.sleep(0.1)
        try:
            if any(event.channel == channel for event in lcm.EventLog(str(path), "r")):
                return
        except (OSError, ValueError):
            pass  # not yet created, or an event mid-write
    raise AssertionError(f"lcm-logger wrote no {channel} to {path} in {timeout_s} s")
