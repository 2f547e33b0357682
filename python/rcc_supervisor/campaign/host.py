"""A campaign worker's own executive: one rcc-executive per worker process, on its own LCM URL.

Contract:
  - The executive runs with the campaign's configuration (files, overrides, the experiment's own
    overrides, the scenario for the mission) in --fast, in lockstep with this process.
  - It is started with --exit-with-stdin: it ends when this worker process ends, however it ends
    (a killed worker leaves no orphan to cross-talk with its replacement).
  - URL: the campaign's port base + 1 + the worker's index, so any number of workers share a host
    without cross-talk; a worker of a remote cluster without a numeric name uses its pid.
  - An executive that died (or a link that stopped answering) is replaced before the next trial.
One TrialHost per worker process (module state: Dask runs tasks of one worker in its threads, and
campaign workers have one thread each).
"""

from __future__ import annotations

import os
import subprocess
import threading

from ..executive_session import ExecutiveSession
from ..settings import load_settings

_HOST = None
_LOCK = threading.Lock()


def worker_index() -> int:
    try:
        from distributed import get_worker

        name = get_worker().name
        return int(name)
    except (ImportError, ValueError, TypeError):
        return os.getpid() % 500
    except Exception:  # not inside a Dask worker (replay, tests): the process's own slot
        return os.getpid() % 500


def url_for(port_base: int, index: int, ttl: int = 0) -> str:
    return f"udpm://239.255.76.67:{port_base + 1 + index}?ttl={ttl}"


class TrialHost:
    def __init__(self, campaign, lcm_url: str):
        self.campaign = campaign
        self.lcm_url = lcm_url
        self.config_files, self.overrides = campaign.executive_arguments()
        self.settings = load_settings(self.config_files, self.overrides)
        self.session: ExecutiveSession | None = None
        self.starts = 0

    @property
    def link(self):
        return self.session.link if self.session is not None else None

    @property
    def executive(self):
        return self.session.process if self.session is not None else None

    def ensure_running(self) -> None:
        if self.session is not None and self.session.alive():
            return
        self.close()
        self.starts += 1
        self.session = ExecutiveSession(self.lcm_url, self.config_files, self.overrides,
                                        stdout=subprocess.DEVNULL, exit_with_parent=True).open()

    def alive(self) -> bool:
        return self.session is not None and self.session.alive()

    def close(self) -> None:
        if self.session is not None:
            self.session.close()
            self.session = None


def host_for(campaign) -> TrialHost:
    """This process's host for `campaign` (a new one, with a new executive, for another campaign)."""
    global _HOST
    with _LOCK:
        if _HOST is None or _HOST.campaign.identity() != campaign.identity():
            if _HOST is not None:
                _HOST.close()
            _HOST = TrialHost(campaign, url_for(campaign.lcm_port_base, worker_index(), campaign.lcm_ttl))
        return _HOST
