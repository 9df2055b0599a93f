"""The controller's fail-safe pieces (core/safety.py), on known answers."""

import math

import pytest

from sliding_force.core.law import SlidingParams
from sliding_force.core.safety import (
    EffortLimiter,
    GainBlender,
    SafeEffort,
    SafetyParams,
    Watchdog,
    input_problem,
)


def test_input_problem_names_non_finite_and_impossible_values() -> None:
    assert input_problem((1.0, -2.0), 10.0, "force") == ""
    assert input_problem((math.nan, 0.0), 10.0, "force") == "non-finite force"
    assert input_problem((0.0, math.inf), 10.0, "force") == "non-finite force"
    assert "beyond" in input_problem((0.0, 11.0), 10.0, "force")


def test_watchdog_goes_stale_after_the_timeout_and_recovers() -> None:
    w = Watchdog(3)
    assert not w.stale  # never seen: not stale (start-up is not a fault)
    w.fresh()
    for _ in range(2):
        w.tick()
    assert not w.stale
    w.tick()
    assert w.stale
    w.fresh()
    assert not w.stale


def test_safe_effort_holds_then_decays_or_is_zero() -> None:
    hd = SafeEffort(SafetyParams(hold_time=0.01, decay_time=0.02))
    assert hd((2.0, -4.0), 0.005) == (2.0, -4.0)
    assert hd((2.0, -4.0), 0.03) == pytest.approx((2.0 * math.exp(-1), -4.0 * math.exp(-1)))
    assert SafeEffort(SafetyParams(safe_mode="zero"))((2.0, -4.0), 0.0) == (0.0, 0.0)


def test_effort_limiter_saturates_and_rate_limits() -> None:
    lim = EffortLimiter(SafetyParams(max_effort=(5.0, 5.0), max_effort_rate=(1.0, 2.0)), 1e-3)
    assert lim((10.0, -10.0)) == (1.0, -2.0)  # rate: 1 and 2 N·m per ms
    for _ in range(10):
        out = lim((10.0, -10.0))
    assert out == (5.0, -5.0)  # saturation
    assert lim((math.copysign(0.0, 1), 0.0)) == (4.0, -3.0)


def test_gain_blender_moves_linearly_and_switches_modes_at_once() -> None:
    old = SlidingParams(lam=(1.0, 1.0), delta=100.0)
    new = SlidingParams(lam=(3.0, 5.0), delta=300.0, switching="saturation")
    b = GainBlender(old)
    b.start(new, 0.1)
    mid = b.value(0.05)
    assert mid.lam == pytest.approx((2.0, 3.0))
    assert mid.delta == pytest.approx(200.0)
    assert mid.switching == "saturation"
    assert b.value(0.06) == new and not b.active
    b.start(old, 0.0)
    assert b.value(0.0) == old


def test_bad_safety_parameters_are_refused() -> None:
    with pytest.raises(ValueError, match="safe_mode"):
        SafetyParams(safe_mode="explode")
    with pytest.raises(ValueError, match="effort limits"):
        SafetyParams(max_effort=(0.0, 1.0))
