"""The golden set (tools/golden_rows.py): Tables I-III and the mission at pinned seeds give the
pinned campaign rows, every column to the last bit but the run's own bookkeeping. A change that
moves a row fails here; one meant to move it re-pins with `tools/golden_rows.py write` and says
why in its commit."""

from __future__ import annotations

import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "tools"))
import golden_rows  # noqa: E402

pytestmark = [pytest.mark.slow, pytest.mark.longest, pytest.mark.integration]


def test_pinned_campaigns_give_the_pinned_rows(tmp_path, port_base):
    golden_rows.run(tmp_path, lcm_port_base=port_base)
    pinned = golden_rows.json.loads(golden_rows.PINNED.read_text())["rows"]
    found = golden_rows.differences(pinned, golden_rows.rows_of(tmp_path))
    assert not found, "\n".join(found[:40])
