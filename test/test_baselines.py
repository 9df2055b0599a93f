"""Baseline force controllers (core/baselines.py): known answers on a linear environment,
invariants, and that selecting the sliding law changes nothing."""

from __future__ import annotations

import json
import math

import pytest

from helpers import SCENARIOS, scenario
from sliding_force.core.arm import Arm
from sliding_force.core.baselines import (
    AdmittanceController,
    AdmittanceParams,
    PIForceController,
    PIParams,
)
from sliding_force.core.law import Reference, Sample, SlidingForceController
from sliding_force.core.scenario import ScenarioError, load_scenario
from sliding_force.core.simulation import build_loop, simulate, summary

EX1 = SCENARIOS / "example1.yaml"
# summary(simulate(example1.yaml)) recorded before controller.type existed
# example1's summary before the baselines existed (and before the loop was compiled: the
# steady-state error is at the 1e-6 % rounding level, so it is bounded, not compared)
EX1_BEFORE = {"sse": 1e-5, "settling": (1.049, 1.179),
              "chattering": (0.0010476659558129597, 0.0006601562596753041)}


def _final(res, col: str) -> float:
    return float(res.col(col)[-1])


def test_sliding_type_is_the_unchanged_law():
    sc = load_scenario(EX1, {"simulation.duration": 3.0})
    assert sc.controller_type == "sliding"
    assert isinstance(build_loop(sc)[1].inner, SlidingForceController)
    a = simulate(sc)
    b = simulate(load_scenario(EX1, {"simulation.duration": 3.0, "controller.type": "sliding"}))
    assert (a.data == b.data).all()


def test_example1_summary_equals_the_recorded_one():
    s = summary(simulate(load_scenario(EX1)))
    ax = s["axes"]
    assert max(a["steady_state_error_pct"] for a in ax) < EX1_BEFORE["sse"]
    assert tuple(a["settling_time_s"] for a in ax) == EX1_BEFORE["settling"]
    assert tuple(a["chattering_pp_N"] for a in ax) == pytest.approx(EX1_BEFORE["chattering"],
                                                                    rel=0.01)


def test_pi_steady_state_error_goes_to_zero_on_a_linear_environment():
    sc = scenario(**{"controller__type": "pi", "environment__stiffness": 2000.0,
                     "environment__damping": 20.0, "reference__kind": "step",
                     "reference__value": [5.0, 8.0]})
    s = summary(simulate(sc, duration=8.0))
    assert not s["diverged"] and s["controller_type"] == "pi"
    for a in s["axes"]:
        assert a["steady_state_error_pct"] < 1e-3 and a["settling_time_s"] is not None
    assert s["stiffness_estimate"] is None and s["stiffness_error_pct"] is None


@pytest.mark.parametrize("K", [0.0, 500.0])
def test_admittance_steady_state_is_the_virtual_balance(K: float):
    # K x_c = F_d − F_s and x_r = x_c at rest; with contact stiffness k_c (sensor and
    # environment in series) F_s = k_c x_c, so F_s = F_d k_c / (K + k_c).
    k_s, k_e, F_d = 1.0e4, 1.0e3, 10.0
    sc = scenario(**{"controller__type": "admittance", "admittance__stiffness": K,
                     "environment__stiffness": k_e, "environment__damping": 30.0,
                     "reference__kind": "step", "reference__value": F_d})
    plant, ctrl = build_loop(sc)
    res = simulate(sc, duration=8.0)
    k_c = k_s * k_e / (k_s + k_e)
    want = F_d * k_c / (K + k_c)
    for ax in "xy":
        assert _final(res, f"F_{ax}") == pytest.approx(want, rel=1e-4)
    # the balance itself, on a controller run to the same end state
    F = (_final(res, "F_x"), _final(res, "F_y"))
    x_c = (F_d - F[0]) / K if K else None
    if x_c is not None:
        assert _final(res, "xe_x") + F[0] / k_s == pytest.approx(x_c, rel=1e-3)


def test_baselines_zero_the_sliding_signals_and_return_tau_jt_u():
    sc = scenario()
    arm = Arm(sc.arm)
    K_s = (1.0e4, 0.0, 0.0, 1.0e4)
    q, dq = (0.01, 1.55), (0.1, -0.2)
    for ctrl in (PIForceController(arm, K_s, PIParams(), 1e-3),
                 AdmittanceController(arm, K_s, AdmittanceParams(), 1e-3)):
        out = ctrl.update(0.0, Sample(q, dq, (1.0, 2.0)), Reference((10.0, 10.0)))
        assert out.s == (0.0, 0.0) and out.K_hat == (0.0,) * 4 and out.D_k == (0.0,) * 4
        assert out.estimator_error == (0.0, 0.0)
        J = arm.jacobian(q)
        assert out.tau == pytest.approx((J[0] * out.u[0] + J[2] * out.u[1],
                                         J[1] * out.u[0] + J[3] * out.u[1]))
        assert all(math.isfinite(v) for v in (*out.tau, *out.x_e, *out.dx_e))


def test_pi_anti_windup_and_reset():
    sc = scenario()
    c = PIForceController(Arm(sc.arm), (1e4, 0, 0, 1e4), PIParams(K_i=(10.0, 10.0),
                          integral_limit=5.0), 1e-3)
    q0 = sc.arm.q0
    for _ in range(2000):   # 1 s of a 100 N error: unclamped K_i∫e would be 1000 N
        out = c.update(0.0, Sample(q0, (0.0, 0.0), (0.0, 0.0)), Reference((100.0, 100.0)))
    assert 10.0 * c.integral[0] == pytest.approx(5.0)
    assert out.u[0] == pytest.approx(100.0 + 3.0 * 100.0 + 5.0)
    c.set_params(PIParams(K_i=(10.0, 10.0), integral_limit=1.0))
    assert 10.0 * c.integral[0] == pytest.approx(1.0)
    with pytest.raises(TypeError, match="PIParams"):
        c.set_params(sc.controller)  # type: ignore[arg-type]
    c.reset()
    assert c.integral == (0.0, 0.0)


def test_admittance_yields_to_excess_force():
    sc = scenario()
    c = AdmittanceController(Arm(sc.arm), (1e4, 0, 0, 1e4), AdmittanceParams(), 1e-3)
    q0 = sc.arm.q0
    c.update(0.0, Sample(q0, (0.0, 0.0), (20.0, 5.0)), Reference((10.0, 10.0)))
    assert c.v_c[0] < 0.0 < c.v_c[1]   # F_s > F_d: retreat; F_s < F_d: advance
    c.reset()
    assert c.x_c == (0.0, 0.0) and c.v_c == (0.0, 0.0)


def test_scenario_selects_and_validates_the_baselines(tmp_path):
    assert scenario(controller__type="pi").law_params == PIParams()
    assert scenario(controller__type="admittance").law_params == AdmittanceParams()
    assert scenario().law_params == scenario().controller
    bad = tmp_path / "bad.yaml"
    bad.write_text(EX1.read_text() + "admittance:\n  mass: [0.0, 1.0]\n")
    with pytest.raises(ScenarioError, match="bad.yaml: admittance.mass"):
        load_scenario(bad)
    bad.write_text(EX1.read_text().replace("controller:\n", "controller:\n  type: pid\n"))
    with pytest.raises(ScenarioError, match="controller.type: must be one of"):
        load_scenario(bad)


def test_continuous_mode_refuses_a_baseline():
    from sliding_force.core.continuous import simulate_continuous

    with pytest.raises(ValueError, match="sliding law only"):
        simulate_continuous(scenario(controller__type="pi"), duration=0.01)


def test_default_gains_work_on_example1_at_1khz():
    for kind in ("pi", "admittance"):
        s = summary(simulate(load_scenario(EX1, {"controller.type": kind}), duration=4.0))
        assert not s["diverged"], kind
        for a in s["axes"]:
            assert a["steady_state_error_pct"] < 0.2 and a["settling_time_s"] < 2.5, (kind,
                                                                                     json.dumps(a))
