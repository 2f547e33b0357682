"""The site map's error (docs/belief.md): the world stands the storage rack and the structure off
the map the supervisor keeps (config world.storage, world.structure), and the mission finds both by
vision.

  - the draw: at scale 1 the site's error is the configured σ's draw, within ±10 cm and ±2°; the
    supervisor's map is the same at scale 0 and at scale 1;
  - the mission over real LCM (`rcc run`), the rovers' builds on and the site 8 cm and 1.5° off the
    map at its largest component: seated by vision and by truth, within a centimetre of the slot
    where the world stands it (SIM_TRUTH's structure, not the map's).
"""

from __future__ import annotations

import json
import math
import tomllib
from pathlib import Path

import pytest

from rcc_supervisor import _core, cli
from rcc_supervisor.construction.site_map import SiteMap

# Hardware seed 3 scaled to 8 cm and 1.5 deg: the storage 7.3 cm toward the structure and turned
# 1.5 deg, the structure 8.0 cm toward the storage, 5.7 cm to the left and turned -0.9 deg; the
# transport's leg, planned on the map, ends 15 cm nearer the structure than planned.
HARDWARE_SEED = 3
UNIT_POSITION_SIGMA_M = 0.1
UNIT_HEADING_SIGMA_RAD = 0.01


def site_draw(overrides: list[str]):
    return _core.hardware_errors(_core.load_config([], overrides)).site


def positions_m(site) -> list[float]:
    return [site.storage_x_m, site.storage_y_m, site.structure_x_m, site.structure_y_m]


def headings_rad(site) -> list[float]:
    return [site.storage_yaw_rad, site.structure_yaw_rad]


def site_error(hardware_seed: int, position_m: float, heading_rad: float) -> list[str]:
    """Overrides that turn the errors on with hardware seed `hardware_seed` and set the site's σ so
    that its largest position component is `position_m` and its largest heading `heading_rad` (a
    draw is its σ times a unit normal the seed fixes)."""
    base = ["world.errors.scale=1", f"world.errors.hardware_seed={hardware_seed}"]
    unit = site_draw([*base, f"world.errors.site_position_sigma_m={UNIT_POSITION_SIGMA_M}",
                      f"world.errors.site_heading_sigma_rad={UNIT_HEADING_SIGMA_RAD}"])
    n_position = max(map(abs, positions_m(unit))) / UNIT_POSITION_SIGMA_M
    n_heading = max(map(abs, headings_rad(unit))) / UNIT_HEADING_SIGMA_RAD
    return [*base, f"world.errors.site_position_sigma_m={position_m / n_position!r}",
            f"world.errors.site_heading_sigma_rad={heading_rad / n_heading!r}"]


def test_the_site_draw_is_bounded_and_the_supervisors_map_stays_nominal():
    assert not any(positions_m(site_draw([])) + headings_rad(site_draw([])))
    for seed in range(1, 41):
        site = site_draw(["world.errors.scale=1", f"world.errors.hardware_seed={seed}"])
        assert max(map(abs, positions_m(site))) <= 0.1 + 1e-12
        assert max(map(abs, headings_rad(site))) <= math.radians(2.0) + 1e-12
    nominal = tomllib.loads(_core.load_config([], []).to_toml())
    built = tomllib.loads(_core.load_config([], site_error(HARDWARE_SEED, 0.08, math.radians(1.5))).to_toml())
    assert SiteMap.from_settings(built) == SiteMap.from_settings(nominal)


def test_site_error_sets_the_largest_components():
    site = site_draw(site_error(HARDWARE_SEED, 0.08, math.radians(1.5)))
    assert max(map(abs, positions_m(site))) == pytest.approx(0.08, abs=1e-12)
    assert max(map(abs, headings_rad(site))) == pytest.approx(math.radians(1.5), abs=1e-12)


@pytest.mark.integration
@pytest.mark.slow
def test_the_mission_finds_a_site_8_cm_and_1_5_degrees_off_its_map(lcm_url, tmp_path):
    argv = ["run", "--lcm-url", lcm_url, "--runs-dir", str(tmp_path), "--seed", "7"]
    for assignment in site_error(HARDWARE_SEED, 0.08, math.radians(1.5)):
        argv += ["--set", assignment]
    code = cli.main(argv)
    (run_dir,) = list(Path(tmp_path).iterdir())
    summary = json.loads((run_dir / "summary.json").read_text())
    assert code == 0 and summary["outcome"] == "success", summary["reason"]
    assert summary["seated"] is True and summary["seated_by_truth"] is True
    assert max(summary["alignment_error_m"].values()) <= 0.01, summary["alignment_error_m"]
    steps = [s["step"] for s in summary["steps"]]
    assert steps == ["storage", "grasp", "transport", "phase1", "phase2", "place", "verify", "depart"]
