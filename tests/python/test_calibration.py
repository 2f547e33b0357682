"""The camera-to-arm calibration (§3.1; rcc_supervisor/calibration, `rcc calibrate`).

Expectations, each physical:
  - a rover whose camera mount and arm are off by a known rigid error (mm, tenths of a degree)
    recovers the correction from the 9-pose plan within the stated accuracy: a target seen at the
    structure's ranges (0.8-1.6 m) lands within 0.5 mm of where the exact correction puts it,
    where uncalibrated it is more than 1 cm off; the fit's residual RMS stays under 0.15 mm;
  - an exact rover calibrates to (nearly) the identity: the procedure invents no correction;
  - three poses are the least plan, and fewer than two seen poses are refused;
  - the file it writes is a configuration layer: the mission's configuration then carries the
    estimate in its cameras' calib_*.
"""

from __future__ import annotations

import math
import tomllib
from pathlib import Path

import numpy as np
import pytest

from rcc_supervisor import _core
from rcc_supervisor.calibration import store
from rcc_supervisor.calibration.camera_arm import (CALIB_KEYS, HeldEnd, estimate, pose_plan,
                                                   transform_error_at)
from rcc_supervisor.calibration.procedure import believed_beam, calibrate_rover
from rcc_supervisor.calibration.rig import Build, SimulatedRig
from rcc_supervisor.commands.calibrate import TARGET_POINTS_M, ideal_correction

STATED_TARGET_ERROR_M = 0.5e-3   # the estimate against the exact correction, at 0.8-1.6 m
STATED_RMS_M = 0.15e-3           # the fit's residual with no stereo scale error
MOUNT_ERROR = (0.003, -0.002, 0.004, math.radians(0.3), math.radians(-0.25), math.radians(0.4))
ARM_ERROR_M = (0.002, -0.003, 0.0015)


@pytest.fixture(scope="module")
def config():
    loaded = _core.load_config([], [])
    return loaded, tomllib.loads(loaded.to_toml())


def _calibrate(config, rover, build, poses=None, seed=1):
    loaded, values = config
    rig = SimulatedRig(build, HeldEnd.from_config(values, rover), loaded.vision.render, believed_beam(values), seed)
    return calibrate_rover(loaded, values, rover, rig, poses)


@pytest.mark.parametrize("rover", ["srr", "srr2k"])
def test_the_calibration_recovers_an_injected_mount_and_arm_error(config, rover):
    loaded, _ = config
    build = Build.injected(loaded.cameras.of(rover), MOUNT_ERROR, ARM_ERROR_M)
    calibration = _calibrate(config, rover, build)
    exact = ideal_correction(build, loaded.cameras.of(rover))
    assert calibration.poses_used >= 6, "most of the plan's poses are in view"
    assert transform_error_at(np.eye(4), exact, TARGET_POINTS_M) > 0.01, "the injected error matters"
    assert transform_error_at(calibration.transform, exact, TARGET_POINTS_M) <= STATED_TARGET_ERROR_M
    assert calibration.rms_m <= STATED_RMS_M
    assert calibration.before_rms_m > 10 * calibration.rms_m


def test_an_exact_rover_calibrates_to_the_identity(config):
    loaded, _ = config
    calibration = _calibrate(config, "srr2k", Build.injected(loaded.cameras.of("srr2k"), (0.0,) * 6))
    assert transform_error_at(calibration.transform, np.eye(4), TARGET_POINTS_M) <= STATED_TARGET_ERROR_M
    assert calibration.rms_m <= STATED_RMS_M


def test_three_poses_are_the_least_plan_and_one_seen_pose_is_refused():
    assert len(pose_plan(3)) == 3
    with pytest.raises(ValueError):
        pose_plan(2)
    one = [np.array([[0.5, 0.1, 0.0], [0.5, 0.06, 0.0], [0.5, 0.0, 0.0]])]
    with pytest.raises(ValueError, match="at least 2"):
        estimate("srr", one, one, 3)


def test_the_mission_configuration_carries_the_calibration_file(config, tmp_path: Path):
    loaded, _ = config
    build = Build.injected(loaded.cameras.of("srr"), MOUNT_ERROR, ARM_ERROR_M)
    calibration = _calibrate(config, "srr", build, pose_plan(4))
    path = tmp_path / "calibration.toml"
    store.write(path, [calibration], 1)
    assert store.read_offsets(path)["srr"] == pytest.approx(calibration.offsets, abs=1e-9)
    mission = _core.load_config([str(path)], [])
    camera = mission.cameras.of("srr")
    assert [getattr(camera, k) for k in CALIB_KEYS] == pytest.approx(calibration.offsets, abs=1e-9)
    assert mission.cameras.of("srr2k").calib_yaw_rad == 0.0, "the other rover keeps its own"
