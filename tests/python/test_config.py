"""The configuration through the bindings, exactly as the executive loads it: config/rcc.toml
restates the defaults, --set overrides are validated like the file, and every bad value raises
_core.ConfigError naming the key (and leaves the configuration unchanged)."""

from __future__ import annotations

import math
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from rcc_supervisor import _core

RCC_TOML = Path(__file__).resolve().parents[2] / "config" / "rcc.toml"
# Reproducible examples, and no timing-based failures on a loaded machine.
PROPERTY = settings(
    max_examples=100, deadline=None, derandomize=True, suppress_health_check=[HealthCheck.too_slow]
)


def test_rcc_toml_loads_to_the_defaults() -> None:
    assert _core.load_config([str(RCC_TOML)]).to_toml() == _core.RccConfig().to_toml()


def test_defaults_hold_the_papers_numbers() -> None:
    config = _core.load_config([str(RCC_TOML)])
    assert (config.control.drive.kp_cmps_per_unit, config.control.drive.ki_cmps_per_unit) == (0.4, 0.0)
    assert (config.control.crab.kp_cmps_per_unit, config.control.crab.ki_cmps_per_unit) == (0.6, 0.05)
    assert config.control.crab.integral_max == 6.0
    assert (config.safety.max_torque_z_nm, config.safety.max_force_y_n) == (4.0, 44.6)
    assert config.timing.ft_samples_per_action == 20
    assert config.timing.physics_steps_per_ft_sample() == 1  # 5 ms step, 5 ms F/T period


def test_overrides_apply_on_top_of_the_file() -> None:
    config = _core.load_config(
        [str(RCC_TOML)], ["control.crab.kp_cmps_per_lbf=0.8", "formation.leader=srr2k", "safety.sustain_samples=4"]
    )
    assert config.control.crab.kp_cmps_per_unit == 0.8
    assert config.formation.leader == "srr2k"
    assert config.safety.sustain_samples == 4


@pytest.mark.parametrize(
    ("override", "pattern"),
    [
        ("control.drive.kp=1", r"unknown key control\.drive\.kp\b"),
        ("safety.sustain_samples=2.5", r"safety\.sustain_samples = 2\.5 has the wrong type"),
        ("safety.max_force_y_n=nan", r"safety\.max_force_y_n = nan is not a finite number"),
        ("safety.max_force_y_n=inf", r"safety\.max_force_y_n = inf is not a finite number"),
        ("control.crab.ki_cmps_per_lbf=-0.05", r"control\.crab\.ki_cmps_per_lbf = -0\.05 is out of range; accepted: \[0, 100\]"),
        ("formation.leader=nobody", r"formation\.leader = \"nobody\" is not accepted; accepted: srr, srr2k"),
        ("timing.physics_dt_s=0.003", r"timing\.physics_dt_s = 0\.003 does not divide the F/T period"),
    ],
)
def test_bad_values_raise_config_error_naming_the_key(override, pattern) -> None:
    with pytest.raises(_core.ConfigError, match=pattern):
        _core.load_config([str(RCC_TOML)], [override])


def test_config_error_is_a_value_error() -> None:
    assert issubclass(_core.ConfigError, ValueError)


def test_failed_override_leaves_the_config_unchanged() -> None:
    config = _core.RccConfig()
    _core.apply_override(config, "safety.max_torque_z_nm=3.5")
    before = config.to_toml()
    for bad in ["safety.max_torque_z_nm=\"high\"", "safety.no_such=1", "safety.sustain_samples=1.5", "safety"]:
        with pytest.raises(_core.ConfigError):
            _core.apply_override(config, bad)
    assert config.to_toml() == before
    assert config.safety.max_torque_z_nm == 3.5


def test_failed_document_applies_none_of_its_keys() -> None:
    config = _core.RccConfig()
    with pytest.raises(_core.ConfigError, match=r"safety\.sustain_samples"):
        _core.apply_toml(config, "[safety]\nmax_torque_z_nm = 1.0\nsustain_samples = 'x'\n", "test")
    assert config.safety.max_torque_z_nm == 4.0


@PROPERTY
@given(value=st.floats(allow_nan=True, allow_infinity=True))
def test_torque_threshold_is_accepted_exactly_within_its_range(value) -> None:
    text = "nan" if math.isnan(value) else ("inf" if value == math.inf else ("-inf" if value == -math.inf else repr(value)))
    override = f"safety.max_torque_z_nm={text}"
    if math.isfinite(value) and 0.01 <= value <= 100.0:
        assert _core.load_config([], [override]).safety.max_torque_z_nm == value
    else:
        with pytest.raises(_core.ConfigError, match=r"safety\.max_torque_z_nm = "):
            _core.load_config([], [override])


def test_non_ascii_outside_comments_is_refused_before_toml_parses_it():
    # toml++ 3.3.0 reaches undefined behaviour on such a character (found by tests/fuzz).
    config = _core.RccConfig()
    for text in ['formation.leader = "sr\u00b7r"', "timing.physics_dt_s = 0.0025 \u00a7", 'x = "\u00e9']:
        with pytest.raises(_core.ConfigError, match=r"non-ASCII character outside a comment \(line 1"):
            _core.apply_toml(config, text, "test")
    _core.apply_toml(config, "# N\u00b7m, \u00a73.2.2\nsafety.max_torque_z_nm = 3.0 # N\u00b7m\n", "test")
    assert config.safety.max_torque_z_nm == 3.0
