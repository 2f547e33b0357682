"""The vision tools: `rcc bench vision` writes its JSON shape, and the camera-to-arm
calibration recovers a simulated mount error."""

from __future__ import annotations

import argparse
import importlib.util
import json
import math
import sys
from pathlib import Path

import pytest

core = pytest.importorskip("rcc_supervisor._core")
if not hasattr(core, "StereoObserver"):
    pytest.skip("_core built without vision", allow_module_level=True)

from rcc_supervisor.bench import vision as bench  # noqa: E402

REPO = Path(__file__).resolve().parents[2]


def test_bench_writes_the_issue_json_shape(tmp_path):
    parser = argparse.ArgumentParser()
    bench.add_arguments(parser)
    out = tmp_path / "vision.json"
    args = parser.parse_args(["--json", str(out), "--ranges-m", "1.5", "--headings-deg", "10",
                              "--trials", "4", "--timing-pairs", "2"])
    assert bench.run(args) == 0
    result = json.loads(out.read_text())
    for key in ("render_ms_median", "detect_ms_median", "aruco_detect_ms_median"):
        assert result[key] > 0.0
    (cell,) = result["accuracy"]
    assert cell["range_m"] == 1.5 and cell["heading_deg"] == 10
    for key in ("range_err_p95_m", "lateral_err_p95_m", "heading_err_p95_deg", "valid_fraction"):
        assert isinstance(cell[key], float)
    assert 0.0 <= cell["valid_fraction"] <= 1.0
    assert cell["valid_fraction"] > 0.0
    # A clear view at 1.5 m is far inside the vision targets even on four trials.
    assert cell["range_err_p95_m"] <= 0.005 and cell["lateral_err_p95_m"] <= 0.005


def _load_tool():
    spec = importlib.util.spec_from_file_location("calibrate_camera_arm",
                                                  REPO / "tools" / "calibrate_camera_arm.py")
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module  # dataclasses look their module up there
    spec.loader.exec_module(module)
    return module


def test_calibration_recovers_a_simulated_mount_error():
    tool = _load_tool()
    error = (0.008, -0.005, 0.004, math.radians(0.3), math.radians(-0.4), math.radians(0.5))
    offsets, report = tool.calibrate("srr", [], error, seed=11, verbose=False)
    for got, want in zip(offsets[:3], error[:3]):
        assert got == pytest.approx(want, abs=0.001)  # m
    for got, want in zip(offsets[3:], error[3:]):
        assert got == pytest.approx(want, abs=math.radians(0.05))
    assert report["rms_check_before_m"] > 0.005  # the error was visible ...
    assert report["rms_check_after_m"] < 0.0005  # ... and is gone on fresh views
    assert "calib_yaw_rad = " in tool.to_toml("srr", offsets)


def test_rigid_fit_refuses_collinear_targets():
    tool = _load_tool()
    import numpy as np  # noqa: PLC0415

    line = np.array([[0.0, y, 0.0] for y in (0.0, 0.1, 0.2, 0.3)])
    with pytest.raises(ValueError, match="collinear"):
        tool.fit_rigid(line, line)
