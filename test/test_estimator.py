"""The adaptive estimator (eqs. 24–34) on synthetic signals, where the answer is known."""

import math

import pytest

from sliding_force.core.estimator import EstimatorParams, StiffnessEstimator

EYE = (1.0, 0.0, 0.0, 1.0)


def _deflection(t: float, rich: bool = False) -> tuple[float, float]:
    """Quasi-static deflection (m) with a harmonic part on each axis (Appendix II)."""
    if rich:
        return (0.01 * math.sin(t), 0.01 * math.cos(1.3 * t))
    return (0.01 + 0.002 * math.sin(3 * t), 0.008 + 0.002 * math.cos(2 * t))


def _run(params: EstimatorParams, K: tuple, steps: int, T: float = 1e-3,
         K0=(1e4, 0.0, 0.0, 1e4), D0=(3.0, 0.0, 0.0, 3.0), rich: bool = False):
    est = StiffnessEstimator(params, K0, D0, EYE)
    for k in range(steps):
        t = k * T
        xe = _deflection(t, rich)
        F = (K[0] * xe[0] + K[1] * xe[1], K[2] * xe[0] + K[3] * xe[1])
        est.update(t, T, xe, (0.0, 0.0), F)
    return est


def test_plain_gradient_converges_for_a_decoupled_constant_stiffness() -> None:
    """Appendix II: decoupled K_e → the error converges; rate ≈ γ x_e² (ERRATA 8)."""
    est = _run(EstimatorParams(enabled=True, gamma=1e5, bound_update=False),
               (1e3, 0.0, 0.0, 1e3), 20000)
    assert est.K_hat[0] == pytest.approx(1e3, rel=1e-4)
    assert est.K_hat[3] == pytest.approx(1e3, rel=1e-4)
    # Known answer of the plain gradient: k̃(t) = k̃(0) exp(−γ ∫ x_e² dt).
    gamma, T, n = 100.0, 1e-3, 20000
    slow = _run(EstimatorParams(enabled=True, gamma=gamma, bound_update=False),
                (1e3, 0.0, 0.0, 1e3), n)
    integral = sum(_deflection(k * T)[0] ** 2 for k in range(n)) * T
    assert slow.K_hat[0] - 1e3 == pytest.approx(9e3 * math.exp(-gamma * integral), rel=1e-3)
    assert slow.K_hat[0] > 8e3  # γ = 100 with |x_e| ≈ 1 cm: a ~100 s time constant


def test_normalised_gradient_rate_does_not_depend_on_the_deflection() -> None:
    est = _run(EstimatorParams(enabled=True, gamma=50.0, normalised=True, bound_update=False),
               (1e3, 0.0, 0.0, 1e3), 1000)
    assert est.K_hat[0] == pytest.approx(1e3, rel=1e-6)


def test_symmetric_structure_identifies_a_coupled_stiffness() -> None:
    K = (500.0, -10.0, -10.0, 500.0)
    # A moderate rate: a high normalised gain slaves K̂ to the instantaneous solution of
    # e = 0 and the unexcited direction then converges slowly (seen at gamma = 200).
    est = _run(EstimatorParams(enabled=True, gamma=5.0, normalised=True, structure="symmetric",
                               bound_update=False), K, 60000, K0=(1e4, -15.0, -15.0, 1e4),
               rich=True)
    assert est.K_hat == pytest.approx(K, rel=1e-3, abs=0.05)


def test_bound_update_keeps_d_minus_abs_delta_constant() -> None:
    """Eqs. 30–32: d_k moves with |δ_k|, so it ends near d(0) − |δ(0)| (ERRATA 9)."""
    est = _run(EstimatorParams(enabled=True, gamma=50.0, normalised=True), (1e3, 0.0, 0.0, 1e3),
               2000)
    assert est.K_hat[0] == pytest.approx(1e3, rel=1e-6)
    # δ(0) = K/K̂(0) − 1 = −0.9, so d → 3 − 0.9 = 2.1 (not the paper's 0.25 and 1.1).
    assert est.D_k[0] == pytest.approx(2.1, abs=0.05)
    assert est.D_k[3] == pytest.approx(2.1, abs=0.05)


def test_disabled_or_not_yet_started_estimator_holds_its_estimate() -> None:
    est = _run(EstimatorParams(enabled=False), (1e3, 0.0, 0.0, 1e3), 100)
    assert est.K_hat == (1e4, 0.0, 0.0, 1e4)
    xe = 0.01 + 0.002 * math.sin(3 * 0.099)
    assert est.error[0] == pytest.approx(9e3 * xe, rel=1e-9)
    late = _run(EstimatorParams(enabled=True, gamma=50.0, normalised=True, start_time=5.0),
                (1e3, 0.0, 0.0, 1e3), 1000)
    assert late.K_hat == (1e4, 0.0, 0.0, 1e4)
