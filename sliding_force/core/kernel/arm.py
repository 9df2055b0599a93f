"""Two-link planar arm, compiled: kinematics, joint-space dynamics and eq. 3's Cartesian model.

``a`` is any array that starts with the shared block of :mod:`.layout` (P or C). Angles in
rad, lengths in m, matrices row-major 2×2 tuples. q1 from the base x axis, q2 relative to
link 1; x_r = fk(q) − fk(q0) (the paper's displacement from the contact point).
"""

from __future__ import annotations

import math

from .jit import jit
from .layout import A_A, A_B, A_C, GX, GY, L1, L2, LC1, LC2, M1, M2, X0


@jit
def inv2(m0: float, m1: float, m2: float, m3: float) -> tuple[float, float, float, float]:
    det = m0 * m3 - m1 * m2
    return (m3 / det, -m1 / det, -m2 / det, m0 / det)


@jit
def mm2(a, b) -> tuple[float, float, float, float]:
    return (a[0] * b[0] + a[1] * b[2], a[0] * b[1] + a[1] * b[3],
            a[2] * b[0] + a[3] * b[2], a[2] * b[1] + a[3] * b[3])


@jit
def elbow(a, q1: float) -> tuple[float, float]:
    """Position of joint 2 (the end of link 1) in the base frame, m."""
    return (a[L1] * math.cos(q1), a[L1] * math.sin(q1))


@jit
def fk(a, q1: float, q2: float) -> tuple[float, float]:
    """End-point position in the base frame, m: the elbow plus link 2."""
    ex, ey = elbow(a, q1)
    return (ex + a[L2] * math.cos(q1 + q2), ey + a[L2] * math.sin(q1 + q2))


@jit
def displacement(a, q1: float, q2: float) -> tuple[float, float]:
    """x_r = fk(q) − fk(q0), m."""
    x, y = fk(a, q1, q2)
    return (x - a[X0], y - a[X0 + 1])


@jit
def jacobian(a, q1: float, q2: float) -> tuple[float, float, float, float]:
    """J(q) = ∂fk/∂q."""
    s1, c1 = math.sin(q1), math.cos(q1)
    s12, c12 = math.sin(q1 + q2), math.cos(q1 + q2)
    l1, l2 = a[L1], a[L2]
    return (-l1 * s1 - l2 * s12, -l2 * s12, l1 * c1 + l2 * c12, l2 * c12)


@jit
def jacobian_dot(a, q1: float, q2: float, dq1: float, dq2: float
                 ) -> tuple[float, float, float, float]:
    """J̇(q, q̇)."""
    s1, c1 = math.sin(q1), math.cos(q1)
    s12, c12 = math.sin(q1 + q2), math.cos(q1 + q2)
    l1, l2 = a[L1], a[L2]
    w12 = dq1 + dq2
    return (-l1 * c1 * dq1 - l2 * c12 * w12, -l2 * c12 * w12,
            -l1 * s1 * dq1 - l2 * s12 * w12, -l2 * s12 * w12)


@jit
def mass_matrix(a, q2: float) -> tuple[float, float, float, float]:
    """H*(q), kg·m²."""
    bc = a[A_B] * math.cos(q2)
    return (a[A_A] + 2.0 * bc, a[A_C] + bc, a[A_C] + bc, a[A_C])


@jit
def coriolis_matrix(a, q2: float, dq1: float, dq2: float) -> tuple[float, float, float, float]:
    """C*(q, q̇) in the Christoffel form (Ḣ* − 2C* skew-symmetric)."""
    h = a[A_B] * math.sin(q2)
    return (-h * dq2, -h * (dq1 + dq2), h * dq1, 0.0)


@jit
def gravity_torque(a, q1: float, q2: float) -> tuple[float, float]:
    """g(q) = ∂U/∂q, N·m, for the gravity vector of the arm's plane."""
    gx, gy = a[GX], a[GY]
    if gx == 0.0 and gy == 0.0:
        return (0.0, 0.0)
    s1, c1 = math.sin(q1), math.cos(q1)
    s12, c12 = math.sin(q1 + q2), math.cos(q1 + q2)
    m1, m2, l1, lc1, lc2 = a[M1], a[M2], a[L1], a[LC1], a[LC2]
    # U = -sum m_i g·p_ci  ->  g(q) = -sum m_i J_ci^T g
    d1x = -(m1 * lc1 + m2 * l1) * s1 - m2 * lc2 * s12
    d1y = (m1 * lc1 + m2 * l1) * c1 + m2 * lc2 * c12
    d2x, d2y = -m2 * lc2 * s12, m2 * lc2 * c12
    return (-(d1x * gx + d1y * gy), -(d2x * gx + d2y * gy))


@jit
def cartesian(a, q1: float, q2: float, dq1: float, dq2: float):
    """(H_r, C_r, g_r, J, J⁻¹) at (q, q̇) (eq. 3): H_r = J⁻ᵀH*J⁻¹,
    C_r = J⁻ᵀ C* J⁻¹ − H_r J̇ J⁻¹, g_r = J⁻ᵀ g."""
    J = jacobian(a, q1, q2)
    Ji = inv2(J[0], J[1], J[2], J[3])
    JiT = (Ji[0], Ji[2], Ji[1], Ji[3])
    H = mass_matrix(a, q2)
    H_r = mm2(JiT, mm2(H, Ji))
    Ca = mm2(JiT, mm2(coriolis_matrix(a, q2, dq1, dq2), Ji))
    Cb = mm2(H_r, mm2(jacobian_dot(a, q1, q2, dq1, dq2), Ji))
    C_r = (Ca[0] - Cb[0], Ca[1] - Cb[1], Ca[2] - Cb[2], Ca[3] - Cb[3])
    g0, g1 = gravity_torque(a, q1, q2)
    g_r = (Ji[0] * g0 + Ji[2] * g1, Ji[1] * g0 + Ji[3] * g1)
    return H_r, C_r, g_r, J, Ji
