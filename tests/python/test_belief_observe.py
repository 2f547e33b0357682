"""Belief and truth through the real executive (docs/belief.md): with the rovers built off their
design ([world.errors]) the executive renders through the cameras as built and fits through the
configured ones, so its observation of the structure moves by the build's error; with `rcc
calibrate`'s correction in the configuration it comes back to the exact world's.

Expectation (physical): the same world (seed, start) seen by SRR at 2.3 m, hardware seed 2 at
scale 1 (its camera 0.3-3.5 mm and 0.07-0.2° off per axis, its arm 0.3-2.3 mm): uncalibrated the fitted
grasp point differs from the exact world's by more than 3 mm, calibrated by less than 2 mm (it is
the arm's frame: the arm's error, which moves the chassis against the held beam, is taken back too).
The fitted heading is not compared: one group's heading at 2.3 m moves by 0.3-0.9° between two
renderings of nearly the same view, more than the build's 0.07-0.2°.
"""

from __future__ import annotations

import math
import re
import tomllib

import pytest

import rcc
from rcc_supervisor import _core
from rcc_supervisor.calibration.camera_arm import CALIB_KEYS, HeldEnd
from rcc_supervisor.calibration.procedure import believed_beam, calibrate_rover
from rcc_supervisor.calibration.rig import Build, SimulatedRig
from rcc_supervisor.executive_link import ExecutiveLink

from conftest import next_port

pytestmark = pytest.mark.integration

# The rovers' build only: the site's draw (where the structure stands) is held at the map here, so
# that what moves the fit is the cameras and the arm.
BUILD = ["world.errors.scale=1", "world.errors.hardware_seed=2", "world.errors.site_position_sigma_m=0",
         "world.errors.site_heading_sigma_rad=0"]
VIEW = ["world.start_x_m=3.0"]  # the structure's near wall about 2.3 m ahead


def observe_srr(executives, lcm_url: str, overrides: list[str]) -> tuple[float, float]:
    url = re.sub(r":\d+(?=\?|$)", f":{next_port()}", lcm_url, count=1)  # an executive of its own
    executives.start(url, [*VIEW, *overrides])
    with ExecutiveLink(url, heartbeat_period_s=0.1) as link:
        link.start_heartbeat()
        seen = []
        link.lc.subscribe("RCC_OBSERVATION_SRR", lambda _c, d: seen.append(rcc.fiducial_observation_t.decode(d)))
        exchange = link.request(rcc.command_t.KIND_OBSERVE, rover="srr")
        assert exchange.ack.accepted
        link.wait_result(exchange, 60.0)
        link.spin(0.2)
        link.stop_heartbeat()
    (o,) = seen
    assert o.valid, o.reason
    return o.range_x_m, o.lateral_y_m


def calibration_overrides() -> list[str]:
    config = _core.load_config([], BUILD)
    values = tomllib.loads(config.to_toml())
    rig = SimulatedRig(Build.from_config(config, "srr"), HeldEnd.from_config(values, "srr"), config.vision.render,
                       believed_beam(values), 1)
    calibration = calibrate_rover(config, values, "srr", rig)
    return [f"cameras.srr.{key}={value!r}" for key, value in zip(CALIB_KEYS, calibration.offsets)]


def test_the_executive_sees_through_the_build_and_the_calibration_takes_it_back(executives, lcm_url):
    exact = observe_srr(executives, lcm_url, [])
    built = observe_srr(executives, lcm_url, BUILD)
    calibrated = observe_srr(executives, lcm_url, [*BUILD, *calibration_overrides()])
    miss = math.hypot(built[0] - exact[0], built[1] - exact[1])
    left = math.hypot(calibrated[0] - exact[0], calibrated[1] - exact[1])
    assert miss > 0.003, f"the build's error moved the fit by {miss * 1e3:.1f} mm"
    assert left < 0.002, f"calibrated, {left * 1e3:.1f} mm left (uncalibrated {miss * 1e3:.1f} mm)"
