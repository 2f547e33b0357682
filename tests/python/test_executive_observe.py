"""Stereo observation through the real executive over LCM (§3.1, §3.2.1): `rcc observe` gets a
valid fiducial fit when the structure is in view, "not visible" with a reason when it is not,
and the annotated images as PNG."""

from __future__ import annotations

import math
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
    done = observe(lcm_url, "--rover", "both", "--out-dir", str(tmp_path))
    assert done.returncode == 0, done.stdout + done.stderr
    lines = {line.split(":")[0]: line for line in done.stdout.splitlines() if line.startswith("srr")}
    for rover in ("srr", "srr2k"):
        assert "not visible" not in lines[rover]
        x = float(lines[rover].split("X ")[1].split(" m")[0])
        assert 2.0 < x < 2.7, lines[rover]  # range to the structure's grasp point, rover frame
        for camera in ("left", "right"):
            png = (tmp_path / f"{rover}_{camera}.png").read_bytes()
            assert png[:8] == b"\x89PNG\r\n\x1a\n" and len(png) > 10_000


def test_a_fresh_executive_without_a_beam_does_not_blame_a_carried_one(executives, lcm_url):
    # The mission's start (config/scenarios/single_beam.toml): no beam held, the stored beams on
    # their supports in view, the structure 8 m ahead and out of view.
    executives.start(lcm_url, ["world.start_grasped=false", "world.start_x_m=-4.2", "world.start_y_m=0.06",
                               "world.start_yaw_rad=0.03"])
    done = observe(lcm_url, "--rover", "both")
    assert done.returncode == 1, done.stdout + done.stderr      # not visible: the structure is far
    for rover in ("srr", "srr2k"):
        line = next(line for line in done.stdout.splitlines() if line.startswith(f"{rover}:"))
        assert "not visible" in line and "(the carried beam)" not in line, line
        assert "stored" in line, line   # the fiducials in view can be the stored beams'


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


def test_the_fitted_beam_axis_is_a_unit_vector_that_carries_the_heading_and_the_rovers_roll(executives, lcm_url):
    # A rough pit (8 mm RMS) tilts the chassis at rest (here SRR by 1.9 deg, SRR2K by -0.6); the
    # structure's course is level, so the fitted axis' z part is -sin(roll) of the rover, seen at
    # 2.3 m within 0.13 deg (Eq. 1 measures the lateral correction level along it: geometry.py).
    executives.start(lcm_url, ["world.start_x_m=3.0", "world.terrain.roughness_rms_m=0.008"])
    from rcc_supervisor.executive_link import ExecutiveLink
    with ExecutiveLink(lcm_url, heartbeat_period_s=0.1) as link:
        link.start_heartbeat()
        seen, truth = {}, []
        for rover in ("srr", "srr2k"):
            link.lc.subscribe(f"RCC_OBSERVATION_{rover.upper()}",
                              lambda _c, d: seen.__setitem__((o := rcc.fiducial_observation_t.decode(d)).rover, o))
        link.lc.subscribe("SIM_TRUTH", lambda _c, d: truth.append(rcc.sim_truth_t.decode(d)))
        settle = link.request(rcc.command_t.KIND_ARM, arm_reach_m=0.0, arm_height_m=0.0)  # truth as it starts
        assert link.wait_result(settle, 60.0).status == rcc.motion_result_t.STATUS_DONE
        exchange = link.request(rcc.command_t.KIND_OBSERVE, rover="", observe_repeats=1)  # "": both
        assert exchange.ack.accepted, exchange.ack.reason
        link.wait_result(exchange, 60.0)
        link.spin(0.3)
        link.stop_heartbeat()
    assert truth, "no SIM_TRUTH sample"
    bodies = {name: i for i, name in enumerate(truth[-1].body_names)}
    rolls = []
    for rover in ("srr", "srr2k"):
        o = seen[rover]
        assert o.valid, o.reason
        u = o.line_direction
        assert math.sqrt(sum(c * c for c in u)) == pytest.approx(1.0, abs=1e-9)
        assert math.atan2(u[0], u[1]) == pytest.approx(o.heading_rad, abs=1e-9)
        w, x, y, z = truth[-1].quaternion_wxyz[bodies[f"{rover}/chassis"]]
        roll = math.atan2(2.0 * (w * x + y * z), 1.0 - 2.0 * (x * x + y * y))
        rolls.append(roll)
        assert -math.asin(u[2]) == pytest.approx(roll, abs=math.radians(0.25)), rover  # 1.7 mm at 0.38 m
    assert max(abs(r) for r in rolls) > math.radians(0.3)  # the check is not of two level rovers
