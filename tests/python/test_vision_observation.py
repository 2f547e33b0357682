"""Vision through the bindings: images come out as the camera's uint8 arrays, the config file
restates the defaults, and — the property the alignment relies on — every observation the
pipeline accepts as valid is within tolerance of the truth, over random poses, noise and clutter.
"""

from __future__ import annotations

import math
import os
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

core = pytest.importorskip("rcc_supervisor._core")
if not hasattr(core, "StereoObserver"):
    pytest.skip("_core built without vision", allow_module_level=True)

from rcc_supervisor.bench import vision as bench  # noqa: E402

REPO = Path(__file__).resolve().parents[2]
POSITION_TOL_M = 0.01  # the paper's alignment tolerance (§3.2.1), at every range 0.5-3 m


def heading_tol_deg(range_m: float) -> float:
    """0.75° up to 1.5 m, growing as range^3 beyond (stereo depth noise ~Z^2 and the discs'
    brightness ~1/Z^2: ~6° at 3 m, where the bench's p95 is ~2.5°)."""
    return 0.75 * max(1.0, (range_m / 1.5) ** 3)


@pytest.fixture(scope="module")
def config():
    return core.RccConfig()


@pytest.fixture(scope="module")
def geometry():
    return core.BeamGeometry()


def test_config_file_restates_every_vision_and_camera_default():
    loaded = core.load_config([str(REPO / "config" / "vision.toml")]).to_toml().splitlines()
    defaults = core.RccConfig().to_toml().splitlines()
    ours = [line for line in defaults if line.startswith(("vision.", "cameras."))]
    assert len(ours) > 60
    assert [line for line in loaded if line.startswith(("vision.", "cameras."))] == ours
    text = (REPO / "config" / "vision.toml").read_text()
    for line in ours:  # every key is written in the file (not just defaulted)
        assert line.split(".")[-1].split(" =")[0] in text


def test_bad_config_value_is_refused_naming_key_and_range():
    with pytest.raises(ValueError, match=r"vision\.detect\.epipolar_tolerance_px = 0 is out of range"):
        core.load_config([], ["vision.detect.epipolar_tolerance_px=0"])
    with pytest.raises(ValueError, match=r"cameras\.srr2k\.baseline_m = -0\.2 is out of range"):
        core.load_config([], ["cameras.srr2k.baseline_m=-0.2"])


def test_render_gives_two_uint8_images_of_the_camera_size(config, geometry):
    camera = config.cameras.srr
    renderer = core.StereoRenderer(camera, config.vision.render, 1)
    setup = bench.make_setup(1.5, 0.0, np.random.default_rng(1), geometry)
    left, right = renderer.render(setup.world_from_chassis, core.VisionScene(setup.beams, []))
    for image in (left, right):
        assert image.dtype == np.uint8
        assert image.shape == (camera.height_px, camera.width_px)
        assert image.max() > 100  # the discs are bright
    assert not np.array_equal(left, right)  # parallax
    bgr_left, _ = core.annotate_pair(left, right, *_observe(config, geometry, left, right), camera,
                                     geometry)
    assert bgr_left.shape == (camera.height_px, camera.width_px, 3)


def _observe(config, geometry, left, right):
    observer = core.StereoObserver(config.cameras.srr, config.vision, geometry)
    detection = observer.detect(left, right)
    return detection, observer.estimate(detection, core.EndSelection.LEFT)


def test_observe_repeated_counts_attempts_with_a_python_capture(config, geometry):
    observer = core.StereoObserver(config.cameras.srr, config.vision, geometry)
    dark = np.zeros((768, 1024), np.uint8)
    calls = []

    def capture():
        calls.append(1)
        return dark, dark

    obs = core.observe_repeated(observer, capture, core.EndSelection.LEFT, 4)
    assert not obs.valid and obs.reason_code == core.ReasonCode.BAD_IMAGE
    assert obs.attempts == 4 and len(calls) == 4
    assert math.isnan(obs.range_x_m)


# Derandomized (the same examples every run); RCC_VISION_EXAMPLES=N RCC_VISION_RANDOM=1 hunts
# with N fresh random examples.
@settings(max_examples=int(os.environ.get("RCC_VISION_EXAMPLES", "150")), deadline=None,
          derandomize=not os.environ.get("RCC_VISION_RANDOM"), database=None,
          suppress_health_check=[HealthCheck.too_slow])
@given(
    range_m=st.floats(0.5, 3.0),
    heading_deg=st.floats(-25.0, 25.0),
    lateral_m=st.floats(-0.3, 0.3),
    roll_deg=st.floats(-2.0, 2.0),
    pitch_deg=st.floats(-2.0, 2.0),
    seed=st.integers(0, 2**31),
    spots=st.lists(st.tuples(st.floats(-0.2, 0.05), st.floats(-0.05, 0.2), st.floats(-0.02, 0.02),
                             st.floats(0.003, 0.02)), max_size=3),
    hidden=st.sampled_from([0, 0, 0, 1, 2, 4, 3]),
)
def test_every_valid_observation_is_within_tolerance_of_truth(
        config, geometry, range_m, heading_deg, lateral_m, roll_deg, pitch_deg, seed, spots, hidden):
    beams = bench.structure_beams(geometry)
    beams[0].hidden_fiducials = hidden  # discs of the observed end that fell off
    top = beams[0].world_from_beam
    chassis = bench.place_rover(geometry, top, range_m, lateral_m, math.radians(heading_deg),
                                0.125, math.radians(roll_deg), math.radians(pitch_deg))
    # Clutter on and around the observed end: (along the beam from the grasp point, in front of
    # the face, height, radius).
    end = top @ np.array([-geometry.width_m / 2, geometry.length_m / 2 - geometry.grasp_inset_m, 0, 1])
    clutter = [core.ClutterSpot(end[:3] + np.array([-front, along, height]), radius)
               for along, front, height, radius in ((a, max(f, 0.0), h, r) for a, f, h, r in spots)]
    renderer = core.StereoRenderer(config.cameras.srr, config.vision.render, seed)
    observer = core.StereoObserver(config.cameras.srr, config.vision, geometry)
    left, right = renderer.render(chassis, core.VisionScene(beams, clutter))
    obs = observer.observe(left, right, core.EndSelection.LEFT)
    truth = core.truth_observation(chassis, top, geometry, True)
    if not obs.valid:
        assert obs.reason and obs.reason_code != core.ReasonCode.NONE
        assert math.isnan(obs.range_x_m)
        return
    assert hidden == 0, "an end with a missing disc cannot be the observed one"
    assert abs(obs.range_x_m - truth.range_x_m) <= POSITION_TOL_M
    assert abs(obs.lateral_y_m - truth.lateral_y_m) <= POSITION_TOL_M
    assert abs(math.degrees(obs.heading_rad - truth.heading_rad)) <= heading_tol_deg(truth.range_x_m)
    assert obs.left_end
    assert len(obs.points_m) in (3, 6)
    assert obs.delta_x_t_m == pytest.approx(obs.range_left_m - obs.range_right_m)
