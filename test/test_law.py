"""The sliding law: Lyapunov decrease (eq. 19) with the exact derivatives, known answers."""

import math
import random

import numpy as np

from helpers import scenario
from sliding_force.core import mat2 as m2
from sliding_force.core.law import Reference, environment_state
from sliding_force.core.simulation import build_loop, simulate

EXAMPLE2 = {
    "environment__stiffness_model": "saturating",
    "environment__damping": [[3, -1], [-1, 3]],
    "controller__K_e_hat": [[1e4, -15], [-15, 1e4]],
    "controller__D_k": [[25, 2], [2, 25]],
    "controller__C_e_hat": [[1.5, -1], [-1, 1.5]],
    "controller__D_c": [[5, 5], [5, 5]],
    "controller__Lambda": 5.0,
}


def _vdot_margin(sc, n: int = 400, seed: int = 1) -> float:
    """max over random states of (V̇ − V̇_bound) / |V̇_bound|; eq. 19 says it is <= 0."""
    plant, ctrl = build_loop(sc)
    arm, Ks = plant.arm, plant.sensor.K_s
    Ksi = m2.inv(Ks)
    p = sc.controller
    rng = random.Random(seed)
    worst = -math.inf
    for _ in range(n):
        q = (sc.arm.q0[0] + rng.uniform(-.2, .2), sc.arm.q0[1] + rng.uniform(-.2, .2))
        dq = (rng.uniform(-1, 1), rng.uniform(-1, 1))
        x = (*q, *dq, rng.uniform(-.02, .02), rng.uniform(-.02, .02),
             rng.uniform(-.5, .5), rng.uniform(-.5, .5))
        ref = Reference((rng.uniform(-20, 20), rng.uniform(-20, 20)),
                        (rng.uniform(-5, 5), rng.uniform(-5, 5)))
        F = plant.contact_force(x)
        cart = arm.cartesian(q, dq)
        dxr = m2.mv(cart.J, dq)
        dF = m2.mv(Ks, m2.sub(dxr, (x[6], x[7])))  # exact Ḟ_s
        xe, dxe = environment_state(Ksi, arm.displacement(q), dxr, F, dF)
        u, s = ctrl.law(cart, dxr, F, dF, xe, dxe, ref, p.K_e_hat, p.D_k)
        d = plant.derivative(x, cart.joint_torque(u))
        ddq = (d[2], d[3])
        ddxr = m2.add(m2.mv(cart.J, ddq), m2.mv(arm.jacobian_dot(q, dq), dq))
        ddF = m2.mv(Ks, m2.sub(ddxr, (d[6], d[7])))
        sdot = tuple(ddF[i] - ref.ddF_d[i] + p.lam[i] * (dF[i] - ref.dF_d[i]) for i in range(2))
        h = 1e-6
        Hp = arm.cartesian((q[0] + h * dq[0], q[1] + h * dq[1]), dq).H_r
        Hm = arm.cartesian((q[0] - h * dq[0], q[1] - h * dq[1]), dq).H_r
        dH = tuple((a - b) / (2 * h) for a, b in zip(Hp, Hm, strict=True))
        vdot = (m2.dot(s, m2.mv(Ksi, sdot)) + m2.dot(dxr, m2.mv(cart.H_r, ddxr))
                + 0.5 * m2.dot(dxr, m2.mv(dH, dxr)))
        ns = math.hypot(*s)
        bound = (-(p.N[0] * s[0] ** 2 + p.N[1] * s[1] ** 2) / (ns + p.delta)
                 - m2.dot(dxr, m2.mv(p.G, dxr)))
        assert bound < 0
        worst = max(worst, (vdot - bound) / abs(bound))
    return worst


def test_vdot_equals_eq19_bound_with_an_exact_environment_model() -> None:
    sc = scenario(controller__K_e_hat=1000.0, controller__D_k=0.0)
    assert abs(_vdot_margin(sc)) < 1e-6


def test_vdot_below_eq19_bound_under_example1_uncertainty() -> None:
    assert _vdot_margin(scenario()) < 0.0


def test_vdot_below_eq19_bound_under_example2_uncertainty() -> None:
    assert _vdot_margin(scenario(**EXAMPLE2)) < 0.0


def test_paper_bound_is_not_a_bound_with_mixed_signs() -> None:
    """ERRATA 3: |a_1| + |a_2| under-estimates the uncertainty when signs mix."""
    sc = scenario(**EXAMPLE2, controller__bound="paper")
    law = build_loop(sc)[1].inner
    cx, kx = (0.4, -0.5), (30.0, -80.0)
    paper = law._uncertainty_bound(cx, kx, sc.controller.D_k)
    law.set_params(scenario(**EXAMPLE2).controller)
    true = law._uncertainty_bound(cx, kx, sc.controller.D_k)
    assert true[0] > paper[0] and true[1] > paper[1]


def test_exact_model_tracks_the_first_order_force_response() -> None:
    """With K̂_e = K_e and no uncertainty the force error decays as exp(−Λ t) (eq. 4)."""
    sc = scenario(controller__K_e_hat=1000.0, controller__D_k=0.0,
                  simulation__control_rate=20000.0, simulation__integration_step=5e-5)
    r = simulate(sc, duration=2.0)
    t = r.col("t")
    expected = 10.0 * (1.0 - np.exp(-1.5 * t))
    assert np.max(np.abs(r.col("F_x")[t > 0.05] - expected[t > 0.05])) < 0.1
