"""The follower's PI velocity law (Eq. 4-7) and its Fig. 4 signs, driven through the bindings.

Hand-computed anchors for both of the paper's gain sets, then Hypothesis properties over random
gains and error sequences: the step limit ΔV_MAX is never exceeded, |ΣE| never exceeds ΣE_MAX,
an unlimited tick is exactly Eq. 4, and a non-finite error never reaches the command.
"""

from __future__ import annotations

import math

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from rcc_supervisor import _core

VB = 0.02  # V_B = 2 cm/s, in m/s
TOL = 1e-12
LBF = 4.4482216152605  # N in one lbf: the paper's gains are (cm/s) per lbf and per lbf·in
LBF_IN = LBF * 0.0254  # N·m in one lbf·in
# Reproducible examples, and no timing-based failures on a loaded machine.
PROPERTY = settings(
    max_examples=200, deadline=None, derandomize=True, suppress_health_check=[HealthCheck.too_slow]
)

DRIVE, CRAB = _core.MotionAxis.DRIVE, _core.MotionAxis.CRAB
POS, NEG = _core.Direction.POSITIVE, _core.Direction.NEGATIVE
LEFT, RIGHT = _core.FollowerSide.LEFT, _core.FollowerSide.RIGHT


def wrench(f_y: float = 0.0, t_z: float = 0.0) -> _core.Wrench:
    return _core.Wrench(force_n=[2.0, f_y, -30.0], torque_nm=[0.1, -0.2, t_z])


# --- hand-computed anchors -------------------------------------------------------------------


def test_drive_gains_slow_a_right_follower_for_positive_torque_error() -> None:
    law = _core.PiVelocityLaw(_core.paper_drive_gains(), "control.drive")
    assert law.begin(-1, VB, VB)
    step = law.step(1.0 * LBF_IN)  # 0.02 − 0.004 (m/s per lbf·in)·1
    assert step.status == _core.PiStatus.UPDATED
    assert step.velocity_mps == pytest.approx(0.016, abs=TOL)
    assert step.integral == 0.0  # ΣE_MAX = 0 for drive


def test_crab_gains_accumulate_and_clamp_the_integral() -> None:
    gains = _core.paper_crab_gains()
    gains.max_step_cmps = 10.0  # let Eq. 4 show unlimited
    law = _core.PiVelocityLaw(gains)
    assert law.begin(+1, VB, VB)
    # In lbf: ΣE = 2, 4, 6, 6 (clamped): V = 0.02 + 0.006·2 + 0.0005·ΣE; ΣE is kept in N
    expected = [(2.0, 0.033), (4.0, 0.034), (6.0, 0.035), (6.0, 0.035)]
    for integral_lbf, velocity in expected:
        step = law.step(2.0 * LBF)
        assert step.integral == pytest.approx(integral_lbf * LBF, abs=TOL)
        assert step.velocity_mps == pytest.approx(velocity, abs=TOL)
    assert law.step(-1.0 * LBF).integral == pytest.approx(5.0 * LBF, abs=TOL)  # no wind-up beyond 6


def test_step_limit_applies_in_both_directions() -> None:
    gains = _core.paper_crab_gains()
    gains.max_step_cmps = 0.5  # a 0.5 cm/s step (the crab's default is 1.0): round numbers below
    law = _core.PiVelocityLaw(gains)
    assert law.begin(+1, VB, VB)
    up = law.step(2.0 * LBF)  # wants 0.033
    assert (up.unlimited_mps, up.velocity_mps, up.rate_limited) == (
        pytest.approx(0.033, abs=TOL),
        pytest.approx(0.025, abs=TOL),
        True,
    )
    assert law.begin(+1, VB, VB)
    down = law.step(-2.0 * LBF)  # wants 0.007
    assert down.velocity_mps == pytest.approx(0.015, abs=TOL)
    assert down.rate_limited


def test_gains_are_converted_to_si_once() -> None:
    crab = _core.paper_crab_gains()
    assert (crab.error_unit, crab.error_unit_si) == ("lbf", pytest.approx(LBF))
    si = _core.PiVelocityLaw(crab).gains
    assert si.kp_mps_per_unit == pytest.approx(0.006 / LBF)  # 0.135 (cm/s)/N
    assert si.ki_mps_per_unit == pytest.approx(0.0005 / LBF)
    assert si.integral_max == pytest.approx(6.0 * LBF)  # 26.7 N
    assert si.max_step_mps == pytest.approx(0.01)  # the crab's ΔV_MAX, 1.0 cm/s per tick
    drive = _core.paper_drive_gains()
    assert drive.error_unit == "lbfin"
    assert _core.to_si(drive).kp_mps_per_unit == pytest.approx(0.035403, abs=1e-6)  # 3.54 (cm/s)/(N·m)


def test_invalid_gain_raises_config_error_naming_the_key() -> None:
    gains = _core.paper_crab_gains()
    gains.ki_cmps_per_unit = -1.0
    with pytest.raises(_core.ConfigError, match=r"control\.crab\.ki_cmps_per_lbf = -1 is out of range"):
        _core.PiVelocityLaw(gains, "control.crab")


# --- the sign table (Fig. 4) -----------------------------------------------------------------

SIGN_TABLE = [
    (DRIVE, POS, RIGHT, -1),
    (DRIVE, NEG, RIGHT, +1),
    (DRIVE, POS, LEFT, +1),
    (DRIVE, NEG, LEFT, -1),
    (CRAB, NEG, RIGHT, -1),  # crab right: away from the leader
    (CRAB, POS, RIGHT, +1),  # crab left: toward the leader
    (CRAB, POS, LEFT, +1),  # away
    (CRAB, NEG, LEFT, -1),  # toward
]


@pytest.mark.parametrize(("axis", "direction", "side", "sign"), SIGN_TABLE)
def test_correction_sign_table(axis, direction, side, sign) -> None:
    assert _core.correction_sign(axis, direction, side) == sign


# Sign of T_Z − T_Z0 when the follower is ahead of the leader along its motion.
AHEAD_TORQUE = [(POS, RIGHT, +1.0), (NEG, RIGHT, -1.0), (POS, LEFT, -1.0), (NEG, LEFT, +1.0)]


LEVER_ARM_M = 0.1  # the tests' own lever arm, so the hand-computed values do not follow the default


@pytest.fixture
def follower() -> _core.FollowerVelocityController:
    config = _core.ControlConfig()
    config.lateral_force_lever_arm_m = LEVER_ARM_M
    dut = _core.FollowerVelocityController(config)
    assert dut.capture_reference(wrench(f_y=-6.0, t_z=0.9))
    return dut


@pytest.mark.parametrize(("direction", "side", "torque_sign"), AHEAD_TORQUE)
def test_follower_ahead_slows_and_behind_speeds_up(follower, direction, side, torque_sign) -> None:
    for ahead in (+1.0, -1.0):
        assert follower.begin_motion(DRIVE, direction, side, VB, VB)
        # E_D = ±1 lbf·in: Eq. 4 wants V_B ∓ 0.4 cm/s (inside ΔV_MAX, so also the command)
        v = follower.step(wrench(f_y=-6.0, t_z=0.9 + ahead * torque_sign * LBF_IN)).velocity_mps
        assert v == pytest.approx(VB - ahead * 0.004, abs=TOL)


@pytest.mark.parametrize("side", [LEFT, RIGHT])
@pytest.mark.parametrize("direction", [POS, NEG])
def test_compression_speeds_up_moving_away_and_slows_moving_toward(follower, side, direction) -> None:
    y_side = +1.0 if side == LEFT else -1.0
    moving_away = (direction == POS) == (side == LEFT)
    compression_force = -6.0 + 2.0 * y_side  # pushes the follower away from the leader
    assert follower.begin_motion(CRAB, direction, side, VB, VB)
    v = follower.step(wrench(f_y=compression_force, t_z=0.9)).unlimited_mps
    assert (v > VB) == moving_away


def test_captured_formation_is_zero_error(follower) -> None:
    assert follower.begin_motion(DRIVE, POS, RIGHT, VB, VB)
    assert follower.error(wrench(f_y=-6.0, t_z=0.9)) == pytest.approx(0.0, abs=TOL)
    assert follower.reference.torque_z0_nm == pytest.approx(0.9 - 0.1 * -6.0)


def test_lateral_force_torque_is_not_a_drive_error(follower) -> None:
    assert follower.begin_motion(DRIVE, POS, RIGHT, VB, VB)
    # +5 N of lateral force at the grasp point adds l·5 = 0.5 N·m to T_Z.
    assert follower.step(wrench(f_y=-1.0, t_z=1.4)).velocity_mps == pytest.approx(VB, abs=TOL)


def test_non_finite_wrench_holds_the_last_velocity(follower) -> None:
    assert follower.begin_motion(DRIVE, POS, RIGHT, VB, VB)
    v = follower.step(wrench(f_y=-6.0, t_z=1.9)).velocity_mps
    held = follower.step(wrench(f_y=math.nan, t_z=0.9))
    assert held.status == _core.PiStatus.HELD_NON_FINITE
    assert held.velocity_mps == v


# --- properties ------------------------------------------------------------------------------

gains_strategy = st.builds(
    lambda kp, ki, imax, step: (kp, ki, imax, step),
    st.floats(0.0, 100.0),
    st.floats(0.0, 100.0),
    st.floats(0.0, 1.0e4),
    st.floats(1.0e-3, 100.0),
)
errors_strategy = st.lists(
    st.one_of(
        st.floats(-500.0, 500.0),
        st.sampled_from([math.nan, math.inf, -math.inf]),
    ),
    min_size=1,
    max_size=60,
)


def make_law(gains) -> _core.PiVelocityLaw:
    kp, ki, imax, step = gains
    config = _core.PiGainsConfig()
    config.kp_cmps_per_unit, config.ki_cmps_per_unit = kp, ki
    config.integral_max, config.max_step_cmps = imax, step
    return _core.PiVelocityLaw(config)


@PROPERTY
@given(
    gains=gains_strategy,
    sign=st.sampled_from([-1, 1]),
    base=st.floats(0.0, 0.5),
    last=st.floats(-0.5, 0.5),
    errors=errors_strategy,
)
def test_step_limit_and_integral_bound_hold_for_any_errors(gains, sign, base, last, errors) -> None:
    law = make_law(gains)
    limit = law.gains.max_step_mps
    integral_max = law.gains.integral_max
    assert law.begin(sign, base, last)
    previous = last
    integral = 0.0
    for error in errors:
        step = law.step(error)
        assert math.isfinite(step.velocity_mps)
        assert abs(step.velocity_mps - previous) <= limit * (1 + 1e-12) + 1e-15
        assert abs(step.integral) <= integral_max
        if not math.isfinite(error):
            assert step.status == _core.PiStatus.HELD_NON_FINITE
            assert step.velocity_mps == previous
            assert step.integral == integral
        else:
            integral = min(max(integral + error, -integral_max), integral_max)
            v_new = base + sign * (law.gains.kp_mps_per_unit * error + law.gains.ki_mps_per_unit * integral)
            assert step.integral == pytest.approx(integral, rel=1e-12, abs=1e-12)
            assert step.unlimited_mps == pytest.approx(v_new, rel=1e-9, abs=1e-12)
            if not step.rate_limited:
                assert step.velocity_mps == step.unlimited_mps
        previous = step.velocity_mps


@PROPERTY
@given(gains=gains_strategy, base=st.floats(0.0, 0.5), last=st.floats(-0.5, 0.5))
def test_zero_error_reaches_the_base_speed_within_the_ramp_time(gains, base, last) -> None:
    law = make_law(gains)
    assert law.begin(+1, base, last)
    ticks = math.ceil(abs(base - last) / law.gains.max_step_mps) + 1
    for _ in range(ticks):
        v = law.step(0.0).velocity_mps
    assert v == pytest.approx(base, abs=1e-12)
