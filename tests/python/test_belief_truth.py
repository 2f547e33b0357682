"""Belief and truth apart ([world.errors], cpp/sim/include/rcc/sim/hardware_errors.h): the world
and its renderer use each rover's build as drawn; the software decides from its nominal config and
its own calibration only.

  - architecture: no file of the executive's control code (cpp/core, cpp/executive) and no module
    of the supervisor but the truth reports and the calibration's simulated rover names the
    world's error draws (their types, functions, config section or the rig that reads them);
  - behaviour: the supervisor's beliefs (the team geometry of Eq. 1-3, the calibration's held end,
    the site map) are the same whatever the build; the draws themselves do move the world (its
    arm, and where its storage rack and structure stand).
"""

from __future__ import annotations

import math
import re
import subprocess
import tomllib
from pathlib import Path

from rcc_supervisor import _core
from rcc_supervisor.alignment.geometry import TeamGeometry
from rcc_supervisor.calibration.camera_arm import HeldEnd
from rcc_supervisor.construction.site_map import SiteMap

ROOT = Path(__file__).resolve().parents[2]

# What names the draws: the C++ types and functions, their Python bindings, the [world.errors]
# section read from a config (world.errors, ["world"]["errors"], world.get("errors")), the hardware seed,
# and the calibration's rig (which reads them in simulation).
DRAW_NAMES = re.compile(
    r"hardware_errors|HardwareErrors|SiteErrors|camera_as_built|\bas_built\b|hardware_seed"
    r"|world(\s*\[\s*['\"]|\.get\(\s*['\"]|\.)errors\b"
    r"|\[\s*['\"]world['\"]\s*\]\s*(\[\s*['\"]|\.get\(\s*['\"])errors\b"
    r"|calibration\.rig\b|from \.rig\b|import rig\b|rcc/sim/")

# The supervisor modules allowed to read them: the truth reports and the calibration's simulated
# rover (and the command that hands that rover to the estimate).
TRUTH_SIDE = ("python/rcc_supervisor/mission/truth.py", "python/rcc_supervisor/calibration/rig.py",
              "python/rcc_supervisor/commands/calibrate.py", "python/rcc_supervisor/_core.pyi")


def tracked(*folders: str) -> list[Path]:
    listed = subprocess.run(["git", "ls-files", "--cached", "--others", "--exclude-standard", "--", *folders],
                            cwd=ROOT, capture_output=True, text=True, check=True).stdout.split()
    return [ROOT / name for name in listed if (ROOT / name).is_file()]


def readers_of_the_draws(paths: list[Path], allowed: tuple[str, ...] = ()) -> list[str]:
    found = []
    for path in paths:
        name = path.relative_to(ROOT).as_posix() if path.is_relative_to(ROOT) else path.name
        if name in allowed:
            continue
        for number, line in enumerate(path.read_text(errors="replace").splitlines(), 1):
            if DRAW_NAMES.search(line):
                found.append(f"{name}:{number}: {line.strip()}")
    return found


def test_the_executives_control_code_never_names_the_worlds_error_draws():
    code = [p for p in tracked("cpp/core", "cpp/executive") if p.suffix in (".h", ".cc")]
    assert len(code) > 50, "the executive's and core's sources were not found"
    found = readers_of_the_draws(code)
    assert not found, "the control code reads the world's build errors:\n" + "\n".join(found)


def test_the_supervisor_names_the_draws_only_in_its_truth_modules():
    modules = [p for p in tracked("python/rcc_supervisor") if p.suffix in (".py", ".pyi")]
    assert len(modules) > 50
    found = readers_of_the_draws(modules, TRUTH_SIDE)
    assert not found, "supervisor modules outside the truth side read the world's build errors:\n" + "\n".join(found)


def test_the_check_catches_a_module_that_reads_the_draws(tmp_path):
    # The scanner itself: each way of reaching the draws is caught.
    leaks = ['errors = _core.hardware_errors(config)', 'scale = values["world"]["errors"]["scale"]',
             "seed = world.get('errors', {})", "from .rig import Build", "cam = _core.camera_as_built(c, r)",
             '#include "rcc/sim/hardware_errors.h"', "site: _core.SiteErrors = draws.site"]
    for i, leak in enumerate(leaks):
        path = tmp_path / f"probe_{i}.py"
        path.write_text(leak + "\n")
        assert readers_of_the_draws([path]), leak
    clean = tmp_path / "clean.py"
    clean.write_text("range_errors_m = [d.errors for d in views]\nline = f\"{s['errors']:>7}\"\n")
    assert not readers_of_the_draws([clean])


def _values(overrides: list[str]) -> tuple[object, dict]:
    config = _core.load_config([], overrides)
    return config, tomllib.loads(config.to_toml())


def test_the_supervisors_beliefs_do_not_move_with_the_build_but_the_world_does():
    _, nominal = _values([])
    config, built = _values(["world.errors.scale=1", "world.errors.hardware_seed=4"])
    assert TeamGeometry.from_config(built) == TeamGeometry.from_config(nominal)
    assert SiteMap.from_settings(built) == SiteMap.from_settings(nominal)
    for rover in ("srr", "srr2k"):
        assert HeldEnd.from_config(built, rover) == HeldEnd.from_config(nominal, rover)
    # ... while the world is built another way: its arm stands millimetres off the design.
    world = _core.make_world(config)
    srr2k = _core.hardware_errors(config).of(_core.RoverId.SRR2K)
    assert abs(srr2k.arm_reach_m) > 1e-5
    assert world.hardware_errors().of(_core.RoverId.SRR2K).arm_reach_m == srr2k.arm_reach_m
    # ... and its structure stands off the map the supervisor keeps.
    site = world.hardware_errors().site
    assert 0.0 < abs(site.structure_yaw_rad) <= math.radians(2.0) + 1e-12
    wall0 = next(b for b in world.truth().beams if b.where == "structure")
    assert abs(wall0.pose.yaw_rad() - nominal["world"]["structure"]["yaw_rad"] - site.structure_yaw_rad) < 1e-9
