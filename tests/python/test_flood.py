"""The mission under a junk flood (tools/flood_mission.py, tools/lcm_flood.py): LCM-framed random
bytes on every channel the executive or the supervisor subscribes to, from a flooder pinned to
one CPU. The mission succeeds with the same decisions as the clean run on the same seed; the
executive answers none of the junk (no REASON_MALFORMED ack) and counts it; the supervisor drops
it all on its channels, as malformed. A result lcm-logger missed under the flood is known lost once
the supervisor's mark is in the log (log_wait.py), not waited out. Wall time is the benchmark's (docs/results.md), not a test's."""

from __future__ import annotations

import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "tools"))
import flood_mission  # noqa: E402

pytestmark = [pytest.mark.integration, pytest.mark.slow, pytest.mark.serial]


def test_the_mission_under_a_garbage_flood_decides_as_the_clean_run(lcm_url, tmp_path):
    url = lcm_url
    clean = flood_mission.mission(url, tmp_path / "clean", None)
    flooded = flood_mission.mission(url, tmp_path / "flooded", ["--rate", "20000", "--seconds", "3600",
                                                                "--cpu", "0"])
    assert clean["outcome"] == flooded["outcome"] == "success", (clean.get("output"), flooded.get("output"))
    assert flooded["decisions"] == clean["decisions"]
    assert flooded["seated_by_truth"] is True and flooded["seated"] is True
    sent = flooded["flooder"]["packets"]
    executive = flooded["executive"]
    assert executive["malformed_acks_sent"] == 0
    assert 0 < executive["malformed_dropped"] <= sent
    dropped = flooded["dropped"]
    assert set(dropped) >= {"RCC_COMMAND_ACK", "RCC_MOTION_RESULT", "RCC_HEARTBEAT_EXECUTIVE",
                            "RCC_OBSERVATION_SRR", "RCC_OBSERVATION_SRR2K", "SIM_TRUTH"}
    assert all(set(reasons) == {"malformed"} for reasons in dropped.values()), dropped
    assert clean["dropped"] == {}
    assert not any("not written within" in line for line in flooded["warnings"]), flooded["warnings"]
