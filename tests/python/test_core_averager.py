"""The F/T averager through the bindings: one mean wrench per action tick, the mean of exactly
that tick's samples (20 at the default rate), partial ticks never output."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from rcc_supervisor import _core

# Reproducible examples, and no timing-based failures on a loaded machine.
PROPERTY = settings(
    max_examples=200, deadline=None, derandomize=True, suppress_health_check=[HealthCheck.too_slow]
)


def sample(values) -> _core.Wrench:
    return _core.Wrench(force_n=values[:3], torque_nm=values[3:])


def test_default_rate_averages_twenty_samples() -> None:
    dut = _core.FtAverager(_core.TimingConfig().ft_samples_per_action)
    ready = [dut.add(sample([k, -k, 1.0, 0.0, 0.0, 0.1 * k])) for k in range(1, 21)]
    assert ready == [False] * 19 + [True]
    np.testing.assert_allclose(dut.mean.force_n, [10.5, -10.5, 1.0], atol=1e-12)
    np.testing.assert_allclose(dut.mean.torque_nm, [0.0, 0.0, 1.05], atol=1e-12)


def test_reset_discards_a_partial_tick() -> None:
    dut = _core.FtAverager(20)
    for _ in range(15):
        dut.add(sample([100.0] * 6))
    assert dut.pending == 15
    dut.reset()
    outputs = [dut.add(sample([2.0] * 6)) for _ in range(20)]
    assert outputs.count(True) == 1 and outputs[-1]
    np.testing.assert_allclose(dut.mean.force_n, [2.0] * 3)


def test_out_of_range_sample_count_names_the_key() -> None:
    with pytest.raises(_core.ConfigError, match=r"timing\.ft_samples_per_action = 0"):
        _core.FtAverager(0)


@PROPERTY
@given(
    n=st.integers(1, 40),
    data=st.lists(st.lists(st.floats(-200.0, 200.0), min_size=6, max_size=6), min_size=0, max_size=200),
)
def test_one_output_per_n_samples_equal_to_that_blocks_mean(n, data) -> None:
    dut = _core.FtAverager(n)
    for index, values in enumerate(data):
        ready = dut.add(sample(values))
        assert ready == ((index + 1) % n == 0)
        if ready:
            block = np.array(data[index + 1 - n : index + 1])
            np.testing.assert_allclose(dut.mean.force_n, block[:, :3].mean(axis=0), rtol=1e-9, atol=1e-9)
            np.testing.assert_allclose(dut.mean.torque_nm, block[:, 3:].mean(axis=0), rtol=1e-9, atol=1e-9)
    assert dut.ticks == len(data) // n
    assert dut.pending == len(data) % n
