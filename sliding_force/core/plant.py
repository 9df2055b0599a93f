"""The coupled model of eq. 1, robot in joint space, integrated with fixed-step RK4.

    H*(q) q̈ + C*(q, q̇) q̇ + g(q) = τ − Jᵀ F_s
    H_e ẍ_e + C_e ẋ_e + K_e(x_e) x_e = F_s
    F_s = K_s (x_r − x_e),  x_r = fk(q) − fk(q0)

The state is a tuple (q1, q2, q̇1, q̇2, x_e1, x_e2, ẋ_e1, ẋ_e2) in rad, rad/s, m, m/s.
The joint effort τ (N·m) is held constant over a call to ``advance`` (zero-order hold).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from .arm import Arm
from .environment import Environment
from .mat2 import Vec2, inv, mtv, solve
from .sensor import Sensor

State = tuple[float, float, float, float, float, float, float, float]


@dataclass(frozen=True)
class Integrator:
    """Fixed-step RK4: ``step`` is the integration step (s)."""

    step: float = 2.5e-4

    def __post_init__(self) -> None:
        if not (0.0 < self.step <= 0.01):
            raise ValueError(f"integration step must be in (0, 0.01] s, got {self.step}")


class Plant:
    """Arm + sensor + environment; pure functions of the state and the held effort."""

    def __init__(self, arm: Arm, sensor: Sensor, environment: Environment) -> None:
        self.arm, self.sensor, self.env = arm, sensor, environment
        self._Ks = sensor.K_s
        self._He = environment.inertia
        self._He_inv = inv(environment.inertia)
        self._gravity = arm.params.gravity != (0.0, 0.0)

    def initial_state(self) -> State:
        q0 = self.arm.params.q0
        return (q0[0], q0[1], 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)

    def derivative_reference(self, x: State, tau: Vec2) -> State:
        """ẋ of eq. 1 built from the model objects (slow, for cross-checking)."""
        arm = self.arm
        q, dq = (x[0], x[1]), (x[2], x[3])
        x_e, dx_e = (x[4], x[5]), (x[6], x[7])
        F = self.sensor.force(arm.displacement(q), x_e)
        JtF = mtv(arm.jacobian(q), F)
        ddq = arm.forward_dynamics(q, dq, (tau[0] - JtF[0], tau[1] - JtF[1]))
        fi = self.env.internal_force(x_e, dx_e)
        ddx_e = solve(self._He, (F[0] - fi[0], F[1] - fi[1]))
        return (dq[0], dq[1], ddq[0], ddq[1], dx_e[0], dx_e[1], ddx_e[0], ddx_e[1])

    def contact_force(self, x: State) -> Vec2:
        """True F_s = K_s (x_r − x_e), N."""
        x_r = self.arm.displacement((x[0], x[1]))
        return self.sensor.force(x_r, (x[4], x[5]))

    def derivative(self, x: State, tau: Vec2) -> State:
        """ẋ of eq. 1 for the held joint effort τ (N·m).

        Written out in scalars (same maths as Arm.forward_dynamics and Sensor.force, which
        the tests cross-check against it): this runs 4 times per RK4 step.
        """
        arm = self.arm
        q1, q2, dq1, dq2, xe1, xe2, dxe1, dxe2 = x
        s1, c1 = math.sin(q1), math.cos(q1)
        s12, c12 = math.sin(q1 + q2), math.cos(q1 + q2)
        l1, l2 = arm.l1, arm.l2
        # end-point displacement and the sensor force
        dx = l1 * c1 + l2 * c12 - arm.x0[0] - xe1
        dy = l1 * s1 + l2 * s12 - arm.x0[1] - xe2
        K = self._Ks
        F0 = K[0] * dx + K[1] * dy
        F1 = K[2] * dx + K[3] * dy
        # τ − Jᵀ F − C q̇ − g
        j00, j01, j10, j11 = -l1 * s1 - l2 * s12, -l2 * s12, l1 * c1 + l2 * c12, l2 * c12
        b = arm._b
        cq2 = b * math.cos(q2)
        h = b * math.sin(q2)
        g0, g1 = arm.gravity_torque((q1, q2)) if self._gravity else (0.0, 0.0)
        r0 = tau[0] - (j00 * F0 + j10 * F1) + h * dq2 * dq1 + h * (dq1 + dq2) * dq2 - g0
        r1 = tau[1] - (j01 * F0 + j11 * F1) - h * dq1 * dq1 - g1
        H00, H01, H11 = arm._a + 2.0 * cq2, arm._c + cq2, arm._c
        det = H00 * H11 - H01 * H01
        ddq1 = (H11 * r0 - H01 * r1) / det
        ddq2 = (H00 * r1 - H01 * r0) / det
        # environment
        fi = self.env.internal_force((xe1, xe2), (dxe1, dxe2))
        e0, e1 = F0 - fi[0], F1 - fi[1]
        M = self._He_inv
        return (dq1, dq2, ddq1, ddq2, dxe1, dxe2, M[0] * e0 + M[1] * e1, M[2] * e0 + M[3] * e1)

    def advance(self, x: State, tau: Vec2, duration: float, step: float) -> State:
        """Integrate over ``duration`` s with equal RK4 steps no longer than ``step`` s."""
        n = max(1, math.ceil(duration / step - 1e-9))
        h = duration / n
        h2, h6 = 0.5 * h, h / 6.0
        f = self.derivative
        # Unrolled over the 8 states: the generic zip/tuple form costs twice as much.
        for _ in range(n):
            x0, x1, x2, x3, x4, x5, x6, x7 = x
            a = f(x, tau)
            b = f((x0 + h2 * a[0], x1 + h2 * a[1], x2 + h2 * a[2], x3 + h2 * a[3],
                   x4 + h2 * a[4], x5 + h2 * a[5], x6 + h2 * a[6], x7 + h2 * a[7]), tau)
            c = f((x0 + h2 * b[0], x1 + h2 * b[1], x2 + h2 * b[2], x3 + h2 * b[3],
                   x4 + h2 * b[4], x5 + h2 * b[5], x6 + h2 * b[6], x7 + h2 * b[7]), tau)
            d = f((x0 + h * c[0], x1 + h * c[1], x2 + h * c[2], x3 + h * c[3],
                   x4 + h * c[4], x5 + h * c[5], x6 + h * c[6], x7 + h * c[7]), tau)
            x = (
                x0 + h6 * (a[0] + 2.0 * (b[0] + c[0]) + d[0]),
                x1 + h6 * (a[1] + 2.0 * (b[1] + c[1]) + d[1]),
                x2 + h6 * (a[2] + 2.0 * (b[2] + c[2]) + d[2]),
                x3 + h6 * (a[3] + 2.0 * (b[3] + c[3]) + d[3]),
                x4 + h6 * (a[4] + 2.0 * (b[4] + c[4]) + d[4]),
                x5 + h6 * (a[5] + 2.0 * (b[5] + c[5]) + d[5]),
                x6 + h6 * (a[6] + 2.0 * (b[6] + c[6]) + d[6]),
                x7 + h6 * (a[7] + 2.0 * (b[7] + c[7]) + d[7]),
            )
        return x

    def energy(self, x: State) -> float:
        """Total stored energy (J) for a linear environment: arm + environment kinetic and
        potential energy plus the sensor's and the environment's springs (for tests)."""
        q, dq = (x[0], x[1]), (x[2], x[3])
        x_e, dx_e = (x[4], x[5]), (x[6], x[7])
        He = self._He
        ke_env = 0.5 * (dx_e[0] * (He[0] * dx_e[0] + He[1] * dx_e[1])
                        + dx_e[1] * (He[2] * dx_e[0] + He[3] * dx_e[1]))
        d = (self.arm.displacement(q)[0] - x_e[0], self.arm.displacement(q)[1] - x_e[1])
        F = self.sensor.force(self.arm.displacement(q), x_e)
        k_env = self.env.stiffness.force(x_e)
        return (self.arm.kinetic_energy(q, dq) + self.arm.potential_energy(q) + ke_env
                + 0.5 * (d[0] * F[0] + d[1] * F[1]) + 0.5 * (x_e[0] * k_env[0] + x_e[1] * k_env[1]))
