"""Two-link planar arm: joint-space dynamics and the Cartesian model of eq. 3.

Joint angles q = (q1, q2) in rad, q1 from the base x axis, q2 relative to link 1.
Lengths in m, masses in kg, gravity as a vector in the arm's plane in m/s² ((0, 0) for an
arm moving in a horizontal plane). The end point is x = fk(q); the paper's x_r is its
displacement from the contact point, x_r = fk(q) - fk(q0).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from .mat2 import Mat2, Vec2, inv, mm, mtv, mv, solve, sub, transpose

MASS_MODELS = ("point", "rod")


@dataclass(frozen=True)
class ArmParams:
    """Geometry and mass distribution of the 2-link arm.

    mass_model: "point" puts each link's mass at its distal end (no rotational inertia);
    "rod" treats each link as a uniform rod (centre of mass at l/2, inertia m l²/12).
    """

    lengths: Vec2 = (1.0, 1.0)
    masses: Vec2 = (10.0, 10.0)
    mass_model: str = "point"
    gravity: Vec2 = (0.0, 0.0)
    q0: Vec2 = (0.0, math.pi / 2)

    def __post_init__(self) -> None:
        if min(self.lengths) <= 0.0:
            raise ValueError(f"link lengths must be positive, got {self.lengths}")
        if min(self.masses) <= 0.0:
            raise ValueError(f"link masses must be positive, got {self.masses}")
        if self.mass_model not in MASS_MODELS:
            raise ValueError(f"mass_model must be one of {MASS_MODELS}, got {self.mass_model!r}")
        if abs(math.sin(self.q0[1])) < 1e-3:
            raise ValueError(f"initial pose q0={self.q0} is singular (q2 = 0 or pi)")


class Arm:
    """Rigid-body model of the arm; all methods are pure functions of (q, dq)."""

    def __init__(self, params: ArmParams) -> None:
        self.params = params
        l1, l2 = params.lengths
        m1, m2 = params.masses
        if params.mass_model == "point":
            lc1, lc2, I1, I2 = l1, l2, 0.0, 0.0
        else:
            lc1, lc2 = 0.5 * l1, 0.5 * l2
            I1, I2 = m1 * l1 * l1 / 12.0, m2 * l2 * l2 / 12.0
        self.l1, self.l2, self.m1, self.m2 = l1, l2, m1, m2
        self.lc1, self.lc2 = lc1, lc2
        # Constant parts of H*(q): H11 = a + 2 b cos q2, H12 = c + b cos q2, H22 = c.
        self._a = m1 * lc1 * lc1 + I1 + m2 * (l1 * l1 + lc2 * lc2) + I2
        self._b = m2 * l1 * lc2
        self._c = m2 * lc2 * lc2 + I2
        self.x0 = self.fk(params.q0)

    # --- joint space -------------------------------------------------------------------
    def mass_matrix(self, q: Vec2) -> Mat2:
        """H*(q), kg·m²."""
        bc = self._b * math.cos(q[1])
        return (self._a + 2.0 * bc, self._c + bc, self._c + bc, self._c)

    def coriolis_matrix(self, q: Vec2, dq: Vec2) -> Mat2:
        """C*(q, q̇) in the Christoffel form, so that Ḣ* − 2C* is skew-symmetric."""
        h = self._b * math.sin(q[1])
        return (-h * dq[1], -h * (dq[0] + dq[1]), h * dq[0], 0.0)

    def gravity_torque(self, q: Vec2) -> Vec2:
        """g(q) = ∂U/∂q, N·m, for gravity vector params.gravity."""
        gx, gy = self.params.gravity
        if gx == 0.0 and gy == 0.0:
            return (0.0, 0.0)
        s1, c1 = math.sin(q[0]), math.cos(q[0])
        s12, c12 = math.sin(q[0] + q[1]), math.cos(q[0] + q[1])
        m1, m2, l1, lc1, lc2 = self.m1, self.m2, self.l1, self.lc1, self.lc2
        # U = -sum m_i g·p_ci  ->  g(q) = -sum m_i J_ci^T g
        d1x = -(m1 * lc1 + m2 * l1) * s1 - m2 * lc2 * s12
        d1y = (m1 * lc1 + m2 * l1) * c1 + m2 * lc2 * c12
        d2x, d2y = -m2 * lc2 * s12, m2 * lc2 * c12
        return (-(d1x * gx + d1y * gy), -(d2x * gx + d2y * gy))

    def potential_energy(self, q: Vec2) -> float:
        """U(q), J, zero at the base."""
        gx, gy = self.params.gravity
        p1 = (self.lc1 * math.cos(q[0]), self.lc1 * math.sin(q[0]))
        e1 = (self.l1 * math.cos(q[0]), self.l1 * math.sin(q[0]))
        p2 = (e1[0] + self.lc2 * math.cos(q[0] + q[1]), e1[1] + self.lc2 * math.sin(q[0] + q[1]))
        return -(self.m1 * (gx * p1[0] + gy * p1[1]) + self.m2 * (gx * p2[0] + gy * p2[1]))

    def kinetic_energy(self, q: Vec2, dq: Vec2) -> float:
        """½ q̇ᵀ H* q̇, J."""
        H = self.mass_matrix(q)
        return 0.5 * (dq[0] * (H[0] * dq[0] + H[1] * dq[1]) + dq[1] * (H[2] * dq[0] + H[3] * dq[1]))

    def forward_dynamics(self, q: Vec2, dq: Vec2, tau: Vec2) -> Vec2:
        """q̈ from H* q̈ + C* q̇ + g = tau (tau already includes −Jᵀ F_s)."""
        C = self.coriolis_matrix(q, dq)
        g = self.gravity_torque(q)
        Cdq = mv(C, dq)
        return solve(self.mass_matrix(q), (tau[0] - Cdq[0] - g[0], tau[1] - Cdq[1] - g[1]))

    # --- kinematics --------------------------------------------------------------------
    def fk(self, q: Vec2) -> Vec2:
        """End-point position in the base frame, m."""
        return (
            self.l1 * math.cos(q[0]) + self.l2 * math.cos(q[0] + q[1]),
            self.l1 * math.sin(q[0]) + self.l2 * math.sin(q[0] + q[1]),
        )

    def jacobian(self, q: Vec2) -> Mat2:
        """J(q) = ∂fk/∂q."""
        s1, c1 = math.sin(q[0]), math.cos(q[0])
        s12, c12 = math.sin(q[0] + q[1]), math.cos(q[0] + q[1])
        l1, l2 = self.l1, self.l2
        return (-l1 * s1 - l2 * s12, -l2 * s12, l1 * c1 + l2 * c12, l2 * c12)

    def jacobian_dot(self, q: Vec2, dq: Vec2) -> Mat2:
        """J̇(q, q̇)."""
        s1, c1 = math.sin(q[0]), math.cos(q[0])
        s12, c12 = math.sin(q[0] + q[1]), math.cos(q[0] + q[1])
        l1, l2 = self.l1, self.l2
        w12 = dq[0] + dq[1]
        return (
            -l1 * c1 * dq[0] - l2 * c12 * w12,
            -l2 * c12 * w12,
            -l1 * s1 * dq[0] - l2 * s12 * w12,
            -l2 * s12 * w12,
        )

    def displacement(self, q: Vec2) -> Vec2:
        """x_r: end-point displacement from the contact point fk(q0), m."""
        return sub(self.fk(q), self.x0)

    # --- Cartesian model (eq. 3) -------------------------------------------------------
    def cartesian(self, q: Vec2, dq: Vec2) -> CartesianModel:
        """H_r, C_r, g_r and the Jacobian at (q, q̇) (eq. 3)."""
        J = self.jacobian(q)
        Ji = inv(J)
        JiT = transpose(Ji)
        H = self.mass_matrix(q)
        HJi = mm(H, Ji)
        H_r = mm(JiT, HJi)
        # C_r = J⁻ᵀ C* J⁻¹ − J⁻ᵀ H* J⁻¹ J̇ J⁻¹
        C_r_a = mm(JiT, mm(self.coriolis_matrix(q, dq), Ji))
        C_r_b = mm(H_r, mm(self.jacobian_dot(q, dq), Ji))
        C_r = (C_r_a[0] - C_r_b[0], C_r_a[1] - C_r_b[1], C_r_a[2] - C_r_b[2], C_r_a[3] - C_r_b[3])
        g_r = mtv(Ji, self.gravity_torque(q))
        return CartesianModel(H_r=H_r, C_r=C_r, g_r=g_r, J=J, J_inv=Ji)


@dataclass(frozen=True)
class CartesianModel:
    """The arm seen at its end point (eq. 3): H_r ẍ_r + C_r ẋ_r + g_r = u − F_s, u = J⁻ᵀ τ."""

    H_r: Mat2
    C_r: Mat2
    g_r: Vec2
    J: Mat2
    J_inv: Mat2

    def joint_torque(self, u: Vec2) -> Vec2:
        """τ = Jᵀ u, N·m, for a Cartesian force u in N."""
        return mtv(self.J, u)
