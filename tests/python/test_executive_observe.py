"""Stereo observation through the real executive over LCM (§3.1, §3.2.1): `rcc observe` gets a
valid fiducial fit when the structure is in view, "not visible" with a reason when it is not,
and the annotated images as PNG."""

from __future__ import annotations

import subprocess
import sys

import pytest

import rcc

pytestmark = pytest.mark.integration


def observe(lcm_url, *extra):
    return subprocess.run([sys.executable, "-m", "rcc_supervisor.cli", "observe", "--lcm-url", lcm_url,
                           *extra], capture_output=True, text=True, timeout=120)


def test_structure_in_view_gives_valid_fits_and_annotated_images(executives, lcm_url, tmp_path):
    # The team 3 m from the beam's start, facing the structure: its near wall about 2.3 m ahead.
    executives.start(lcm_url, ["world.start_x_m=3.0"])
    done = observe(lcm_url, "--rover", "both", "--png", str(tmp_path))
    assert done.returncode == 0, done.stdout + done.stderr
    lines = {line.split(":")[0]: line for line in done.stdout.splitlines() if line.startswith("srr")}
    for rover in ("srr", "srr2k"):
        assert "not visible" not in lines[rover]
        x = float(lines[rover].split("X ")[1].split(" m")[0])
        assert 2.0 < x < 2.7, lines[rover]  # range to the structure's grasp point, rover frame
        for camera in ("left", "right"):
            png = (tmp_path / f"{rover}_{camera}.png").read_bytes()
            assert png[:8] == b"\x89PNG\r\n\x1a\n" and len(png) > 10_000


def test_structure_out_of_view_is_not_visible_with_a_reason(executive, link):
    link.start_heartbeat()
    observations = []
    link.lc.subscribe("RCC_OBSERVATION_SRR", lambda _c, d: observations.append(rcc.fiducial_observation_t.decode(d)))
    exchange = link.request(rcc.command_t.KIND_OBSERVE, rover="srr", observe_repeats=2)
    assert exchange.ack.accepted
    result = link.wait_result(exchange, 30.0)
    link.spin(0.2)
    link.stop_heartbeat()
    assert result.status == rcc.motion_result_t.STATUS_FAILED
    assert result.reason_code == rcc.motion_result_t.REASON_NOT_VISIBLE
    assert len(observations) == 1
    seen = observations[0]
    assert not seen.valid and seen.reason and seen.attempts == 2
    assert seen.range_x_m != seen.range_x_m  # NaN: no pose when not visible


def test_bad_image_request_is_rejected(link):
    exchange = link.request(rcc.command_t.KIND_OBSERVE, rover="srr", observe_images=5)
    assert not exchange.ack.accepted
    assert exchange.ack.reason_code == rcc.command_ack_t.REASON_OUT_OF_RANGE
    assert "observe_images" in exchange.ack.reason
