"""The vision tools: `rcc bench vision` writes its JSON shape, and the camera-to-arm calibration's
rigid fit refuses targets on one line (its recovery of a known error: test_calibration.py)."""

from __future__ import annotations

import argparse
import json

import pytest

core = pytest.importorskip("rcc_supervisor._core")
if not hasattr(core, "StereoObserver"):
    pytest.skip("_core built without vision", allow_module_level=True)

from rcc_supervisor.bench import vision as bench  # noqa: E402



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


def test_rigid_fit_refuses_collinear_targets():
    import numpy as np  # noqa: PLC0415

    from rcc_supervisor.calibration.camera_arm import fit_rigid  # noqa: PLC0415

    line = np.array([[0.0, y, 0.0] for y in (0.0, 0.1, 0.2, 0.3)])
    with pytest.raises(ValueError, match="collinear"):
        fit_rigid(line, line)
