"""Baseline force controllers with the sliding law's interface (``update``, ``set_params``,
``reset``), for comparison across environments (issue 6).

The maths is compiled in kernel/law.py (``pi_law``, ``admittance_law``). Both read the same
sample as the sliding law (joint state and measured wrist force), run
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

from dataclasses import dataclass
from typing import Any, Protocol

from .controller import SampledController
from .kernel import layout
from .mat2 import Vec2
from .signals import ControlOutput, Reference, Sample

TYPES = layout.TYPE_CODES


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


class PIForceController(SampledController):
    """Explicit PI force control (module docstring); ``update`` once per period T (s)."""

    kind = "pi"

    def pack(self, C: Any, p: PIParams) -> None:
        C[layout.C_KP:layout.C_KP + 2] = p.K_p
        C[layout.C_KI:layout.C_KI + 2] = p.K_i
        C[layout.C_KV:layout.C_KV + 2] = p.K_v
        C[layout.C_ILIM] = p.integral_limit
        C[layout.C_ALPHA] = 1.0

    def set_params(self, params: PIParams) -> None:
        """New gains from the next sample; the integral is kept (clamped to the new limit)."""
        super().set_params(params)
        for i in range(2):
            ki = params.K_i[i]
            lim = params.integral_limit / ki if ki else 0.0
            j = layout.S_INT + i
            self.S[j] = max(-lim, min(lim, self.S[j]))

    @property
    def integral(self) -> Vec2:
        """∫(F_d − F_s) dt, N·s."""
        return (float(self.S[layout.S_INT]), float(self.S[layout.S_INT + 1]))


class AdmittanceController(SampledController):
    """Admittance control (module docstring); ``update`` once per period T (s)."""

    kind = "admittance"

    def pack(self, C: Any, p: AdmittanceParams) -> None:
        C[layout.C_AM:layout.C_AM + 2] = p.mass
        C[layout.C_AD:layout.C_AD + 2] = p.damping
        C[layout.C_AK:layout.C_AK + 2] = p.stiffness
        C[layout.C_KPD:layout.C_KPD + 2] = p.K_pd
        C[layout.C_KDD:layout.C_KDD + 2] = p.K_dd
        C[layout.C_ALPHA] = 1.0

    @property
    def x_c(self) -> Vec2:
        """Commanded end-point displacement, m."""
        return (float(self.S[layout.S_XC]), float(self.S[layout.S_XC + 1]))

    @property
    def v_c(self) -> Vec2:
        """Its rate, m/s."""
        return (float(self.S[layout.S_VC]), float(self.S[layout.S_VC + 1]))
