"""`rcc experiment table3` (§4.2): the JSON shape that tools read, and a seeded run repeats digit for
digit (apart from the wall times), even with the machine's cores busy."""

from __future__ import annotations

import json
import subprocess
import sys

import pytest

pytestmark = [pytest.mark.integration, pytest.mark.slow]


def table3(lcm_url: str, out, seed: int = 3) -> dict:
    done = subprocess.run([sys.executable, "-m", "rcc_supervisor.cli", "experiment", "table3", "--trials", "2",
                           "--seed", str(seed), "--procedure", "described", "--lcm-url", lcm_url, "--json", str(out)],
                          capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, done.stderr + done.stdout
    return json.loads(out.read_text())


def without_wall_times(document: dict) -> dict:
    for table in document["procedures"].values():
        for trial in table["trials"]:
            trial.pop("wall_s")
    return document


def test_table3_json_has_the_shape_and_repeats_under_load(lcm_url, tmp_path):
    first = table3(lcm_url, tmp_path / "first.json")
    assert first["table"] == "III" and first["seed"] == 3 and list(first["procedures"]) == ["described"]
    described = first["procedures"]["described"]
    assert described["alignments"] == 2
    for trial in described["trials"]:
        assert {"trial", "seed", "outcome", "reason", "iterations", "alignment_error_m", "wall_s"} <= set(trial)
        assert trial["outcome"] == "success", trial["reason"]
        assert max(trial["alignment_error_m"].values()) <= 0.01  # the paper's 1 cm, from truth
    # One busy process: with the other pytest worker beside it, both cores are busy.
    load = [subprocess.Popen([sys.executable, "-c", "while True: pass"]) for _ in range(1)]
    try:
        second = table3(lcm_url, tmp_path / "second.json")
    finally:
        for process in load:
            process.kill()
            process.wait()
    assert without_wall_times(first) == without_wall_times(second)
