"""One pass over an lcm-logger log for the viewers (MCAP export, Rerun, animation).

`RunLog.load(path)` reads every event once: channel, raw bytes, the logger's wall timestamp, the
decoded RCC message (None for foreign or undecodable ones) and the event's simulated time (the
message's `utime`; a message without one, or not decodable, takes the last simulated time seen).
It also finds the run's configuration: the executive's RCC_CONFIG message in the log, else the
run folder's config.toml beside the log, else the defaults. A missing or malformed log raises
`LogError` naming the file and what was wrong.
"""

from __future__ import annotations

import tomllib
from dataclasses import dataclass, field
from pathlib import Path

import lcm

import rcc

from ..lcm_decode import decode


class LogError(Exception):
    """The log cannot be read: the message names the file and the problem."""


@dataclass
class Event:
    channel: str
    data: bytes
    wall_utime: int
    message: object | None
    sim_utime: int


@dataclass
class RunLog:
    path: Path
    events: list[Event]
    config: dict
    config_source: str
    channels: dict[str, int] = field(default_factory=dict)   # channel -> event count

    @staticmethod
    def load(path: str | Path) -> RunLog:
        path = Path(path)
        if not path.is_file():
            raise LogError(f"{path}: no such file")
        events: list[Event] = []
        counts: dict[str, int] = {}
        last_sim = 0
        try:
            log = lcm.EventLog(str(path), "r")
        except (OSError, ValueError) as error:
            raise LogError(f"{path}: not an LCM log ({error})") from error
        try:
            for raw in log:
                message = decode(raw.channel, raw.data)
                utime = getattr(message, "utime", None)
                if isinstance(utime, int) and utime >= 0:
                    last_sim = utime
                events.append(Event(raw.channel, bytes(raw.data), raw.timestamp, message, last_sim))
                counts[raw.channel] = counts.get(raw.channel, 0) + 1
        except (OSError, ValueError) as error:
            if not events:
                raise LogError(f"{path}: not an LCM log ({error})") from error
            # A truncated last event (the logger was killed): keep what was read.
        if not events:
            raise LogError(f"{path}: the log holds no events (not an lcm-logger log?)")
        config, source = _find_config(path, events)
        return RunLog(path, events, config, source, counts)

    def of_type(self, lcm_type) -> list[Event]:
        return [e for e in self.events if isinstance(e.message, lcm_type)]

    @property
    def sim_range_s(self) -> tuple[float, float]:
        times = [e.sim_utime for e in self.events]
        return min(times) * 1e-6, max(times) * 1e-6

    @property
    def world(self) -> dict:
        return self.config["world"]


def _find_config(path: Path, events: list[Event]) -> tuple[dict, str]:
    config_type = getattr(rcc, "config_t", None)
    if config_type is not None:
        for e in events:
            if isinstance(e.message, config_type):
                return tomllib.loads(e.message.toml), "RCC_CONFIG in the log"
    beside = path.parent / "config.toml"
    if beside.is_file():
        try:
            return tomllib.loads(beside.read_text()), str(beside)
        except tomllib.TOMLDecodeError:
            pass
    from .. import _core

    return tomllib.loads(_core.load_config([], []).to_toml()), "the defaults (no configuration in the log)"
