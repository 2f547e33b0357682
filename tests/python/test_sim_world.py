"""The simulated world through the bindings, as tests and tools use it: built from the loaded
config, stepped, commanded, read. Each test states the physics it expects.

Conventions: the wrench the beam exerts on the gripper, sensor frame x forward, y left, z up;
SRR on the left of the beam, SRR2K (the follower) on the right.
"""

from __future__ import annotations

import json
import math
import subprocess
import sys
import textwrap
import tomllib
from argparse import Namespace
from pathlib import Path

import pytest

from rcc_supervisor import _core

ROOT = Path(__file__).resolve().parents[2]
WORLD_TOML = ROOT / "config" / "world.toml"
SRR, SRR2K = _core.RoverId.SRR, _core.RoverId.SRR2K
G = 9.81


def world_from(overrides: list[str] | None = None):
    config = _core.load_config([str(WORLD_TOML)], list(overrides or []))
    return config, _core.make_world(config)


def mean_wrench(world, rover, samples: int, steps_per_sample: int = 2):
    force = [0.0, 0.0, 0.0]
    torque = [0.0, 0.0, 0.0]
    for _ in range(samples):
        world.step_n(steps_per_sample)
        w = world.read_wrench(rover)
        for k in range(3):
            force[k] += w.force_n[k] / samples
            torque[k] += w.torque_nm[k] / samples
    return force, torque


def test_world_toml_restates_every_world_default() -> None:
    defaults = {
        line.split(" = ")[0]: line.split(" = ")[1]
        for line in _core.RccConfig().to_toml().splitlines()
        if line.startswith("world.")
    }
    table = tomllib.loads(WORLD_TOML.read_text())
    for key in defaults:
        node = table
        for part in key.split("."):
            assert part in node, f"config/world.toml does not restate {key}"
            node = node[part]
    assert _core.load_config([str(WORLD_TOML)]).to_toml() == _core.RccConfig().to_toml()


def test_the_grippers_carry_the_beams_weight_read_through_the_noisy_sensor() -> None:
    """At rest the two vertical forces add up to -m·g (the beam pulls the grippers down); the
    sensor's noise averages out over 200 samples, its per-run bias stays (±1.5 N, 3 sigma)."""
    _, world = world_from()
    beam_mass_kg = tomllib.loads(WORLD_TOML.read_text())["world"]["beam"]["mass_kg"]
    fz = sum(mean_wrench(world, r, 200)[0][2] for r in (SRR, SRR2K))
    assert fz == pytest.approx(-beam_mass_kg * G, abs=2.5)


def test_sensor_saturates_at_its_range() -> None:
    """A sensor with a 5 N range reads the ~25 N load as exactly -5 N."""
    _, world = world_from(["world.ft_sensor.force_range_n=5"])
    world.step_n(10)
    assert world.read_wrench(SRR).force_n[2] == -5.0


def test_odometry_counts_the_commanded_drive_and_the_truth_falls_short() -> None:
    """Both rovers drive 20 s at 1 cm/s: the odometry (nominal radius, wheels' spin) says 20 cm;
    the chassis, slipping on sand, covers a few per cent less."""
    _, world = world_from()
    x0 = world.chassis_pose(SRR).position_m[0]
    for rover in (SRR, SRR2K):
        world.command_body_velocity(rover, _core.BodyVelocityCommand(0.01, 0.0, 0.0))
    world.step_n(round(20.0 / world.physics_dt_s()))
    odometry = world.odometry(SRR)
    assert odometry.x_m == pytest.approx(0.20, abs=0.002)
    travelled = world.chassis_pose(SRR).position_m[0] - x0
    assert 0.90 * odometry.x_m < travelled < odometry.x_m


def test_a_step_other_than_the_built_one_is_refused() -> None:
    _, world = world_from()
    with pytest.raises(ValueError):
        world.step(world.physics_dt_s() / 2)


HASH_SCRIPT = textwrap.dedent(
    """
    import sys
    from rcc_supervisor import _core
    config = _core.load_config([sys.argv[1]])
    world = _core.make_world(config)
    for rover in (_core.RoverId.SRR, _core.RoverId.SRR2K):
        world.command_body_velocity(rover, _core.BodyVelocityCommand(0.01, 0.0, 0.0))
    h = 14695981039346656037
    for _ in range(600):            # 60 s: 600 truth samples, 40 physics steps apart
        world.step_n(40)
        world.read_wrench(_core.RoverId.SRR2K)
        h = _core.hash_truth(world.truth(), h)
    print(h)
    """
)


def truth_hash_here() -> int:
    namespace: dict = {}
    code = HASH_SCRIPT.replace("print(h)", "RESULT = h")
    sys_argv, sys.argv = sys.argv, ["-", str(WORLD_TOML)]
    try:
        exec(compile(code, "<hash>", "exec"), namespace)
    finally:
        sys.argv = sys_argv
    return namespace["RESULT"]


def test_same_seed_gives_bit_identical_truth_in_another_process() -> None:
    """Determinism: the direct step (the default), no threading, ODE's generator seeded per
    world and saved/restored around every step; same seed and config give the same truth."""
    here = truth_hash_here()
    assert truth_hash_here() == here
    out = subprocess.run(
        [sys.executable, "-c", HASH_SCRIPT, str(WORLD_TOML)],
        check=True, capture_output=True, text=True, env=None,
    )
    assert int(out.stdout.strip()) == here


def test_delayed_leader_makes_positive_follower_torque() -> None:
    """Open loop, the follower (SRR2K, right) starting 2 s before the leader runs ahead by
    2 cm: the beam turns counter-clockwise and the follower's T_Z rises by ~1-2 N·m (the
    Table I phenomenon, here over a short 20 cm drive)."""
    sys.path.insert(0, str(ROOT / "tools"))
    import calibrate_world  # noqa: PLC0415

    result = calibrate_world.run_motion("drive", 0.2, 1.0, 2.0, 3, config_files=[str(WORLD_TOML)])
    assert 0.8 < result.mean < 3.0  # 2 cm of lead × k ≈ 0.7 N·m/cm
    assert not result.failed


def test_bench_sim_writes_the_issues_json(tmp_path: Path) -> None:
    from rcc_supervisor.bench import sim  # noqa: PLC0415

    out = tmp_path / "sim.json"
    args = Namespace(json=str(out), config=[str(WORLD_TOML)], overrides=[], distance_m=0.02, seed=1)
    assert sim.run(args) == 0
    result = json.loads(out.read_text())
    assert result["physics_dt_s"] == 0.005
    assert result["real_time_factor"] > 0.0
    assert result["us_per_physics_step"] > 0.0


def test_terrain_roughness_spectrum_falls_with_the_configured_exponent() -> None:
    # ISO 8608's form: the height PSD falls as n^-w. Measured along many lines of the pit (away
    # from the flattened pads), in the middle of the band, the log-log slope is -w within 0.5.
    import numpy as np

    config, world = world_from(["world.terrain.roughness_rms_m=0.005", "world.terrain.pad_radius_m=0",
                                "world.furrows.rms_m=0"])
    dx, n = 0.025, 512
    x = -6.4 + dx * np.arange(n)
    spectra = []
    for y in np.linspace(-6.0, 6.0, 40):
        h = np.array([world.terrain_height(float(xi), float(y)) for xi in x])
        h = (h - h.mean()) * np.hanning(n)
        spectra.append(np.abs(np.fft.rfft(h)) ** 2)
    psd = np.mean(spectra, axis=0)
    freq = np.fft.rfftfreq(n, dx)                       # cycles per metre
    band = (freq >= 1 / 1.6) & (freq <= 1 / 0.1)        # wavelengths 1.6 m .. 0.1 m
    slope = np.polyfit(np.log(freq[band]), np.log(psd[band]), 1)[0]
    assert abs(slope + 2.0) <= 0.5, slope
    rms = np.std([world.terrain_height(float(a), float(b)) for a in x[::8] for b in x[::8]])
    assert 0.003 <= rms <= 0.007, rms  # about the configured 5 mm RMS


def test_furrows_vary_across_their_heading_only() -> None:
    # A groomed pit's furrows run along their heading: the height is the same all along a furrow
    # and varies across it with the configured RMS; turned by 90°, the pattern turns with it.
    import numpy as np

    flat = ["world.terrain.roughness_rms_m=0", "world.terrain.pad_radius_m=0", "world.furrows.rms_m=0.004"]
    line = np.linspace(-6.0, 6.0, 241)
    for heading, along_x in ((0.0, True), (math.pi / 2, False)):
        _, world = world_from([*flat, f"world.furrows.heading_rad={heading}"])
        grid = np.array([[world.terrain_height(float(a), float(b)) if along_x else
                          world.terrain_height(float(b), float(a)) for a in line[::10]] for b in line])
        along = grid.std(axis=1).max()   # along each furrow
        across = grid[:, 0].std()        # across the furrows, 12 m
        assert along < 1e-4, (heading, along)
        assert 0.003 <= across <= 0.005, (heading, across)


def _chassis_roll_spread_deg(furrows_m: float, velocity_mps: tuple[float, float]) -> float:
    """σ of SRR's chassis roll over 30 s of a team motion on otherwise ideal sand, measured as
    tools/furrow_roll.py measures it (the world's own seed)."""
    sys.path.insert(0, str(ROOT / "tools"))
    import furrow_roll  # noqa: PLC0415

    return furrow_roll.spreads(None, furrows_m, velocity_mps)[0]


def test_a_crab_across_the_furrows_rolls_the_rovers_and_a_drive_along_them_does_not() -> None:
    # The crab-specific disturbance (docs/world.md, "Furrows"): crabbing at 2 cm/s across 4 mm
    # furrows the left and right wheels stand on different heights, and the chassis rolls by
    # ~1° (which moves the gripper along the beam by h·φ); driving along them it does not.
    crab_across = _chassis_roll_spread_deg(0.004, (0.0, 0.02))
    drive_along = _chassis_roll_spread_deg(0.004, (0.02, 0.0))
    crab_smooth = _chassis_roll_spread_deg(0.0, (0.0, 0.02))
    assert crab_across > 0.3, crab_across
    assert drive_along < 0.1, drive_along
    assert crab_smooth < 0.1, crab_smooth


def test_sand_looser_in_places_changes_how_far_a_wheel_slips() -> None:
    # The same drive on sand with and without the looseness field: a field of σ_ln = 0.5 changes
    # the distance lost to slip (1-3 % of 40 cm) by more than 1 mm, and the ideal sand by none.
    def shortfall(sigma):
        _, world = world_from([f"world.soil.slip_log_sigma={sigma}", "world.terrain.roughness_rms_m=0",
                               "world.furrows.rms_m=0"])
        start = world.truth().rovers[0].chassis.position_m[0]
        world.command_body_velocity(SRR, _core.BodyVelocityCommand(0.02, 0.0, 0.0))
        world.step_n(round(20.0 / world.physics_dt_s()))  # 20 s: 40 cm commanded
        return 0.4 - (world.truth().rovers[0].chassis.position_m[0] - start)
    base, loose = shortfall(0.0), shortfall(0.5)
    assert 0.0 < base < 0.04
    assert abs(loose - base) > 0.001, (base, loose)
