"""The calibration file: what `rcc calibrate` writes and the mission reads (`rcc run --calibration
FILE`, `rcc build --calibration FILE`). A TOML layer of the configuration: per rover, its
[cameras.<rover>] calib_* (applied over config/vision.toml's identity); comments say how it was
measured (poses, residual) and on which build (the hardware seed).
"""

from __future__ import annotations

import tomllib
from pathlib import Path

from .camera_arm import CALIB_KEYS, Calibration


def to_toml(calibrations: list[Calibration], build: int | None) -> str:
    lines = ["# rcc calibrate: the camera-to-arm calibration (§3.1), one [cameras.<rover>] per rover.",
             f"# Measured on the rovers' build hardware seed {build}; valid for that build only."]
    for c in calibrations:
        lines += ["", f"# {c.rover}: {c.poses_used} of {c.poses_shown} arm poses seen; residual RMS "
                      f"{c.rms_m * 1e3:.3f} mm, worst {c.worst_m * 1e3:.3f} mm (uncalibrated {c.before_rms_m * 1e3:.3f} mm)",
                  f"[cameras.{c.rover}]"]
        lines += [f"{key} = {value:.9f}" for key, value in zip(CALIB_KEYS, c.offsets)]
    return "\n".join(lines) + "\n"


def write(path: Path, calibrations: list[Calibration], build: int | None) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(to_toml(calibrations, build), encoding="utf-8")


def read_offsets(path: Path) -> dict[str, tuple[float, ...]]:
    """{rover: offsets in CALIB_KEYS order} of a calibration file."""
    cameras = tomllib.loads(path.read_text(encoding="utf-8")).get("cameras", {})
    return {rover: tuple(float(section[k]) for k in CALIB_KEYS) for rover, section in cameras.items()}
