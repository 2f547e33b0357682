"""An rcc-executive of this process's own and the link to it: the one way the experiment
commands, `rcc bench executive` and a campaign worker start an executive.

Contract:
  - Entering: the LCM self-test (LcmUnavailable when multicast cannot loop back), the executive
    started on `lcm_url` with the given configuration, its first heartbeat awaited (NoExecutive
    after `start_timeout_s`, the executive stopped again), then the supervisor heartbeat running:
    in --fast the executive's world runs in lockstep with this process from here on.
  - close() (also on leaving the `with`): heartbeat stopped, link closed, executive stopped
    (SIGTERM: it stops the rovers first); returns the executive's exit code, kept in exit_code.
  - With `exit_with_parent` the executive ends when this process ends, however it ends.
"""

from __future__ import annotations

from . import processes
from .executive_link import ExecutiveLink


class ExecutiveSession:
    def __init__(self, lcm_url: str, config_files=None, overrides=None, *, stdout=None, stderr=None,
                 exit_with_parent: bool = False, start_timeout_s: float = 30.0):
        self.lcm_url = lcm_url
        self.config_files = config_files
        self.overrides = overrides
        self._popen_options = {"stdout": stdout, "stderr": stderr, "exit_with_parent": exit_with_parent}
        self.start_timeout_s = start_timeout_s
        self.link: ExecutiveLink | None = None
        self.process = None
        self.exit_code: int | None = None

    def open(self) -> ExecutiveSession:
        link = ExecutiveLink(self.lcm_url)
        try:
            link.self_test()
            self.link = link
            self.process = processes.start_executive(self.lcm_url, self.config_files, self.overrides,
                                                     **self._popen_options)
            link.wait_for_executive(self.start_timeout_s)
            link.start_heartbeat()
        except BaseException:
            if self.link is None:
                link.close()
            else:
                self.close()
            raise
        return self

    def alive(self) -> bool:
        return self.process is not None and self.process.poll() is None

    def close(self) -> int | None:
        if self.link is not None:
            self.link.stop_heartbeat()
            self.link.close()
            self.link = None
        if self.process is not None:
            self.exit_code = processes.stop_process(self.process)
            self.process = None
        return self.exit_code

    def __enter__(self) -> ExecutiveSession:
        return self.open()

    def __exit__(self, *_exc) -> None:
        self.close()
