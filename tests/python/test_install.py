"""A user's install: `pip install <clean clone>` into a fresh venv gives a working `rcc` and
`rcc-executive` (relative RUNPATH to the lcm wheel's liblcm, no tests built, nothing written into
the source tree), checked by tools/check-install.sh. It rebuilds the C++ (minutes), so it runs
where CI runs (CI=true) or when asked (RCC_INSTALL_CHECK=1); elsewhere it is skipped."""

from __future__ import annotations

import json
import os
import subprocess
from pathlib import Path

import pytest

pytestmark = [pytest.mark.install, pytest.mark.integration]

REPO = Path(__file__).resolve().parents[2]
WANTED = os.environ.get("CI") == "true" or os.environ.get("RCC_INSTALL_CHECK") == "1"


@pytest.mark.skipif(not WANTED, reason="rebuilds the C++ in a fresh venv: runs in CI (CI=true) "
                                       "or with RCC_INSTALL_CHECK=1")
def test_pip_install_of_a_clean_clone_gives_working_rcc_and_rcc_executive(lcm_url):
    done = subprocess.run(["bash", str(REPO / "tools" / "check-install.sh"), lcm_url],
                          capture_output=True, text=True, timeout=3600)
    assert done.returncode == 0, done.stderr[-4000:]
    figures = json.loads(done.stdout.strip().splitlines()[-1])
    assert "$ORIGIN" in figures["runpath"]
    assert "rcc-executive" in done.stderr and "round trip" in done.stderr.lower()
    out = REPO / "build" / "install-check.json"
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(json.dumps(figures, indent=2) + "\n")
