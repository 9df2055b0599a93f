"""The coupled model of eq. 1, robot in joint space, integrated with fixed-step RK4
(the maths is kernel/plant.py; this class is the readable layer over it).

    H*(q) q̈ + C*(q, q̇) q̇ + g(q) = τ − Jᵀ F_s
    H_e ẍ_e + C_e ẋ_e + K_e(x_e) x_e = F_s
    F_s = K_s (x_r − x_e),  x_r = fk(q) − fk(q0)

The state is a tuple (q1, q2, q̇1, q̇2, x_e1, x_e2, ẋ_e1, ẋ_e2, τ_a1, τ_a2) in rad, rad/s, m,
m/s, N·m (τ_a: the torque the drives apply, their lag's state: kernel/plant.py). The joint
effort τ (N·m) is held constant over a call to ``advance`` (zero-order hold).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from .arm import Arm
from .environment import Environment
from .kernel import layout
from .kernel import plant as kplant
from .mat2 import Vec2, mtv, solve
from .pack import pack_limits, pack_physics, plant_state, substeps
from .params import DriveParams
from .sensor import Sensor

State = tuple[float, ...]  # layout.X_*: q, q̇, x_e, ẋ_e, τ_a


class Plant:
    """Arm + sensor + environment; pure functions of the state and the held effort, over
    the compiled kernel (kernel/plant.py). ``P`` is the kernel's parameter array."""

    def __init__(self, arm: Arm, sensor: Sensor, environment: Environment,
                 limits: Any = None, drive: DriveParams | None = None) -> None:
        self.arm, self.sensor, self.env = arm, sensor, environment
        self._He = environment.inertia
        self.P = np.zeros(layout.P_SIZE)
        pack_physics(self.P, arm.params, sensor.params, environment, 1.0, drive)
        if limits is not None:  # divergence bounds (scenario.Limits) for check_bounds
            pack_limits(self.P, limits)

    def initial_state(self) -> State:
        """At rest at the contact pose, the environment undeformed, the drives at zero
        (core/pack.plant_state)."""
        return tuple(plant_state(self.P, self.arm.params.q0).tolist())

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
        return kplant.contact_force(self.P, x[0], x[1], x[4], x[5])

    def stiffness_matrix(self, x: State, factor: float = 1.0) -> tuple[float, ...]:
        """K_e(x_e) (N/m) at the state, times the stiffness-step ``factor``."""
        return kplant.stiffness_matrix(self.P, x[4], x[5], factor)

    def derivative(self, x: State, tau: Vec2, factor: float = 1.0) -> State:
        """ẋ of eq. 1 (its first 8 entries) for the joint torque τ (N·m) the drives apply;
        ``factor`` scales K_e."""
        m = x[layout.X_CONTACT:layout.X_CONTACT + 2]
        return kplant.derivative(self.P, *x[:8], tau[0], tau[1], factor, *m)

    def advance(self, x: State, tau: Vec2, duration: float, step: float,
                factor: float = 1.0) -> State:
        """Integrate over ``duration`` s with equal RK4 steps no longer than ``step`` s."""
        if len(x) != layout.X_SIZE:
            raise ValueError(f"a plant state has {layout.X_SIZE} entries (layout.X_*), "
                             f"got {len(x)}")
        y = np.array(x, dtype=float)
        kplant.advance_by(self.P, y, tau[0], tau[1], factor, duration,
                          substeps(duration, step))
        return tuple(y.tolist())  # type: ignore[return-value]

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
        if self.env.contact == "unilateral":  # the spring acts on the penetration only
            x_e = tuple(max(0.0, x_e[i] - self.env.surface[i]) for i in range(2))
        k_env = self.env.stiffness.force(x_e)
        return (self.arm.kinetic_energy(q, dq) + self.arm.potential_energy(q) + ke_env
                + 0.5 * (d[0] * F[0] + d[1] * F[1]) + 0.5 * (x_e[0] * k_env[0] + x_e[1] * k_env[1]))
