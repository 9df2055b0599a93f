"""The arm-side disturbance observer of the real-sensor design, compiled (issue 24, item 3;
docs/real_sensor.md, "Model error").

The robot row of eq. 1 with what the controller's model does not know lumped into one joint
torque δ (friction, a mass or payload the model lacks, a drive's lag):

    H*(q) q̈ + C*(q, q̇) q̇ + g(q) = τ_a − Jᵀ F_s + δ

The generalised momentum p = H* q̇ obeys ṗ = τ_a − Jᵀ F_s − g + C*ᵀ q̇ + δ (Ḣ* = C* + C*ᵀ for
the Christoffel form, kernel/arm.py), so over each period

    r_k = (p_k − p_(k−1))/T − τ_a − ½ (κ_k + κ_(k−1)),   κ = −Jᵀ F̂_s − g + C*ᵀ q̇

is δ's mean over it from the clean encoders, the known effort and the arm model (no q̈),
and δ̂ follows r through a first-order low-pass of bandwidth ω (observer.disturbance_bandwidth):
a momentum observer. The law then commands τ = Jᵀ u − δ̂, with δ̂ shrunk by
observer.disturbance_deadband (at rest δ̂ is the force's noise, low-passed). F̂_s is the
sample's measured wrench, whose noise the low-pass takes: the contact observer's
K_s (x_r − x̂_e) lags it while K̂_e adapts, which showed as a false disturbance of up to
0.26 N·m in the ramp. τ_a is the effort commanded for that period (the loop's declared
delay, observer.delay_periods, places it).
"""

from __future__ import annotations

import math

from .arm import coriolis_matrix, gravity_torque, mass_matrix
from .jit import jit
from .layout import (
    C_DOB_DEAD,
    C_DOB_W,
    C_OBS_N,
    PERIOD,
    S_DOB,
    S_DOB_HAS,
    S_DOB_K,
    S_DOB_P,
    S_DOB_T,
    S_TH,
    S_UH_HEAD,
    UH_ROWS,
)


@jit
def momentum_terms(C, q1: float, q2: float, dq1: float, dq2: float, J, F):
    """(p, κ): the model's momentum H*(q) q̇ (N·m·s) and the known part of its rate,
    κ = −Jᵀ F − g(q) + C*(q, q̇)ᵀ q̇ (N·m), for the contact force F (N)."""
    H = mass_matrix(C, q2)
    p = (H[0] * dq1 + H[1] * dq2, H[2] * dq1 + H[3] * dq2)
    Cm = coriolis_matrix(C, q2, dq1, dq2)
    g = gravity_torque(C, q1, q2)
    k0 = -(J[0] * F[0] + J[2] * F[1]) - g[0] + (Cm[0] * dq1 + Cm[2] * dq2)
    k1 = -(J[1] * F[0] + J[3] * F[1]) - g[1] + (Cm[1] * dq1 + Cm[3] * dq2)
    return p, (k0, k1)


@jit
def past_effort(S, back: int) -> tuple[float, float]:
    """The joint effort commanded ``back`` samples ago (1: the last one), N·m."""
    h = (int(S[S_UH_HEAD]) - back) % UH_ROWS
    return S[S_TH + 2 * h], S[S_TH + 2 * h + 1]


@jit
def record_effort(S, tau1: float, tau2: float) -> None:
    """The effort sent with the Cartesian force the law just pushed (kernel/observer.push_u)."""
    h = (int(S[S_UH_HEAD]) - 1) % UH_ROWS
    S[S_TH + 2 * h], S[S_TH + 2 * h + 1] = tau1, tau2


@jit
def disturbance_update(C, S, t: float, q1: float, q2: float, dq1: float, dq2: float, J, F,
                       n: int) -> tuple[float, float]:
    """δ̂ (N·m) after the sample taken at t (s): the momentum residual over the period since
    the last sample, low-passed (module docstring). n is the loop delay in periods: the
    effort that acted over that period was commanded n + 1 samples before this one (called
    after this sample's force was pushed, so n + 2 back in the ring). A gap of lost samples
    only restarts the difference."""
    p, k = momentum_terms(C, q1, q2, dq1, dq2, J, F)
    T = C[PERIOD]
    if S[S_DOB_HAS] != 0.0 and t - S[S_DOB_T] < 1.5 * T:
        a = 1.0 - math.exp(-C[C_DOB_W] * T)
        ta = past_effort(S, n + 2)
        for i in range(2):
            r = (p[i] - S[S_DOB_P + i]) / T - ta[i] - 0.5 * (k[i] + S[S_DOB_K + i])
            S[S_DOB + i] += a * (r - S[S_DOB + i])
    S[S_DOB_P], S[S_DOB_P + 1], S[S_DOB_K], S[S_DOB_K + 1] = p[0], p[1], k[0], k[1]
    S[S_DOB_T], S[S_DOB_HAS] = t, 1.0
    return S[S_DOB], S[S_DOB + 1]


@jit
def _shrunk(v: float, dead: float) -> float:
    """v less a deadband of ±dead (0 inside it)."""
    if dead <= 0.0:
        return v
    return math.copysign(max(0.0, abs(v) - dead), v)


@jit
def joint_disturbance(C, S, t: float, q1: float, q2: float, dq1: float, dq2: float, J,
                      F1: float, F2: float) -> tuple[float, float]:
    """δ̂ (N·m) to take out of the effort for the sample at t with the measured wrench
    (F1, F2) (N), over the loop delay observer.delay_periods; |δ̂| within
    observer.disturbance_deadband of 0 is not compensated."""
    dh = disturbance_update(C, S, t, q1, q2, dq1, dq2, J, (F1, F2), int(C[C_OBS_N]))
    dead = C[C_DOB_DEAD]
    return _shrunk(dh[0], dead), _shrunk(dh[1], dead)
