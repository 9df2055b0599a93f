"""The coupled model of eq. 1, compiled: robot in joint space, wrist sensor, environment.

    H*(q) q̈ + C*(q, q̇) q̇ + g(q) = τ_a − τ_f(q̇) − Jᵀ F_s
    H_e ẍ_e + C_e ẋ_e + K_e(x_e) x_e = F_s
    F_s = K_s (x_r − x_e),  x_r = fk(q) − fk(q0)

State x = (q1, q2, q̇1, q̇2, x_e1, x_e2, ẋ_e1, ẋ_e2, τ_a1, τ_a2) in rad, rad/s, m, m/s, N·m
(layout.X_*). The commanded joint effort u (N·m) is held over a period (zero-order hold) and
integrated with P[P_NSUB] equal RK4 steps. ``factor`` scales the environment's stiffness
force (the stiffness-step fault; 1 otherwise).

The drives (beyond eq. 1, which has ideal ones; all off by default):
- saturation: u is clipped to ±τ_max per joint;
- a first-order lag T τ̇_a = sat(u) − τ_a per joint, solved exactly over each RK4 step (u
  is held, so τ_a(s) = u + (τ_a(0) − u) e^{−s/T}), and RK4's stages take τ_a at their own
  times; without a lag τ_a = sat(u);
- friction τ_f = b q̇ + (F_c + F_s e^{−(q̇/v_s)²}) tanh(q̇/v_ε): viscous b, Coulomb F_c,
  a Stribeck excess F_s at rest, and a sign regularised over v_ε so the right-hand side
  stays Lipschitz (no stick-slip event handling: stiction is approximated by the steep
  tanh, whose slope F_c/v_ε acts as a stiff viscous term near q̇ = 0).
"""

from __future__ import annotations

import math

from .arm import gravity_torque
from .jit import jit
from .layout import (
    A_A,
    A_B,
    A_C,
    GX,
    GY,
    KS,
    L1,
    L2,
    LINEAR,
    P_CE,
    P_COUL,
    P_COUPLING,
    P_FRICTION,
    P_HEI,
    P_KE,
    P_KNEE,
    P_LAG,
    P_LIM_DQ,
    P_LIM_F,
    P_LIM_X,
    P_NSUB,
    P_PLATEAU,
    P_SLOPE,
    P_SMODEL,
    P_STIC,
    P_SURFACE,
    P_TMAX,
    P_UNILATERAL,
    P_VISC,
    P_VSMOOTH,
    P_VSTRIBECK,
    PERIOD,
    X0,
    X_CONTACT,
    X_DQ,
    X_Q,
    X_SIZE,
    X_TORQUE,
    X_XE,
)

# check_bounds codes
OK, NON_FINITE, JOINT_SPEED, DISPLACEMENT, FORCE = range(5)


@jit
def stiffness_matrix(P, xe1: float, xe2: float, factor: float
                     ) -> tuple[float, float, float, float]:
    """K_e(x_e) (N/m): the constant matrix, or section 4.2's saturating f(x) on the diagonal
    (f = slope·|x| up to the knee, plateau beyond) with a constant coupling."""
    if P[P_SMODEL] == LINEAR:
        return (factor * P[P_KE], factor * P[P_KE + 1], factor * P[P_KE + 2],
                factor * P[P_KE + 3])
    knee = P[P_KNEE]
    a1, a2 = abs(xe1), abs(xe2)
    f1 = P[P_SLOPE] * a1 if a1 <= knee else P[P_PLATEAU]
    f2 = P[P_SLOPE] * a2 if a2 <= knee else P[P_PLATEAU]
    c = P[P_COUPLING]
    return (factor * f1, factor * c, factor * c, factor * f2)


@jit
def contact_force(P, q1: float, q2: float, xe1: float, xe2: float) -> tuple[float, float]:
    """True F_s = K_s (x_r − x_e), N."""
    dx = P[L1] * math.cos(q1) + P[L2] * math.cos(q1 + q2) - P[X0] - xe1
    dy = P[L1] * math.sin(q1) + P[L2] * math.sin(q1 + q2) - P[X0 + 1] - xe2
    return (P[KS] * dx + P[KS + 1] * dy, P[KS + 2] * dx + P[KS + 3] * dy)


@jit
def friction(P, i: int, w: float) -> float:
    """Joint i's friction torque (N·m) at speed w (rad/s): viscous, Coulomb and Stribeck
    with a regularised sign (module docstring)."""
    stribeck = P[P_STIC + i] * math.exp(-(w / P[P_VSTRIBECK + i]) ** 2)
    return P[P_VISC + i] * w + (P[P_COUL + i] + stribeck) * math.tanh(w / P[P_VSMOOTH + i])


@jit
def derivative(P, x0, x1, x2, x3, x4, x5, x6, x7, tau1, tau2, factor, m0=1.0, m1=1.0):
    """The first 8 entries of ẋ (eq. 1) for the joint torques τ_a = (tau1, tau2) (N·m) the
    drives apply, as an 8-tuple; (m0, m1): the unilateral contact's modes (1: touching)."""
    s1, c1 = math.sin(x0), math.cos(x0)
    s12, c12 = math.sin(x0 + x1), math.cos(x0 + x1)
    l1, l2 = P[L1], P[L2]
    dx = l1 * c1 + l2 * c12 - P[X0] - x4
    dy = l1 * s1 + l2 * s12 - P[X0 + 1] - x5
    F0 = P[KS] * dx + P[KS + 1] * dy
    F1 = P[KS + 2] * dx + P[KS + 3] * dy
    # τ − Jᵀ F − C q̇ − g
    j00, j01, j10, j11 = -l1 * s1 - l2 * s12, -l2 * s12, l1 * c1 + l2 * c12, l2 * c12
    b = P[A_B]
    cq2 = b * math.cos(x1)
    h = b * math.sin(x1)
    g0, g1 = 0.0, 0.0
    if P[GX] != 0.0 or P[GY] != 0.0:
        g0, g1 = gravity_torque(P, x0, x1)
    r0 = tau1 - (j00 * F0 + j10 * F1) + h * x3 * x2 + h * (x2 + x3) * x3 - g0
    r1 = tau2 - (j01 * F0 + j11 * F1) - h * x2 * x2 - g1
    if P[P_FRICTION] != 0.0:
        r0 -= friction(P, 0, x2)
        r1 -= friction(P, 1, x3)
    H00, H01, H11 = P[A_A] + 2.0 * cq2, P[A_C] + cq2, P[A_C]
    det = H00 * H11 - H01 * H01
    ddq1 = (H11 * r0 - H01 * r1) / det
    ddq2 = (H00 * r1 - H01 * r0) / det
    # environment: H_e ẍ_e = F_s − C_e ẋ_e − K_e(x_e) x_e (bilateral), or per axis only
    # while touching and only pushing (unilateral, x_e measured from the surface)
    if P[P_UNILATERAL] == 0.0:
        K = stiffness_matrix(P, x4, x5, factor)
        e0 = F0 - (P[P_CE] * x6 + P[P_CE + 1] * x7) - (K[0] * x4 + K[1] * x5)
        e1 = F1 - (P[P_CE + 2] * x6 + P[P_CE + 3] * x7) - (K[2] * x4 + K[3] * x5)
    else:
        d0, d1 = x4 - P[P_SURFACE], x5 - P[P_SURFACE + 1]
        K = stiffness_matrix(P, d0, d1, factor)
        c0, k0 = P[P_CE] * x6 + P[P_CE + 1] * x7, K[0] * d0 + K[1] * d1
        c1, k1 = P[P_CE + 2] * x6 + P[P_CE + 3] * x7, K[2] * d0 + K[3] * d1
        e0 = F0 - c0 - k0 if m0 != 0.0 and c0 + k0 > 0.0 else F0
        e1 = F1 - c1 - k1 if m1 != 0.0 and c1 + k1 > 0.0 else F1
    M = P[P_HEI:P_HEI + 4]
    return (x2, x3, ddq1, ddq2, x6, x7, M[0] * e0 + M[1] * e1, M[2] * e0 + M[3] * e1)


@jit
def _lagged(u: float, start: float, T: float, s: float) -> float:
    """A first-order lag's output s seconds after ``start`` under the held input u (N·m)."""
    return u + (start - u) * math.exp(-s / T)


@jit
def rk4_step(P, y, u1: float, u2: float, ta1: float, ta2: float, factor: float, h: float,
             m0: float, m1: float):
    """One RK4 step of h (s) from the 8-tuple y with the drives' torques ta starting it, the
    held commands u (N·m) and the contact modes m: (y after it, ta after it)."""
    lag1, lag2 = P[P_LAG], P[P_LAG + 1]
    h2, h6 = 0.5 * h, h / 6.0
    y0, y1, y2, y3, y4, y5, y6, y7 = y
    # the drives' torques at the step's start, middle and end
    s1, s2 = ta1, ta2
    w1 = _lagged(u1, ta1, lag1, h2) if lag1 > 0.0 else u1
    w2 = _lagged(u2, ta2, lag2, h2) if lag2 > 0.0 else u2
    e1 = _lagged(u1, ta1, lag1, h) if lag1 > 0.0 else u1
    e2 = _lagged(u2, ta2, lag2, h) if lag2 > 0.0 else u2
    a = derivative(P, y0, y1, y2, y3, y4, y5, y6, y7, s1, s2, factor, m0, m1)
    b = derivative(P, y0 + h2 * a[0], y1 + h2 * a[1], y2 + h2 * a[2], y3 + h2 * a[3],
                   y4 + h2 * a[4], y5 + h2 * a[5], y6 + h2 * a[6], y7 + h2 * a[7],
                   w1, w2, factor, m0, m1)
    c = derivative(P, y0 + h2 * b[0], y1 + h2 * b[1], y2 + h2 * b[2], y3 + h2 * b[3],
                   y4 + h2 * b[4], y5 + h2 * b[5], y6 + h2 * b[6], y7 + h2 * b[7],
                   w1, w2, factor, m0, m1)
    d = derivative(P, y0 + h * c[0], y1 + h * c[1], y2 + h * c[2], y3 + h * c[3],
                   y4 + h * c[4], y5 + h * c[5], y6 + h * c[6], y7 + h * c[7],
                   e1, e2, factor, m0, m1)
    y0 += h6 * (a[0] + 2.0 * (b[0] + c[0]) + d[0])
    y1 += h6 * (a[1] + 2.0 * (b[1] + c[1]) + d[1])
    y2 += h6 * (a[2] + 2.0 * (b[2] + c[2]) + d[2])
    y3 += h6 * (a[3] + 2.0 * (b[3] + c[3]) + d[3])
    y4 += h6 * (a[4] + 2.0 * (b[4] + c[4]) + d[4])
    y5 += h6 * (a[5] + 2.0 * (b[5] + c[5]) + d[5])
    y6 += h6 * (a[6] + 2.0 * (b[6] + c[6]) + d[6])
    y7 += h6 * (a[7] + 2.0 * (b[7] + c[7]) + d[7])
    return (y0, y1, y2, y3, y4, y5, y6, y7), (e1, e2)


@jit
def touching(P, y, i: int) -> bool:
    """Whether axis i's tool reaches the surface (x_e,i ≥ surface_i)."""
    return y[4 + i] >= P[P_SURFACE + i]


EVENT_ITERATIONS = 60  # bisection steps locating a contact event (to ~1e-18 of a step)
MAX_EVENTS = 8         # per RK4 step; beyond them (a tool resting on the surface with no
                       # force, touching by rounding) the rest of the step is not split


@jit
def advance_by(P, x, u1: float, u2: float, factor: float, duration: float, n: int) -> None:
    """Integrate x in place over ``duration`` s with ``n`` equal RK4 steps under the held
    command u (N·m): the drives' saturation and lag (module docstring) give the torque each
    RK4 stage sees; x in the order of layout.X_*. With unilateral contact, a step over which
    an axis touches or leaves the surface is split at that instant (located by bisection on
    the step's length), so no step integrates across the switch."""
    h = duration / n
    u1 = max(-P[P_TMAX], min(P[P_TMAX], u1))
    u2 = max(-P[P_TMAX + 1], min(P[P_TMAX + 1], u2))
    y = (x[0], x[1], x[2], x[3], x[4], x[5], x[6], x[7])
    ta1 = x[X_TORQUE] if P[P_LAG] > 0.0 else u1
    ta2 = x[X_TORQUE + 1] if P[P_LAG + 1] > 0.0 else u2
    m0, m1 = x[X_CONTACT], x[X_CONTACT + 1]
    unilateral = P[P_UNILATERAL] != 0.0
    for _ in range(n):
        left, events = h, 0
        while left > 0.0:
            y2, ta = rk4_step(P, y, u1, u2, ta1, ta2, factor, left, m0, m1)
            flip0 = unilateral and touching(P, y2, 0) != (m0 != 0.0)
            flip1 = unilateral and touching(P, y2, 1) != (m1 != 0.0)
            events += 1
            if not (flip0 or flip1) or events > MAX_EVENTS:
                if events > MAX_EVENTS:
                    m0 = 1.0 if touching(P, y2, 0) else 0.0
                    m1 = 1.0 if touching(P, y2, 1) else 0.0
                y, (ta1, ta2), left = y2, ta, 0.0
                continue
            # the earliest switch inside the step: bisect its length
            lo, hi = 0.0, left
            for _ in range(EVENT_ITERATIONS):
                mid = 0.5 * (lo + hi)
                ym, _ = rk4_step(P, y, u1, u2, ta1, ta2, factor, mid, m0, m1)
                if (touching(P, ym, 0) != (m0 != 0.0) and unilateral) or (
                        touching(P, ym, 1) != (m1 != 0.0) and unilateral):
                    hi = mid
                else:
                    lo = mid
            y, (ta1, ta2) = rk4_step(P, y, u1, u2, ta1, ta2, factor, hi, m0, m1)
            left -= hi
            m0 = 1.0 if touching(P, y, 0) else 0.0
            m1 = 1.0 if touching(P, y, 1) else 0.0
    x[0], x[1], x[2], x[3], x[4], x[5], x[6], x[7] = y
    x[X_TORQUE], x[X_TORQUE + 1] = ta1, ta2
    x[X_CONTACT], x[X_CONTACT + 1] = m0, m1


@jit
def advance(P, x, tau1: float, tau2: float, factor: float) -> None:
    """One control period T of the plant, in place (P[P_NSUB] RK4 steps)."""
    advance_by(P, x, tau1, tau2, factor, P[PERIOD], int(P[P_NSUB]))


@jit
def check_bounds(P, x, F1: float, F2: float) -> int:
    """OK if the state is physical, else which bound it broke (NON_FINITE, JOINT_SPEED,
    DISPLACEMENT, FORCE: the codes of this module)."""
    for i in range(X_SIZE):
        if not math.isfinite(x[i]):
            return NON_FINITE
    if not (math.isfinite(F1) and math.isfinite(F2)):
        return NON_FINITE
    if max(abs(x[X_DQ]), abs(x[X_DQ + 1])) > P[P_LIM_DQ]:
        return JOINT_SPEED
    q1, q2 = x[X_Q], x[X_Q + 1]
    xr0 = P[L1] * math.cos(q1) + P[L2] * math.cos(q1 + q2) - P[X0]
    xr1 = P[L1] * math.sin(q1) + P[L2] * math.sin(q1 + q2) - P[X0 + 1]
    if max(math.hypot(xr0, xr1), math.hypot(x[X_XE], x[X_XE + 1])) > P[P_LIM_X]:
        return DISPLACEMENT
    if math.hypot(F1, F2) > P[P_LIM_F]:
        return FORCE
    return OK
