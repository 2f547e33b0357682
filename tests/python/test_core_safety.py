"""The safety monitor through the bindings: a sustained |T_Z| > 4.0 N·m or |F_Y| > 44.6 N stops
the rover, a shorter excursion never does, exactly at a threshold does not count, a non-finite
sample stops it at once, and the stop latches until reset (§3.2.2)."""

from __future__ import annotations

import math

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from rcc_supervisor import _core

# Reproducible examples, and no timing-based failures on a loaded machine.
PROPERTY = settings(
    max_examples=200, deadline=None, derandomize=True, suppress_health_check=[HealthCheck.too_slow]
)


def wrench(f_y: float = 0.0, t_z: float = 0.0) -> _core.Wrench:
    return _core.Wrench(force_n=[3.0, f_y, -30.0], torque_nm=[0.5, -0.5, t_z])


def on_axis(axis: str, value: float) -> _core.Wrench:
    return wrench(t_z=value) if axis == "torque" else wrench(f_y=value)


def threshold_config() -> _core.SafetyConfig:
    """The defaults without the stuck-sensor check: these tests feed synthetic noiseless samples
    (a real sensor is noisy; the stuck check has its own tests below)."""
    config = _core.SafetyConfig()
    config.stuck_samples = 0
    return config


@pytest.fixture
def dut() -> _core.SafetyMonitor:
    return _core.SafetyMonitor(threshold_config())


def test_defaults_are_the_papers_thresholds() -> None:
    config = _core.SafetyConfig()
    assert (config.max_torque_z_nm, config.max_force_y_n) == (4.0, 44.6)


@pytest.mark.parametrize(("axis", "limit", "expected"), [("torque", 4.0, _core.SafetyAxis.TORQUE_Z), ("force", 44.6, _core.SafetyAxis.FORCE_Y)])
@pytest.mark.parametrize("sign", [+1.0, -1.0])
def test_sustained_excursion_stops_and_a_spike_does_not(dut, axis, limit, expected, sign) -> None:
    n = _core.SafetyConfig().sustain_samples
    assert not dut.check(on_axis(axis, sign * 5 * limit))  # a single spike
    assert not any(dut.check(on_axis(axis, 0.0)) for _ in range(n))
    over = on_axis(axis, sign * 1.1 * limit)
    assert not any(dut.check(over) for _ in range(n - 1))
    assert dut.check(over)
    reason = dut.reason
    assert reason.axis == expected
    assert reason.value == pytest.approx(sign * 1.1 * limit)
    assert reason.threshold == limit
    assert reason.samples == n
    assert "for %d samples" % n in str(reason)


@pytest.mark.parametrize(("axis", "limit"), [("torque", 4.0), ("force", 44.6)])
def test_exactly_at_the_threshold_does_not_count_just_above_does(dut, axis, limit) -> None:
    for sign in (+1.0, -1.0):
        dut.reset()
        assert not any(dut.check(on_axis(axis, sign * limit)) for _ in range(1000))
        assert any(dut.check(on_axis(axis, sign * math.nextafter(limit, math.inf))) for _ in range(1000))


@pytest.mark.parametrize("bad", [math.nan, math.inf, -math.inf])
def test_non_finite_sample_stops_at_once(dut, bad) -> None:
    assert dut.check(_core.Wrench(force_n=[bad, 0.0, 0.0], torque_nm=[0.0, 0.0, 0.0]))
    assert dut.reason.axis == _core.SafetyAxis.NON_FINITE
    assert dut.reason.component == "force_n.x"


def test_stop_latches_until_reset(dut) -> None:
    n = _core.SafetyConfig().sustain_samples
    for _ in range(n):
        dut.check(wrench(f_y=-50.0))
    assert dut.tripped
    assert all(dut.check(wrench()) for _ in range(100))
    assert dut.reason.axis == _core.SafetyAxis.FORCE_Y
    dut.reset()
    assert not dut.tripped
    assert not dut.check(wrench())


def test_invalid_config_raises_naming_the_key() -> None:
    config = _core.SafetyConfig()
    config.sustain_samples = 0
    with pytest.raises(_core.ConfigError, match=r"safety\.sustain_samples = 0 is out of range; accepted: \[1, 10000\]"):
        _core.SafetyMonitor(config)


@PROPERTY
@given(
    axis=st.sampled_from(["torque", "force"]),
    limit=st.floats(0.01, 100.0),
    window=st.integers(1, 40),
    before=st.integers(0, 30),
    length=st.integers(1, 80),
    excess=st.lists(st.tuples(st.floats(1.0001, 10.0), st.sampled_from([-1.0, 1.0])), min_size=1, max_size=20),
    nominal=st.floats(0.0, 1.0),
)
def test_trips_on_any_sustained_excursion_and_never_on_a_shorter_one(
    axis, limit, window, before, length, excess, nominal
) -> None:
    config = threshold_config()
    config.sustain_samples = window
    if axis == "torque":
        config.max_torque_z_nm = limit
    else:
        config.max_force_y_n = limit
    dut = _core.SafetyMonitor(config)
    tripped_at = None
    samples = [on_axis(axis, nominal * limit) for _ in range(before)]
    for i in range(length):  # the excursion: every sample over the limit, signs mixed
        factor, sign = excess[i % len(excess)]
        samples.append(on_axis(axis, sign * factor * limit))
    samples += [on_axis(axis, -nominal * limit) for _ in range(2 * window)]
    for index, sample in enumerate(samples):
        if dut.check(sample) and tripped_at is None:
            tripped_at = index
    if length >= window:
        assert tripped_at == before + window - 1
        assert dut.reason.samples == window
    else:
        assert tripped_at is None


@PROPERTY
@given(values=st.lists(st.tuples(st.floats(-4.0, 4.0), st.floats(-44.6, 44.6)), min_size=1, max_size=300))
def test_never_trips_within_the_limits(values) -> None:
    dut = _core.SafetyMonitor(threshold_config())
    assert not any(dut.check(wrench(f_y=f_y, t_z=t_z)) for t_z, f_y in values)


def test_identical_samples_are_a_stuck_sensor_and_noise_is_not() -> None:
    config = _core.SafetyConfig()
    frozen = wrench(f_y=3.0, t_z=0.5)
    dut = _core.SafetyMonitor(config)
    assert not any(dut.check(frozen) for _ in range(config.stuck_samples - 1))
    assert dut.check(frozen)  # the stuck_samples-th identical sample latches
    assert dut.reason.axis == _core.SafetyAxis.STUCK and "stuck" in str(dut.reason)
    live = _core.SafetyMonitor(config)
    assert not any(live.check(wrench(f_y=3.0 + 1e-9 * (i % 2), t_z=0.5)) for i in range(1000))


def test_missing_samples_are_a_stale_sensor_and_a_sample_resets_the_count() -> None:
    config = _core.SafetyConfig()
    dut = _core.SafetyMonitor(threshold_config())
    for _ in range(5):
        assert not any(dut.missing() for _ in range(config.stale_samples - 1))
        assert not dut.check(wrench())
    assert not any(dut.missing() for _ in range(config.stale_samples - 1))
    assert dut.missing()
    assert dut.reason.axis == _core.SafetyAxis.STALE and "stale" in str(dut.reason)
