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

from typing import Protocol

from .controller import SampledController
from .kernel import layout
from .mat2 import Vec2
from .params import AdmittanceParams, PIParams
from .signals import ControlOutput, Reference, Sample

__all__ = ["AdmittanceController", "AdmittanceParams", "ForceController", "PIForceController",
           "PIParams"]


class ForceController(Protocol):
    """What the loop needs from a controller (the sliding law and both baselines)."""

    period: float

    def update(self, t: float, sample: Sample, ref: Reference) -> ControlOutput: ...

    def reset(self) -> None: ...


class PIForceController(SampledController):
    """Explicit PI force control (module docstring); ``update`` once per period T (s)."""

    kind = "pi"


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


    @property
    def x_c(self) -> Vec2:
        """Commanded end-point displacement, m."""
        return (float(self.S[layout.S_XC]), float(self.S[layout.S_XC + 1]))

    @property
    def v_c(self) -> Vec2:
        """Its rate, m/s."""
        return (float(self.S[layout.S_VC]), float(self.S[layout.S_VC + 1]))
