"""The controller's fail-safe pieces (core/safety.py), on known answers."""

import math

import pytest

from sliding_force.core.law import SlidingParams
from sliding_force.core.reference import ReferenceSignal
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


def test_simulate_applies_the_effort_limits_last() -> None:
    import numpy as np

    from helpers import SCENARIOS
    from sliding_force.core.scenario import load_scenario
    from sliding_force.core.simulation import simulate

    sc = load_scenario(SCENARIOS / "example1.yaml",
                       {"safety.max_effort": [6.0, 6.0], "safety.max_effort_rate": [0.5, 0.5],
                        "simulation.duration": 2.0})
    r = simulate(sc)
    tau = r.data[:, 13:15]
    assert np.abs(tau).max() <= 6.0 + 1e-12
    assert np.abs(np.diff(tau, axis=0)).max() <= 0.5 + 1e-12
    free = simulate(load_scenario(SCENARIOS / "example1.yaml", {"simulation.duration": 2.0}))
    assert np.abs(free.data[:, 13:15]).max() > 6.0  # the limits did bind


def test_live_gain_change_is_blended_without_a_jump() -> None:
    """A Λ step through SafeController.set_params moves the effort no more per period than
    the same change spread over blend_time does."""
    from helpers import SCENARIOS
    from sliding_force.core.law import Sample
    from sliding_force.core.scenario import load_scenario
    from sliding_force.core.simulation import build_loop

    sc = load_scenario(SCENARIOS / "example1.yaml", {"safety.blend_time": 0.05})
    plant, ctrl = build_loop(sc)
    x = plant.initial_state()
    taus, reference = [], ReferenceSignal(sc.reference)
    for k in range(3000):
        t = k * sc.period
        if k == 2000:
            from dataclasses import replace

            ctrl.set_params(replace(sc.controller, lam=(6.0, 6.0)))
        F = plant.contact_force(x)
        out = ctrl.update(t, Sample((x[0], x[1]), (x[2], x[3]), F), reference(t))
        taus.append(out.tau)
        x = plant.advance(x, out.tau, sc.period, sc.integration_step)
    assert ctrl.inner.params.lam == (6.0, 6.0)  # reached after the blend
    steps = [max(abs(a - b) for a, b in zip(p, q, strict=True))
             for p, q in zip(taus[1990:2100], taus[1991:2101], strict=True)]
    before = [max(abs(a - b) for a, b in zip(p, q, strict=True))
              for p, q in zip(taus[1900:1999], taus[1901:2000], strict=True)]
    assert max(steps) < 5 * max(before) + 1e-3


def test_derivative_uses_the_stamps_across_a_lost_sample() -> None:
    """kernel/law.py's backward difference (Ḟ_s, ẍ_e) divides by the time between stamps."""
    import numpy as np

    from sliding_force.core.kernel.law import differentiate

    state = np.zeros(6)  # last (2), last t, has-last, rate (2)
    differentiate(state, 0, 0.0, 0.0, 0.0, 1e-3, 1.0)
    assert differentiate(state, 0, 1e-3, 2e-3, 1e-3, 1e-3, 1.0) == pytest.approx((1.0, 2.0))
    # sample at 2 ms lost: the slope over 2 ms, not twice the slope
    assert differentiate(state, 0, 3e-3, 6e-3, 3e-3, 1e-3, 1.0) == pytest.approx((1.0, 2.0))
    # the first sample has no rate
    assert differentiate(np.zeros(6), 0, 1.0, 1.0, 0.0, 1e-3, 1.0) == (0.0, 0.0)
