"""Baseline force controllers with the sliding law's interface (``update``, ``set_params``,
``reset``), for comparison across environments (issue 6).

Both read the same sample as the sliding law (joint state and measured wrist force), run
once per control period T and return τ = Jᵀu (eq. 3). Signals of ``ControlOutput`` that
belong to the sliding law are zeros here: s, K̂_e, D_k and the estimator error. x_e and ẋ_e
are eq. 6's reconstruction from the measurements, and Ḟ_s is the same backward difference
the sliding law uses, so the recorded columns mean the same thing for every controller.

**Explicit PI force control** (Volpe & Khosla 1993, "A theoretical and experimental
investigation of explicit force control strategies for manipulators", IEEE TAC 38(11),
sec. III: proportional/integral force feedback with force feed-forward and active damping),
per Cartesian axis i:

    e   = F_d − F_s                                                   (N)
    I  ← clamp(I + T e, ±I_max),  I_max = integral_limit / K_i       (N·s, anti-windup)
    u   = F_d + K_p e + K_i I − K_v ẋ_r + g_r                         (N)

K_p (–), K_i (1/s), K_v (N·s/m), integral_limit (N, bound of K_i I). With a rigid robot
of Cartesian mass M on a contact of stiffness k_c (sensor and environment in series), the
quasi-static loop M ẍ_r + K_v ẋ_r + (1 + K_p) k_c x_r + K_i k_c ∫x_r = … is third order
and, by Routh, stable iff K_i < K_v (1 + K_p) / M, whatever k_c (this is why K_v is the
gain that matters, Volpe & Khosla sec. III-B); the tool mass and the sampling add the
non-collocated limits of Eppinger & Seering 1987 ("Understanding bandwidth limitations in
robot force control", ICRA).

**Admittance control** (the scheme of ros2_controllers' ``admittance_controller``:
``admittance_rule_impl.hpp`` integrates M a = F − D v − K x with semi-implicit Euler at the
controller period; Hogan 1985 "Impedance control", J. Dyn. Sys. Meas. Control 107, for the
virtual dynamics). A virtual mass-damper-spring is driven by the excess force, so the arm
yields when it pushes too hard:

    M ẍ_c + D ẋ_c + K x_c = F_d − F_s                                (N)
    v_c ← v_c + T ẍ_c,  x_c ← x_c + T v_c                            (semi-implicit Euler)

x_c (m) is the commanded end-point displacement from the contact pose (same frame as x_r).
A stiff Cartesian PD with inverse-dynamics compensation (eq. 3's model) tracks it:

    u = H_r (ẍ_c + K_pd (x_c − x_r) + K_dd (ẋ_c − ẋ_r)) + C_r ẋ_r + g_r + F_s

M (kg), D (N·s/m), K (N/m; 0 for force regulation), K_pd (1/s²), K_dd (1/s). With K = 0 the
only equilibrium has F_s = F_d; with K > 0 it is the balance K x_c = F_d − F_s, and since
the inner loop then holds x_r = x_c, F_s = k_c x_c, i.e. F_s = F_d k_c / (K + k_c).
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import Protocol

from .arm import Arm, CartesianModel
from .derivative import Differentiator
from .law import ControlOutput, Reference, Sample, environment_state
from .mat2 import Mat2, Vec2, inv, mv

ZERO_M: Mat2 = (0.0, 0.0, 0.0, 0.0)
ZERO_V: Vec2 = (0.0, 0.0)
TYPES = ("sliding", "pi", "admittance")


class ForceController(Protocol):
    """What the loop needs from a controller (the sliding law and both baselines)."""

    period: float

    def update(self, t: float, sample: Sample, ref: Reference) -> ControlOutput: ...

    def reset(self) -> None: ...


def _check_nonneg(name: str, v: Vec2) -> None:
    if min(v) < 0.0:
        raise ValueError(f"{name} must be >= 0 on both axes, got {v}")


@dataclass(frozen=True)
class PIParams:
    """Explicit PI force control gains, per Cartesian axis.

    K_p: proportional force gain (–, N per N). K_i: integral gain (1/s). K_v: active damping
    on ẋ_r (N·s/m). integral_limit: anti-windup bound on |K_i ∫e| (N).
    Defaults: see docs/robustness.md ("Gains"); chosen on example 1 at 1 kHz.
    """

    K_p: Vec2 = (3.0, 3.0)
    K_i: Vec2 = (10.0, 10.0)
    K_v: Vec2 = (100.0, 200.0)
    integral_limit: float = 100.0

    def __post_init__(self) -> None:
        _check_nonneg("pi.K_p", self.K_p)
        _check_nonneg("pi.K_i", self.K_i)
        _check_nonneg("pi.K_v", self.K_v)
        if self.integral_limit < 0.0:
            raise ValueError(f"pi.integral_limit must be >= 0, got {self.integral_limit}")

    def with_gains(self, **changes: object) -> PIParams:
        return replace(self, **changes)  # type: ignore[arg-type]


@dataclass(frozen=True)
class AdmittanceParams:
    """Admittance control: virtual M, D, K driven by F_d − F_s, tracked by a Cartesian PD.

    mass: M (kg, > 0). damping: D (N·s/m). stiffness: K (N/m, 0 = force regulation).
    K_pd: inner-loop position gain (1/s²). K_dd: inner-loop velocity gain (1/s).
    Defaults: see docs/robustness.md ("Gains"); chosen on example 1 at 1 kHz.
    """

    mass: Vec2 = (1.0, 1.0)
    damping: Vec2 = (200.0, 200.0)
    stiffness: Vec2 = (0.0, 0.0)
    K_pd: Vec2 = (2500.0, 2500.0)
    K_dd: Vec2 = (100.0, 100.0)

    def __post_init__(self) -> None:
        if min(self.mass) <= 0.0:
            raise ValueError(f"admittance.mass must be > 0 on both axes, got {self.mass}")
        _check_nonneg("admittance.damping", self.damping)
        _check_nonneg("admittance.stiffness", self.stiffness)
        _check_nonneg("admittance.K_pd", self.K_pd)
        _check_nonneg("admittance.K_dd", self.K_dd)

    def with_gains(self, **changes: object) -> AdmittanceParams:
        return replace(self, **changes)  # type: ignore[arg-type]


class _Baseline:
    """Shared plumbing: Cartesian model, Ḟ_s backward difference, eq. 6's x_e."""

    def __init__(self, arm: Arm, K_s: Mat2, period: float) -> None:
        if period <= 0.0:
            raise ValueError(f"control period must be positive, got {period}")
        self.arm = arm
        self.K_s_inv = inv(K_s)
        self.period = period
        self.force_rate = Differentiator(period)

    def _signals(self, t: float, sample: Sample) -> tuple[CartesianModel, Vec2, Vec2, Vec2,
                                                          Vec2, Vec2]:
        """What both baselines read per sample: the Cartesian model, ẋ_r (m/s), F_s (N), the
        causal Ḟ_s (N/s) and x_e, ẋ_e from eq. 6 — the same signals the sliding law uses."""
        q, dq, F = sample.q, sample.dq, sample.F_s
        cart = self.arm.cartesian(q, dq)
        dx_r = mv(cart.J, dq)
        dF = self.force_rate.update(F, t)
        x_e, dx_e = environment_state(self.K_s_inv, self.arm.displacement(q), dx_r, F, dF)
        return cart, dx_r, F, dF, x_e, dx_e

    def _output(self, tau: Vec2, u: Vec2, ref: Reference, dF: Vec2, x_e: Vec2,
                dx_e: Vec2) -> ControlOutput:
        return ControlOutput(tau=tau, u=u, s=ZERO_V, F_d=ref.F_d, dF_s=dF, x_e=x_e, dx_e=dx_e,
                             K_hat=ZERO_M, D_k=ZERO_M, estimator_error=ZERO_V)


class PIForceController(_Baseline):
    """Explicit PI force control (module docstring); ``update`` once per period T (s)."""

    def __init__(self, arm: Arm, K_s: Mat2, params: PIParams, period: float) -> None:
        super().__init__(arm, K_s, period)
        self.params = params
        self.integral: Vec2 = ZERO_V  # ∫(F_d − F_s) dt, N·s

    def reset(self) -> None:
        self.force_rate.reset()
        self.integral = ZERO_V

    def set_params(self, params: PIParams) -> None:
        """New gains from the next sample; the integral is kept (clamped to the new limit)."""
        if not isinstance(params, PIParams):
            raise TypeError(f"PIForceController.set_params needs PIParams, got "
                            f"{type(params).__name__} (use Scenario.law_params)")
        self.params = params
        self.integral = (self._clamp(0, self.integral[0]), self._clamp(1, self.integral[1]))

    def _clamp(self, i: int, v: float) -> float:
        ki = self.params.K_i[i]
        if ki == 0.0:
            return 0.0
        lim = self.params.integral_limit / ki
        return max(-lim, min(lim, v))

    def update(self, t: float, sample: Sample, ref: Reference) -> ControlOutput:
        p = self.params
        cart, dx_r, F, dF, x_e, dx_e = self._signals(t, sample)
        e = (ref.F_d[0] - F[0], ref.F_d[1] - F[1])
        T = self.period
        self.integral = (self._clamp(0, self.integral[0] + T * e[0]),
                         self._clamp(1, self.integral[1] + T * e[1]))
        g = cart.g_r
        u = tuple(ref.F_d[i] + p.K_p[i] * e[i] + p.K_i[i] * self.integral[i]
                  - p.K_v[i] * dx_r[i] + g[i] for i in (0, 1))
        u2: Vec2 = (u[0], u[1])
        return self._output(cart.joint_torque(u2), u2, ref, dF, x_e, dx_e)


class AdmittanceController(_Baseline):
    """Admittance control (module docstring); ``update`` once per period T (s)."""

    def __init__(self, arm: Arm, K_s: Mat2, params: AdmittanceParams, period: float) -> None:
        super().__init__(arm, K_s, period)
        self.params = params
        self.x_c: Vec2 = ZERO_V   # commanded displacement, m
        self.v_c: Vec2 = ZERO_V   # its rate, m/s

    def reset(self) -> None:
        self.force_rate.reset()
        self.x_c = ZERO_V
        self.v_c = ZERO_V

    def set_params(self, params: AdmittanceParams) -> None:
        """New gains from the next sample; x_c and ẋ_c are kept."""
        if not isinstance(params, AdmittanceParams):
            raise TypeError(f"AdmittanceController.set_params needs AdmittanceParams, got "
                            f"{type(params).__name__} (use Scenario.law_params)")
        self.params = params

    def update(self, t: float, sample: Sample, ref: Reference) -> ControlOutput:
        p = self.params
        cart, dx_r, F, dF, x_e, dx_e = self._signals(t, sample)
        T = self.period
        xc, vc = self.x_c, self.v_c
        # M a = (F_d − F_s) − D v − K x, semi-implicit Euler (ros2_controllers' rule)
        a = tuple((ref.F_d[i] - F[i] - p.damping[i] * vc[i] - p.stiffness[i] * xc[i])
                  / p.mass[i] for i in (0, 1))
        vc = (vc[0] + T * a[0], vc[1] + T * a[1])
        xc = (xc[0] + T * vc[0], xc[1] + T * vc[1])
        self.x_c, self.v_c = xc, vc
        # inner loop: H_r(ẍ_c + K_pd e + K_dd ė) + C_r ẋ_r + g_r + F_s
        x_r = self.arm.displacement(sample.q)
        acc = tuple(a[i] + p.K_pd[i] * (xc[i] - x_r[i]) + p.K_dd[i] * (vc[i] - dx_r[i])
                    for i in (0, 1))
        Ha = mv(cart.H_r, (acc[0], acc[1]))
        Cx = mv(cart.C_r, dx_r)
        g = cart.g_r
        u: Vec2 = (Ha[0] + Cx[0] + g[0] + F[0], Ha[1] + Cx[1] + g[1] + F[1])
        return self._output(cart.joint_torque(u), u, ref, dF, x_e, dx_e)
