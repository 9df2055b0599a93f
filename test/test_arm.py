"""The 2-link arm: energy, skew symmetry, Cartesian model (eq. 3) against joint space."""

import math
import random

import pytest

from sliding_force.core import mat2 as m2
from sliding_force.core.arm import Arm, ArmParams

ARMS = [
    ArmParams(),
    ArmParams(lengths=(0.7, 0.4), masses=(3.0, 1.5), mass_model="rod", gravity=(0.0, -9.81)),
]


def _states(n: int, seed: int = 0):
    rng = random.Random(seed)
    for _ in range(n):
        yield (rng.uniform(-3, 3), rng.uniform(0.3, 2.8)), (rng.uniform(-2, 2), rng.uniform(-2, 2))


@pytest.mark.parametrize("params", ARMS)
def test_skew_symmetry_of_hdot_minus_2c(params: ArmParams) -> None:
    arm = Arm(params)
    h = 1e-6
    for q, dq in _states(200):
        Hp = arm.mass_matrix((q[0] + h * dq[0], q[1] + h * dq[1]))
        Hm = arm.mass_matrix((q[0] - h * dq[0], q[1] - h * dq[1]))
        Hdot = [(a - b) / (2 * h) for a, b in zip(Hp, Hm, strict=True)]
        C = arm.coriolis_matrix(q, dq)
        N = [Hdot[i] - 2 * C[i] for i in range(4)]
        assert abs(N[0]) < 1e-6 and abs(N[3]) < 1e-6
        assert abs(N[1] + N[2]) < 1e-6
        assert abs(N[1]) > 0 or dq == (0.0, 0.0)


@pytest.mark.parametrize("params", ARMS)
def test_energy_conserved_with_zero_effort(params: ArmParams) -> None:
    arm = Arm(params)
    x = (0.3, 1.2, 1.5, -2.0)

    def f(s):
        dd = arm.forward_dynamics((s[0], s[1]), (s[2], s[3]), (0.0, 0.0))
        return (s[2], s[3], dd[0], dd[1])

    def energy(s):
        return arm.kinetic_energy((s[0], s[1]), (s[2], s[3])) + arm.potential_energy((s[0], s[1]))

    e0, h = energy(x), 1e-3
    for _ in range(2000):
        k1 = f(x)
        k2 = f(tuple(a + h / 2 * b for a, b in zip(x, k1, strict=True)))
        k3 = f(tuple(a + h / 2 * b for a, b in zip(x, k2, strict=True)))
        k4 = f(tuple(a + h * b for a, b in zip(x, k3, strict=True)))
        x = tuple(a + h / 6 * (b + 2 * c + 2 * d + e)
                  for a, b, c, d, e in zip(x, k1, k2, k3, k4, strict=True))
    assert abs(energy(x) - e0) < 1e-6 * max(1.0, abs(e0))


def test_gravity_torque_is_gradient_of_potential() -> None:
    arm = Arm(ARMS[1])
    h = 1e-6
    for q, _ in _states(50):
        g = arm.gravity_torque(q)
        for i in range(2):
            qp, qm = list(q), list(q)
            qp[i] += h
            qm[i] -= h
            num = (arm.potential_energy(tuple(qp)) - arm.potential_energy(tuple(qm))) / (2 * h)
            assert g[i] == pytest.approx(num, abs=1e-5)


def test_jacobian_and_its_derivative_match_finite_differences() -> None:
    arm = Arm(ARMS[1])
    h = 1e-6
    for q, dq in _states(50):
        J = arm.jacobian(q)
        for i in range(2):
            qp, qm = list(q), list(q)
            qp[i] += h
            qm[i] -= h
            col = m2.scale(1 / (2 * h), m2.sub(arm.fk(tuple(qp)), arm.fk(tuple(qm))))
            assert (J[i], J[2 + i]) == pytest.approx(col, abs=1e-6)
        Jp = arm.jacobian((q[0] + h * dq[0], q[1] + h * dq[1]))
        Jm = arm.jacobian((q[0] - h * dq[0], q[1] - h * dq[1]))
        Jdot = arm.jacobian_dot(q, dq)
        assert Jdot == pytest.approx([(a - b) / (2 * h) for a, b in zip(Jp, Jm, strict=True)],
                                     abs=1e-5)


@pytest.mark.parametrize("params", ARMS)
def test_cartesian_model_matches_joint_space(params: ArmParams) -> None:
    """H_r ẍ + C_r ẋ + g_r = u with u = J⁻ᵀτ must reproduce the joint-space acceleration."""
    arm = Arm(params)
    rng = random.Random(3)
    for q, dq in _states(100, seed=1):
        tau = (rng.uniform(-20, 20), rng.uniform(-20, 20))
        ddq = arm.forward_dynamics(q, dq, tau)
        cart = arm.cartesian(q, dq)
        ddx = m2.add(m2.mv(cart.J, ddq), m2.mv(arm.jacobian_dot(q, dq), dq))
        dx = m2.mv(cart.J, dq)
        u = m2.mtv(cart.J_inv, tau)
        lhs = m2.add(m2.add(m2.mv(cart.H_r, ddx), m2.mv(cart.C_r, dx)), cart.g_r)
        assert lhs == pytest.approx(u, rel=1e-8, abs=1e-8)
        assert cart.joint_torque(u) == pytest.approx(tau, rel=1e-9, abs=1e-9)


def test_cartesian_inertia_at_the_default_pose_is_known() -> None:
    """Point masses, q = (0, π/2): H_r = diag(m2, m1 + m2) by hand."""
    cart = Arm(ArmParams()).cartesian((0.0, math.pi / 2), (0.0, 0.0))
    assert cart.H_r == pytest.approx((10.0, 0.0, 0.0, 20.0), abs=1e-9)


def test_bad_arm_parameters_are_rejected() -> None:
    with pytest.raises(ValueError, match="masses"):
        ArmParams(masses=(0.0, 1.0))
    with pytest.raises(ValueError, match="singular"):
        ArmParams(q0=(0.0, 0.0))
