"""Two-link planar arm: joint-space dynamics and the Cartesian model of eq. 3.

Joint angles q = (q1, q2) in rad, q1 from the base x axis, q2 relative to link 1.
Lengths in m, masses in kg, gravity as a vector in the arm's plane in m/s² ((0, 0) for an
arm moving in a horizontal plane). The end point is x = fk(q); the paper's x_r is its
displacement from the contact point, x_r = fk(q) - fk(q0).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from .kernel import arm as karm
from .kernel import layout
from .mat2 import Mat2, Vec2, mtv, mv, solve
from .pack import pack_arm
from .params import MASS_MODELS, ArmParams

__all__ = ["MASS_MODELS", "Arm", "ArmParams", "CartesianModel"]


class Arm:
    """Rigid-body model of the arm; all methods are pure functions of (q, dq) over the
    compiled kernel (kernel/arm.py); ``a`` is its parameter block."""

    def __init__(self, params: ArmParams) -> None:
        self.params = params
        self.a = pack_arm(params)
        a = self.a
        self.l1, self.l2, self.m1, self.m2 = a[layout.L1], a[layout.L2], a[layout.M1], a[layout.M2]
        self.lc1, self.lc2 = a[layout.LC1], a[layout.LC2]
        self.x0: Vec2 = (a[layout.X0], a[layout.X0 + 1])

    # --- joint space -------------------------------------------------------------------
    def mass_matrix(self, q: Vec2) -> Mat2:
        """H*(q), kg·m²."""
        return karm.mass_matrix(self.a, q[1])

    def coriolis_matrix(self, q: Vec2, dq: Vec2) -> Mat2:
        """C*(q, q̇) in the Christoffel form, so that Ḣ* − 2C* is skew-symmetric."""
        return karm.coriolis_matrix(self.a, q[1], dq[0], dq[1])

    def gravity_torque(self, q: Vec2) -> Vec2:
        """g(q) = ∂U/∂q, N·m, for gravity vector params.gravity."""
        return karm.gravity_torque(self.a, q[0], q[1])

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
        return karm.fk(self.a, q[0], q[1])

    def elbow(self, q: Vec2) -> Vec2:
        """Position of joint 2 (the end of link 1) in the base frame, m."""
        return karm.elbow(self.a, q[0])

    def jacobian(self, q: Vec2) -> Mat2:
        """J(q) = ∂fk/∂q."""
        return karm.jacobian(self.a, q[0], q[1])

    def jacobian_dot(self, q: Vec2, dq: Vec2) -> Mat2:
        """J̇(q, q̇)."""
        return karm.jacobian_dot(self.a, q[0], q[1], dq[0], dq[1])

    def displacement(self, q: Vec2) -> Vec2:
        """x_r: end-point displacement from the contact point fk(q0), m."""
        return karm.displacement(self.a, q[0], q[1])

    # --- Cartesian model (eq. 3) -------------------------------------------------------
    def cartesian(self, q: Vec2, dq: Vec2) -> CartesianModel:
        """H_r, C_r, g_r and the Jacobian at (q, q̇) (eq. 3)."""
        H_r, C_r, g_r, J, Ji = karm.cartesian(self.a, q[0], q[1], dq[0], dq[1])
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
