"""The task around the force law, compiled: an approach from free space, the contact, a
release (issue 25; docs/contact.md). Without ``approach.enabled`` the law runs from the
first sample, as the paper's examples start (in contact, at zero force). Every refinement
beyond the first design (commit 0f97a84) is a switch or a parameter of ``approach.*``
whose off value gives that design bit for bit.

Phases (layout.PHASES), per sample:

- **approach**: a guarded move along n = reference.value/|reference.value| at
  ``approach.speed``, slowed to ``approach.contact_speed`` from ``approach.slow_distance``
  before the told surface (each speed change a smoothstep over ``approach.accel_time``, long
  against the tool's period on the sensor spring so that the tool does not ring), by a
  Cartesian motion servo with the arm's model (eq. 3): u = H_r (ẍ_t + K_p (x_t − x_r) +
  K_v (ẋ_t − ẋ_r)) + C_r ẋ_r + g_r + F_s. Contact is the measured force along n above
  ``approach.threshold`` for ``approach.debounce`` samples in a row. The surface is located
  from the samples of the touch (the force above ``approach.touch_level``): a least-squares
  line F = k x + b per axis, x_s = −b/k, of the force against the arm's position (the
  encoders: ``approach.touch_on_arm``) or the tool's x_r − K_s⁻¹ F, so that the law's x_e
  (eq. 6), its estimator and its observer start from the surface they touched, not from an
  assumed one. Past the told surface by ``approach.search`` without contact: **missed**
  (hold where it is).
- **contact**: the force law of the scenario (sliding, PI or admittance) with x_r measured
  from the located surface; its reference crosses over from the force at contact (at its
  rate then, braked: ``approach.handover_rate``) to the task's over
  ``approach.handover_time`` (kernel/reference.crossed), and its effort from the servo's
  over ``approach.fade_time``. The observer and the estimator's filters restart at every
  contact, from the tool's motion (``approach.start_moving``); the first contact's slope
  seeds K̂_e (``approach.seed_stiffness``). The adaptation of K̂_e, Ĉ_e is held through the
  impact (``approach.estimate_after``), while the surface is refined from the contact's
  quasi-static samples and the law's origin moved to it (``approach.refine_time``). The
  measured force falling below half the threshold for ``debounce`` samples while the task
  asks for more than the threshold is a lost contact: counted, and the approach begins
  again from where the tool is.
- **retract**: once the task's desired force along n has come back below the threshold (a
  press and release) and the law has brought the force below ``approach.release_level``,
  or a release is asked for (the controller's ~/release service), the servo backs the tool
  off by ``approach.retract`` along −n in ``approach.retract_time`` (a smoothstep: the
  tool's acceleration, which the sensor sees as a pull, stays small) and holds there. The
  adaptation is held while the task asks for less than ``approach.hold_estimate`` of its
  force (the deflection is small and noisy there).
Every phase change crosses the effort over ``approach.fade_time`` from the last one.
"""

from __future__ import annotations

import math

from .jit import jit
from .layout import (
    ADMITTANCE,
    C_AP_ACCEL,
    C_AP_ARMFIT,
    C_AP_CSPEED,
    C_AP_DEBOUNCE,
    C_AP_EST_AFTER,
    C_AP_FADE,
    C_AP_HANDOVER,
    C_AP_HOLD,
    C_AP_KP,
    C_AP_KV,
    C_AP_MOVING,
    C_AP_RATE,
    C_AP_REFINE,
    C_AP_RELEASE,
    C_AP_RETRACT,
    C_AP_RTIME,
    C_AP_SEARCH,
    C_AP_SEED,
    C_AP_SLOW,
    C_AP_SPEED,
    C_AP_THRESH,
    C_AP_TOLD,
    C_AP_TOUCH,
    C_CEHAT,
    C_E_DAMP,
    C_HE,
    C_KEHAT0,
    C_KMAX,
    C_KMIN,
    C_OBS_EN,
    C_PROJ,
    C_RVAL,
    C_TYPE,
    CLS_P,
    CLS_PRIOR_TIME,
    CLS_SIZE,
    CLS_THETA,
    FIT_A,
    FIT_F,
    FIT_N,
    FIT_SIZE,
    FIT_X,
    FIT_XA,
    FIT_XF,
    FIT_XX,
    KS,
    KSI,
    OBS_SIZE,
    OBS_Z,
    PERIOD,
    PH_APPROACH,
    PH_CONTACT,
    PH_MISSED,
    PH_RETRACT,
    S_BRAKE,
    S_CHAT,
    S_CLS,
    S_CONTACT_DF,
    S_CONTACT_F,
    S_CONTACT_K,
    S_CONTACT_T,
    S_CONTACT_X,
    S_EST_HOLD,
    S_FIT,
    S_FIT_V,
    S_KHAT,
    S_LOSSES,
    S_OBS,
    S_OBS_HAS,
    S_PH_COUNT,
    S_PH_T0,
    S_PH_U,
    S_PH_X0,
    S_PHASE,
    S_PRESSED,
    S_PREV,
    S_REFINED,
    S_REL_SEEN,
    S_REL_T,
    S_RELEASE,
    S_SVF_F,
    S_SVF_HAS,
    S_SVF_X,
    S_TOUCH,
    S_TOUCH_HEAD,
    S_TOUCH_XS,
    S_U,
    S_VC,
    S_XC,
    SLIDING,
    TOUCH_ROWS,
)
from .observer import observer_start
from .reference import crossed, smoothstep


@jit
def direction(C) -> tuple[float, float]:
    """n: the unit vector of reference.value (the task's pressing direction)."""
    v0, v1 = C[C_RVAL], C[C_RVAL + 1]
    norm = math.hypot(v0, v1)
    if norm == 0.0:
        return (1.0, 0.0)
    return (v0 / norm, v1 / norm)


@jit
def servo(C, H_r, C_r, g_r, x_r, dx_r, F, xt, vt, at) -> tuple[float, float]:
    """The Cartesian force (N) that makes x_r follow the target (x_t, ẋ_t, ẍ_t) with the
    arm's model (eq. 3) and the measured force compensated."""
    kp, kv = C[C_AP_KP], C[C_AP_KV]
    a0 = at[0] + kp * (xt[0] - x_r[0]) + kv * (vt[0] - dx_r[0])
    a1 = at[1] + kp * (xt[1] - x_r[1]) + kv * (vt[1] - dx_r[1])
    return (H_r[0] * a0 + H_r[1] * a1 + C_r[0] * dx_r[0] + C_r[1] * dx_r[1] + g_r[0] + F[0],
            H_r[2] * a0 + H_r[3] * a1 + C_r[2] * dx_r[0] + C_r[3] * dx_r[1] + g_r[1] + F[1])


@jit
def _ramp(tau: float, T: float) -> tuple[float, float, float]:
    """A smoothstep σ from 0 to 1 over T (s) started at τ = 0: (σ, σ̇ (1/s), ∫₀^τ σ (s))."""
    if tau <= 0.0:
        return 0.0, 0.0, 0.0
    r = tau / T
    if r < 1.0:
        s, ds, _ = smoothstep(r, T)
        return s, ds, T * r * r * r * r * (2.5 - 3.0 * r + r * r)
    return 1.0, 0.0, 0.5 * T + tau - T


@jit
def slowdown(C, S, n) -> float:
    """When (s after the phase's start) the approach slows from ``approach.speed`` to
    ``approach.contact_speed``, so that it moves at the contact speed from
    ``approach.slow_distance`` before the told surface on; −1 for one speed all the way
    (the contact speed if the slow zone begins too near for the two ramps)."""
    v1, v2, Ta = C[C_AP_SPEED], C[C_AP_CSPEED], C[C_AP_ACCEL]
    if not 0.0 < v2 < v1:
        return -1.0
    told = C[C_AP_TOLD] * n[0] + C[C_AP_TOLD + 1] * n[1]
    D = told - C[C_AP_SLOW] - (S[S_PH_X0] * n[0] + S[S_PH_X0 + 1] * n[1])
    # the slow-down ramp (Ta) ends where the distance D is covered
    tau_d = (D - 0.5 * (v2 - v1) * Ta) / v1 - 0.5 * Ta
    return tau_d if tau_d >= Ta else -1.0


@jit
def approach_target(C, S, t: float, n) -> tuple:
    """(x_t, ẋ_t, ẍ_t) of the guarded move along n from the phase's start: ``approach.speed``
    reached by a smoothstep over ``approach.accel_time``, and with a contact speed, slowed to
    it by a second smoothstep (:func:`slowdown`); each a superposition of smoothsteps."""
    tau, v = t - S[S_PH_T0], C[C_AP_SPEED]
    Ta = C[C_AP_ACCEL]
    s, ds, p = _ramp(tau, Ta)
    tau_d = slowdown(C, S, n)
    if C[C_AP_CSPEED] > 0.0 and C[C_AP_CSPEED] < v and tau_d < 0.0:
        v = C[C_AP_CSPEED]       # in the slow zone from the start
    x0, x1 = S[S_PH_X0], S[S_PH_X0 + 1]
    if tau_d < 0.0:
        return ((x0 + v * p * n[0], x1 + v * p * n[1]), (v * s * n[0], v * s * n[1]),
                (v * ds * n[0], v * ds * n[1]))
    dv = C[C_AP_CSPEED] - v
    s2, ds2, p2 = _ramp(tau - tau_d, Ta)
    pp, vv, aa = v * p + dv * p2, v * s + dv * s2, v * ds + dv * ds2
    return ((x0 + pp * n[0], x1 + pp * n[1]), (vv * n[0], vv * n[1]), (aa * n[0], aa * n[1]))


@jit
def retract_target(C, S, t: float, n) -> tuple:
    """(x_t, ẋ_t, ẍ_t) of the release: back by the retract distance along −n in the retract
    time (a smoothstep), then held."""
    T, d = C[C_AP_RTIME], C[C_AP_RETRACT]
    tau = t - S[S_PH_T0]
    s, ds, dds = smoothstep(tau / T, T) if tau < T else (1.0, 0.0, 0.0)
    x0, x1 = S[S_PH_X0], S[S_PH_X0 + 1]
    return ((x0 - d * s * n[0], x1 - d * s * n[1]), (-d * ds * n[0], -d * ds * n[1]),
            (-d * dds * n[0], -d * dds * n[1]))


@jit
def _enter(S, phase: int, t: float, x_r) -> None:
    """Phase ``phase`` from t (s) at x_r (m); its effort fades in from the last one."""
    S[S_PHASE], S[S_PH_T0], S[S_PH_COUNT] = phase, t, 0.0
    S[S_PH_X0], S[S_PH_X0 + 1] = x_r[0], x_r[1]
    S[S_PH_U], S[S_PH_U + 1] = S[S_U], S[S_U + 1]


@jit
def faded(C, S, t: float, u) -> tuple[float, float]:
    """The phase's Cartesian force u (N) crossed over from the last phase's in the fade
    time."""
    T = C[C_AP_FADE]
    tau = t - S[S_PH_T0]
    if T <= 0.0 or tau >= T:
        return u
    s = smoothstep(tau / T, T)[0]
    return (S[S_PH_U] + s * (u[0] - S[S_PH_U]), S[S_PH_U + 1] + s * (u[1] - S[S_PH_U + 1]))


@jit
def _touch(S, x0: float, x1: float, F0: float, F1: float) -> None:
    h = int(S[S_TOUCH_HEAD])
    j = S_TOUCH + 4 * h
    S[j], S[j + 1], S[j + 2], S[j + 3] = x0, x1, F0, F1
    S[S_TOUCH_HEAD] = (h + 1) % TOUCH_ROWS


@jit
def touch_fit(C, S, i: int) -> tuple[int, float, float, float]:
    """Axis i's touch, the kept samples with the force above the touch level: their number,
    the slope k (N/m) and intercept b (N) of the least-squares line F = k x + b of the force
    against the tool's position x_r − K_s⁻¹F (or, with ``approach.touch_on_arm``, against
    the arm's x_r, which the encoders give without the sensor's noise; k is then the series
    stiffness of sensor and surface), and the force's rate (N/s, a line of F against
    time)."""
    n, sx, sf, sxx, sxf = 0, 0.0, 0.0, 0.0, 0.0
    st, stt, stf = 0.0, 0.0, 0.0
    head, T = int(S[S_TOUCH_HEAD]), C[PERIOD]
    arm = C[C_AP_ARMFIT] != 0.0
    for r in range(TOUCH_ROWS):
        j = S_TOUCH + 4 * r
        x, f = S[j + i], S[j + 2 + i]
        if arm:
            x += C[KSI + 2 * i] * S[j + 2] + C[KSI + 2 * i + 1] * S[j + 3]
        if f > C[C_AP_TOUCH]:
            n += 1
            sx, sf, sxx, sxf = sx + x, sf + f, sxx + x * x, sxf + x * f
            tt = -T * ((head - 1 - r) % TOUCH_ROWS)  # s before the newest sample
            st, stt, stf = st + tt, stt + tt * tt, stf + tt * f
    k, b, rate = 0.0, 0.0, 0.0
    den = n * sxx - sx * sx
    if n >= 4 and den > 0.0:
        k = (n * sxf - sx * sf) / den
        b = (sf - k * sx) / n
        dt = n * stt - st * st
        rate = (n * stf - st * sf) / dt if dt > 0.0 else 0.0
    return n, k, b, rate


@jit
def locate_surface(C, S, xt0: float, xt1: float, F0: float, F1: float
                   ) -> tuple[float, float]:
    """Where the surface is per axis (m): x_s = −b/k of :func:`touch_fit`'s line; with
    fewer than 4 samples (a stiff surface or a fast approach) or no positive slope,
    x − F/k̂_e(0) of the newest."""
    out = [xt0 - F0 / C[C_KEHAT0], xt1 - F1 / C[C_KEHAT0 + 3]]
    for i in range(2):
        n, k, b, _ = touch_fit(C, S, i)
        if n >= 4 and k > 0.0:
            out[i] = -b / k
    return (out[0], out[1])


@jit
def surface_stiffness(C, i: int, k: float) -> float:
    """The surface's stiffness (N/m; 0: none) on axis i from the touch line's slope k:
    k itself, or with ``approach.touch_on_arm`` the k_e of the series stiffness
    k = k_s k_e/(k_s + k_e), only for a surface softer than the sensor (k < k_s/2: for a
    stiffer one k_e = k k_s/(k_s − k) magnifies the slope's error without bound)."""
    if k <= 0.0:
        return 0.0
    if C[C_AP_ARMFIT] == 0.0:
        return k
    ks = C[KS + 3 * i]
    return k * ks / (ks - k) if k < 0.5 * ks else 0.0


@jit
def contact_rate(C, S, dx_r, i: int, k: float, rate: float) -> float:
    """The force's rate (N/s, ≥ 0) on axis i at contact: the touch's slope in time, or,
    without one, the series stiffness of sensor and k̂ (the touch's or k̂_e(0)) times the
    arm's speed."""
    if rate > 0.0:
        return rate
    kk = k if k > 0.0 else C[C_KEHAT0 + 3 * i]
    ks = C[KS + 3 * i]
    return max(0.0, kk * ks / (kk + ks) * dx_r[i])


@jit
def start_moving(C, S, x_r, dx_r, F1: float, F2: float) -> None:
    """The sliding law's observer and the estimator's filters started at contact from the
    tool's motion (ẋ_e = ẋ_r − K_s⁻¹Ḟ) and the touch's force (f_e = F, its rate), one period
    back, so that the first sample's time update brings them to now (observer.py)."""
    T = C[PERIOD]
    K = S[S_KHAT:S_KHAT + 4]
    y, v, f, df = [0.0, 0.0], [0.0, 0.0], (F1, F2), [0.0, 0.0]
    for i in range(2):
        df[i] = S[S_CONTACT_DF + i]
        y[i] = (x_r[i] - S[S_CONTACT_X + i]) - (C[KSI + 2 * i] * F1 + C[KSI + 2 * i + 1] * F2)
        v[i] = dx_r[i] - (C[KSI + 2 * i] * df[0] + C[KSI + 2 * i + 1] * df[1])
    observer_start(C, S, y[0], y[1], K[0], K[3], C[C_HE], C[C_HE + 3])
    for i in range(2):
        b = S_OBS + OBS_SIZE * i
        S[b + OBS_Z], S[b + OBS_Z + 1], S[b + OBS_Z + 2] = (y[i] - T * v[i], v[i],
                                                            f[i] - T * df[i])
        S[S_PREV + i] = x_r[i] - S[S_CONTACT_X + i] - T * dx_r[i]
        S[S_PREV + 2 + i] = dx_r[i]
        S[S_SVF_X + 2 * i], S[S_SVF_X + 2 * i + 1] = y[i] - T * v[i], v[i]
        S[S_SVF_F + 2 * i], S[S_SVF_F + 2 * i + 1] = f[i] - T * df[i], df[i]
    S[S_OBS_HAS] = S[S_SVF_HAS] = 1.0


@jit
def seed_stiffness(C, S, k0: float, k1: float) -> None:
    """K̂_e's diagonal and the damping least squares' k from the touch's slopes (N/m; an axis
    without one keeps its value), within the projection's [k_min, k_max]."""
    for i in range(2):
        k = k0 if i == 0 else k1
        if k > 0.0:
            k = min(max(k, C[C_KMIN]), C[C_KMAX]) if C[C_PROJ] != 0 else k
            S[S_KHAT + 3 * i] = k
            S[S_CLS + CLS_SIZE * i + CLS_THETA] = k


@jit
def _contact(C, S, t: float, x_r, dx_r, xt0: float, xt1: float, F1: float, F2: float
             ) -> None:
    """Contact detected at t: the surface located, the hand-over's start (force, its rate,
    the braking time), the law's state restarted there."""
    n0, k0, _, r0 = touch_fit(C, S, 0)
    n1, k1, _, r1 = touch_fit(C, S, 1)
    xs = locate_surface(C, S, xt0, xt1, F1, F2)
    S[S_CONTACT_T] = t
    S[S_CONTACT_X], S[S_CONTACT_X + 1] = xs
    S[S_TOUCH_XS], S[S_TOUCH_XS + 1] = xs
    S[S_FIT:S_FIT + 2 * FIT_SIZE] = 0.0
    S[S_REFINED] = 0.0
    S[S_CONTACT_F], S[S_CONTACT_F + 1] = F1, F2
    S[S_CONTACT_K] = surface_stiffness(C, 0, k0) if n0 >= 4 else 0.0
    S[S_CONTACT_K + 1] = surface_stiffness(C, 1, k1) if n1 >= 4 else 0.0
    for i in range(2):
        dF = contact_rate(C, S, dx_r, i, S[S_CONTACT_K + i], r0 if i == 0 else r1)
        S[S_CONTACT_DF + i] = dF if C[C_AP_RATE] != 0.0 else 0.0
        # braked within the hand-over so that the force it adds, Ḟ_c T_b/2, is at most half
        # of what is left to the task's value
        left = abs(C[C_RVAL + i] - (F1 if i == 0 else F2))
        S[S_BRAKE + i] = min(C[C_AP_HANDOVER], left / dF) if dF > 0.0 else 0.0
    S[S_OBS_HAS] = S[S_SVF_HAS] = 0.0   # the observer and filters restart here
    sliding = C[C_TYPE] == SLIDING
    if sliding and C[C_AP_SEED] != 0.0 and S[S_LOSSES] == 0.0:
        seed_stiffness(C, S, S[S_CONTACT_K], S[S_CONTACT_K + 1])
    if C[C_AP_MOVING] != 0.0:
        if sliding and C[C_OBS_EN] != 0.0:
            start_moving(C, S, x_r, dx_r, F1, F2)
        elif C[C_TYPE] == ADMITTANCE:  # the virtual mass starts where, and as, the arm moves
            for i in range(2):
                S[S_XC + i], S[S_VC + i] = x_r[i] - S[S_CONTACT_X + i], dx_r[i]


@jit
def shift_origin(S, d0: float, d1: float) -> None:
    """The law's origin of x_r moved by d (m): every position kept in its coordinates (the
    observer's x̂_e and last x_r, the estimator's filtered deflection, the admittance's
    x_c) moves by −d, so that no signal of the law jumps."""
    d = (d0, d1)
    for i in range(2):
        S[S_CONTACT_X + i] += d[i]
        S[S_PREV + i] -= d[i]
        S[S_OBS + OBS_SIZE * i + OBS_Z] -= d[i]
        S[S_SVF_X + 2 * i] -= d[i]
        S[S_XC + i] -= d[i]


@jit
def _line(n: float, sx: float, sxx: float, sf: float, sxf: float) -> tuple[float, float]:
    """The least-squares line F = k x + b from its sums (k = 0 where it has none)."""
    den = n * sxx - sx * sx
    if den <= 0.0:
        return 0.0, 0.0
    k = (n * sxf - sx * sf) / den
    return k, (sf - k * sx) / n


@jit
def refine(C, S, t: float, x_r, dx_r, F1: float, F2: float) -> None:
    """One sample of the contact's line per axis: the measured force against the arm's
    position x_r, which the encoders give without noise (so the sensor's noise and the
    tool's ringing are in F only and average out), less the tool's inertial force. With the
    tool (H_e) between sensor and surface, F = k_c (x_r − x_s) + α H_e ẍ_e, k_c the series
    stiffness and α = k_s/(k_s + k_e) = 1 − k_c/k_s; ẍ_e ≈ ẍ_r at the task's pace. The sums
    keep the force and H_e ẍ_r apart, so α comes from the line's own slope. The law's origin
    moves from the touch's x_touch to the line's x_s by a smoothstep over
    ``approach.refine_time`` that ends when the estimator's hold after the contact
    (``approach.estimate_after``) does, and follows the line from then on
    (:func:`shift_origin`)."""
    T = C[C_AP_REFINE]
    first = S[S_FIT + FIT_N] == 0.0
    a0 = 0.0 if first else (dx_r[0] - S[S_FIT_V]) / C[PERIOD]
    a1 = 0.0 if first else (dx_r[1] - S[S_FIT_V + 1]) / C[PERIOD]
    S[S_FIT_V], S[S_FIT_V + 1] = dx_r[0], dx_r[1]
    He = C[C_HE:C_HE + 4]
    F = (F1, F2)
    acc = (He[0] * a0 + He[1] * a1, He[2] * a0 + He[3] * a1)  # H_e ẍ_r, N
    # the blend ends as the estimator's hold after the contact does (estimate_held)
    w = (t - S[S_CONTACT_T] - max(0.0, C[C_AP_EST_AFTER] - T)) / T
    w = 0.0 if w <= 0.0 else (1.0 if w >= 1.0 else smoothstep(w, T)[0])
    d = [0.0, 0.0]
    for i in range(2):
        j = S_FIT + FIT_SIZE * i
        x = x_r[i] - S[S_TOUCH_XS + i]
        S[j + FIT_N] += 1.0
        S[j + FIT_X] += x
        S[j + FIT_XX] += x * x
        S[j + FIT_F] += F[i]
        S[j + FIT_XF] += x * F[i]
        S[j + FIT_A] += acc[i]
        S[j + FIT_XA] += x * acc[i]
        if w == 0.0:
            continue
        n, sx, sxx = S[j + FIT_N], S[j + FIT_X], S[j + FIT_XX]
        k, _ = _line(n, sx, sxx, S[j + FIT_F], S[j + FIT_XF])
        alpha = min(1.0, max(0.0, 1.0 - k / C[KS + 3 * i]))
        k, b = _line(n, sx, sxx, S[j + FIT_F] - alpha * S[j + FIT_A],
                     S[j + FIT_XF] - alpha * S[j + FIT_XA])
        if k > 0.0:
            d[i] = S[S_TOUCH_XS + i] - w * b / k - S[S_CONTACT_X + i]
    if d[0] != 0.0 or d[1] != 0.0:
        shift_origin(S, d[0], d[1])
    if w == 1.0 and S[S_REFINED] == 0.0:
        S[S_REFINED] = 1.0
        if C[C_TYPE] == SLIDING and C[C_E_DAMP] != 0:
            restart_damping(C, S)


@jit
def restart_damping(C, S) -> None:
    """The damping least squares (law.damping_update) restarted from its prior at the
    present k̂_ii: what it fitted before the surface was refined came from a wrong origin
    (core/pack.controller_state has the same prior)."""
    for i in range(2):
        j, k = S_CLS + CLS_SIZE * i, S[S_KHAT + 3 * i]
        S[j + CLS_THETA], S[j + CLS_THETA + 1] = k, C[C_CEHAT + 3 * i]
        S[j + CLS_P], S[j + CLS_P + 1] = k * k, 0.0
        S[j + CLS_P + 2] = (abs(k) * CLS_PRIOR_TIME) ** 2
        S[S_CHAT + i] = C[C_CEHAT + 3 * i]


@jit
def estimate_held(C, S, t: float, asked: float) -> bool:
    """Whether the sliding law's adaptation (K̂_e, Ĉ_e) is held this sample: for
    ``approach.estimate_after`` s after a contact (the impact's transient, when the tool's
    inertia and not the surface is what the sensor sees, at a deflection of micrometres on a
    stiff surface) and, once pressed, while the task asks for less than
    ``approach.hold_estimate`` of |reference.value| along n (N; the release)."""
    if t - S[S_CONTACT_T] < C[C_AP_EST_AFTER]:
        return True
    return (C[C_AP_HOLD] > 0.0 and S[S_PRESSED] != 0.0
            and asked < C[C_AP_HOLD] * math.hypot(C[C_RVAL], C[C_RVAL + 1]))


@jit
def released(C, S, Fn: float) -> bool:
    """Whether a release the task asks for may retract: at once, or once the law has brought
    the measured force along n (N) below ``approach.release_level`` for debounce samples,
    so that the tool leaves the surface unloaded."""
    if C[C_AP_RELEASE] <= 0.0:
        return True
    S[S_PH_COUNT] = S[S_PH_COUNT] + 1.0 if Fn < C[C_AP_RELEASE] else 0.0
    return S[S_PH_COUNT] >= C[C_AP_DEBOUNCE]


@jit
def supervise(C, S, t: float, H_r, C_r, g_r, x_r, dx_r, F1: float, F2: float, Fd):
    """This sample's phase (module docstring): (True, _) when the force law acts (the
    caller runs it from the located surface with :func:`handed_over`'s reference, its
    effort :func:`faded`), else (False, the servo's Cartesian force, N)."""
    n = direction(C)
    Fn = F1 * n[0] + F2 * n[1]
    thr = C[C_AP_THRESH]
    ksi = C[KSI:KSI + 4]
    xt0 = x_r[0] - (ksi[0] * F1 + ksi[1] * F2)   # the tool's position (eq. 6 from x_r)
    xt1 = x_r[1] - (ksi[2] * F1 + ksi[3] * F2)
    F = (F1, F2)
    if S[S_PHASE] == PH_APPROACH:
        _touch(S, xt0, xt1, F1, F2)
        S[S_PH_COUNT] = S[S_PH_COUNT] + 1.0 if Fn > thr else 0.0
        xt, vt, at = approach_target(C, S, t, n)
        told = C[C_AP_TOLD] * n[0] + C[C_AP_TOLD + 1] * n[1]
        if S[S_PH_COUNT] >= C[C_AP_DEBOUNCE]:
            _contact(C, S, t, x_r, dx_r, xt0, xt1, F1, F2)
            _enter(S, PH_CONTACT, t, x_r)
        elif xt[0] * n[0] + xt[1] * n[1] > told + C[C_AP_SEARCH]:
            _enter(S, PH_MISSED, t, x_r)
        else:
            return False, faded(C, S, t, servo(C, H_r, C_r, g_r, x_r, dx_r, F, xt, vt, at))
    if S[S_PHASE] == PH_CONTACT:
        asked = Fd[0] * n[0] + Fd[1] * n[1]
        # (a requested release brings the force down on purpose: no loss then)
        if asked > thr and t - S[S_CONTACT_T] > C[C_AP_HANDOVER] and S[S_REL_SEEN] == 0.0:
            S[S_PRESSED] = 1.0
            S[S_PH_COUNT] = S[S_PH_COUNT] + 1.0 if Fn < 0.5 * thr else 0.0
            if S[S_PH_COUNT] >= C[C_AP_DEBOUNCE]:  # lost: approach again from here
                S[S_LOSSES] += 1.0
                S[S_TOUCH:S_TOUCH + 4 * TOUCH_ROWS] = 0.0
                _enter(S, PH_APPROACH, t, x_r)
                xt, vt, at = approach_target(C, S, t, n)
                return False, faded(C, S, t, servo(C, H_r, C_r, g_r, x_r, dx_r, F, xt, vt,
                                                   at))
        S[S_EST_HOLD] = 1.0 if estimate_held(C, S, t, asked) else 0.0
        if S[S_RELEASE] != 0.0 and C[C_AP_RELEASE] > 0.0:
            # a requested release: the law brings the force down to 0 over the hand-over
            # time (handed_over), then the retract once it is below the release level
            if S[S_REL_SEEN] == 0.0:
                S[S_REL_SEEN], S[S_REL_T], S[S_PH_COUNT] = 1.0, t, 0.0
            S[S_EST_HOLD] = 1.0
            down = t - S[S_REL_T] >= C[C_AP_HANDOVER] and released(C, S, Fn)
        else:
            down = S[S_RELEASE] != 0.0 or (S[S_PRESSED] != 0.0 and asked < thr
                                           and released(C, S, Fn))
        if down:
            S[S_EST_HOLD] = 0.0
            _enter(S, PH_RETRACT, t, x_r)
        else:
            if C[C_AP_REFINE] > 0.0:
                refine(C, S, t, x_r, dx_r, F1, F2)
            return True, (0.0, 0.0)
    if S[S_PHASE] == PH_RETRACT:
        xt, vt, at = retract_target(C, S, t, n)
    else:  # missed: hold where it gave up
        xt, vt, at = (S[S_PH_X0], S[S_PH_X0 + 1]), (0.0, 0.0), (0.0, 0.0)
    return False, faded(C, S, t, servo(C, H_r, C_r, g_r, x_r, dx_r, F, xt, vt, at))


@jit
def braked(f0: float, df0: float, T: float, tau: float) -> tuple[float, float, float]:
    """The force from f0 at rate df0 (N/s) braked to rest over T (s): f0 + ḟ0 g(τ) with
    g = τ − τ³/T² + τ⁴/(2T³) (ġ from 1 to 0, g̈ 0 at both ends), f0 + ḟ0 T/2 after T."""
    if T <= 0.0 or df0 == 0.0:
        return f0, 0.0, 0.0
    if tau >= T:
        return f0 + 0.5 * df0 * T, 0.0, 0.0
    r = tau / T
    g = tau * (1.0 - r * r + 0.5 * r * r * r)
    dg = 1.0 - 3.0 * r * r + 2.0 * r * r * r
    ddg = (-6.0 * r + 6.0 * r * r) / T
    return f0 + df0 * g, df0 * dg, df0 * ddg


@jit
def handed_over(C, S, t: float, Fd, dFd, ddFd):
    """The law's reference in contact: from the force at contact (at rest, or at its rate
    there braked over S_BRAKE) to the task's over the hand-over time; after a requested
    release (S_REL_SEEN) crossed from that to 0 over the hand-over time."""
    Fd, dFd, ddFd = _handed(C, S, t, Fd, dFd, ddFd)
    if S[S_REL_SEEN] == 0.0:
        return Fd, dFd, ddFd
    T = C[C_AP_HANDOVER]
    tau = t - S[S_REL_T]
    s, ds, dds = smoothstep(min(max(tau, 0.0) / T, 1.0), T) if T > 0.0 else (1.0, 0.0, 0.0)
    x = crossed(Fd[0], dFd[0], ddFd[0], 0.0, 0.0, 0.0, s, ds, dds)
    y = crossed(Fd[1], dFd[1], ddFd[1], 0.0, 0.0, 0.0, s, ds, dds)
    return (x[0], y[0]), (x[1], y[1]), (x[2], y[2])


@jit
def _handed(C, S, t: float, Fd, dFd, ddFd):
    """The hand-over at contact (:func:`handed_over`)."""
    T = C[C_AP_HANDOVER]
    tau = t - S[S_CONTACT_T]
    if T <= 0.0 or tau >= T:
        return Fd, dFd, ddFd
    s, ds, dds = smoothstep(max(tau, 0.0) / T, T)
    o0 = braked(S[S_CONTACT_F], S[S_CONTACT_DF], S[S_BRAKE], max(tau, 0.0))
    o1 = braked(S[S_CONTACT_F + 1], S[S_CONTACT_DF + 1], S[S_BRAKE + 1], max(tau, 0.0))
    x = crossed(o0[0], o0[1], o0[2], Fd[0], dFd[0], ddFd[0], s, ds, dds)
    y = crossed(o1[0], o1[1], o1[2], Fd[1], dFd[1], ddFd[1], s, ds, dds)
    return (x[0], y[0]), (x[1], y[1]), (x[2], y[2])
