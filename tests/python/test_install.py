"""A user's install: the wheel of this build (`make build` leaves it in build/wheel) installed into
a fresh venv gives a working `rcc` and `rcc-executive` (relative RUNPATH to the lcm wheel's liblcm,
no tests installed, `rcc run` succeeds, the venv at most 250 MB without extras), checked by
tools/check-install.sh --wheel. The clean-clone variant, which
compiles everything again with build isolation, is `make install-check`. Runs in `make test`
(RCC_INSTALL_CHECK=1, the Makefile's default) and in CI (CI=true); elsewhere it is skipped."""

from __future__ import annotations

import json
import os
import subprocess
from pathlib import Path

import pytest

pytestmark = [pytest.mark.install, pytest.mark.integration, pytest.mark.slow]

REPO = Path(__file__).resolve().parents[2]
WANTED = os.environ.get("CI") == "true" or os.environ.get("RCC_INSTALL_CHECK") == "1"


@pytest.mark.skipif(not WANTED, reason="installs a fresh venv: runs in make test and CI "
                                       "(RCC_INSTALL_CHECK=1 or CI=true)")
def test_pip_install_of_the_built_wheel_gives_working_rcc_and_rcc_executive(lcm_url):
    wheels = sorted((REPO / "build" / "wheel").glob("rcc_supervisor-*.whl"))
    assert len(wheels) == 1, f"make build leaves one wheel in build/wheel; found {wheels}"
    done = subprocess.run(["bash", str(REPO / "tools" / "check-install.sh"), "--wheel", str(wheels[0]), lcm_url],
                          capture_output=True, text=True, timeout=3600)
    assert done.returncode == 0, done.stderr[-4000:]
    figures = json.loads(done.stdout.strip().splitlines()[-1])
    assert "$ORIGIN" in figures["runpath"]
    assert "rcc-executive" in done.stderr and "round trip" in done.stderr.lower()
    assert "rcc run in the base install: success" in done.stderr, "the base install flies the mission"
    assert figures["venv_mb"] <= 250, f"the base install (no extras) takes {figures['venv_mb']} MB, over 250"
    out = REPO / "build" / "install-check.json"
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(json.dumps(figures, indent=2) + "\n")
