"""The controllers, compiled: the sampled sliding law (section 3.1), its estimator (section
3.2), the two baselines and the safety stage. See core/law.py, core/estimator.py and
core/baselines.py for the equations in words and docs/paper_notes.md for every reading.

Per sample, from the measured joint state and wrist force (sliding law):

    x_e = x_r − K_s⁻¹ F_s,  ẋ_e = ẋ_r − K_s⁻¹ Ḟ_s                        (eq. 6)
    s   = (Ḟ_s − Ḟ_d) + Λ (F_s − F_d)                                  (eq. 4)
    û   = F_s + C_r ẋ_r + g_r + H_r K_s⁻¹ [F̈_d − Λ(Ḟ_s − Ḟ_d)]
          + H_r H_e⁻¹ (F_s − Ĉ_e ẋ_e − K̂_e x_e)                         (eq. 5, ERRATA 1)
    Qσ  = H_r (N σ + m),  σ = s / (‖s‖ + δ),  m_i = p_i sgn(s_i)         (eqs. 7, 14, 15)
    p   = |H_e⁻¹| (D_c |Ĉ_e ẋ_e| + D_k |K̂_e x_e|)                        (eqs. 16–17, ERRATA 3)
    K_d ẋ_r = w ẋ_rᵀ[(û − Qσ − F_s − g_r) + G ẋ_r] / (‖w‖² + ε)          (eq. 18, ERRATA 2)
    u   = û − Qσ − K_d ẋ_r,  τ = Jᵀ u                                   (eqs. 9, 3)

Ḟ_s and ẍ_e are causal backward differences of the samples (optionally low-passed), over
the time between their stamps (a lost sample gives the slope over the gap).
"""

from __future__ import annotations

import math

from .arm import cartesian, displacement, inv2, mm2
from .disturbance import joint_disturbance, record_effort
from .jit import jit
from .layout import (
    ABSORB_OFF,
    ABSORB_SQUARED,
    BOUND_ELEMENTWISE,
    C_ABSORB,
    C_AD,
    C_AK,
    C_ALPHA,
    C_AM,
    C_AP_EN,
    C_AP_TOLD,
    C_BOUND,
    C_CEHAT,
    C_DC,
    C_DELTA,
    C_DOB_W,
    C_E_AMIN,
    C_E_BOUND,
    C_E_DAMP,
    C_E_EN,
    C_E_GAMMA,
    C_E_HHI,
    C_E_HLO,
    C_E_INERTIA,
    C_E_MU,
    C_E_NORM,
    C_E_START,
    C_E_STRUCT,
    C_E_XMIN,
    C_EPS,
    C_G,
    C_HE,
    C_HEI,
    C_ILIM,
    C_KDD,
    C_KI,
    C_KP,
    C_KPD,
    C_KV,
    C_LAM,
    C_MAXE,
    C_MAXR,
    C_N,
    C_OBS_B,
    C_OBS_EN,
    C_OBS_N,
    C_OBS_R,
    C_PHI,
    C_PHI_RATE,
    C_PROJ,
    C_REF_ABS,
    C_REF_EN,
    C_SMAXDQ,
    C_SMAXF,
    C_SVF_W,
    C_SWITCH,
    C_TYPE,
    CLS_P,
    CLS_SIZE,
    CLS_THETA,
    DIAGONAL,
    DIFF_HAS,
    DIFF_LAST,
    DIFF_RATE,
    DIFF_T,
    HLS_P,
    HLS_SIZE,
    HLS_THETA,
    KS,
    KSI,
    OBS_SIZE,
    OBS_Z,
    PERIOD,
    PI,
    S_CHAT,
    S_CLS,
    S_CONTACT_X,
    S_DELTA,
    S_DF,
    S_DIFF_F,
    S_DIFF_V,
    S_DK,
    S_DXE,
    S_ERR,
    S_EST_HOLD,
    S_FD,
    S_HHAT,
    S_HLS,
    S_INT,
    S_KHAT,
    S_LAST_TAU,
    S_OBS,
    S_OBS_HAS,
    S_PREV,
    S_S,
    S_SVF_X,
    S_TAU,
    S_U,
    S_VC,
    S_XC,
    S_XE,
    SLIDING,
    SWITCH_SIGN,
)
from .observer import (
    damping_model,
    observer_start,
    observer_step,
    predict,
    project_stiffness,
    push_u,
    reference_model,
    svf_filtered,
)
from .task import faded, handed_over, supervise


# -- signals ---------------------------------------------------------------------------------
@jit
def differentiate(S, i: int, y0: float, y1: float, t: float, period: float, alpha: float
                  ) -> tuple[float, float]:
    """Backward difference of a sampled 2-vector, low-passed with ``alpha`` (1: none);
    S[i:] is a differentiator block (layout.DIFF_*)."""
    last, rate = i + DIFF_LAST, i + DIFF_RATE
    if S[i + DIFF_HAS] != 0.0:
        T = period
        gap = t - S[i + DIFF_T]
        if gap > 1.5 * T:  # samples were lost: the slope over the whole gap
            T = gap
        r0 = (y0 - S[last]) / T
        r1 = (y1 - S[last + 1]) / T
        S[rate] += alpha * (r0 - S[rate])
        S[rate + 1] += alpha * (r1 - S[rate + 1])
    S[last], S[last + 1], S[i + DIFF_T], S[i + DIFF_HAS] = y0, y1, t, 1.0
    return (S[rate], S[rate + 1])


@jit
def environment_state(k, xr0, xr1, dxr0, dxr1, F0, F1, dF0, dF1):
    """x_e and ẋ_e from the robot's motion and the sensor (eq. 6); k = K_s⁻¹."""
    return ((xr0 - (k[0] * F0 + k[1] * F1), xr1 - (k[2] * F0 + k[3] * F1)),
            (dxr0 - (k[0] * dF0 + k[1] * dF1), dxr1 - (k[2] * dF0 + k[3] * dF1)))


@jit
def _mv(M, v0: float, v1: float) -> tuple[float, float]:
    return (M[0] * v0 + M[1] * v1, M[2] * v0 + M[3] * v1)


@jit
def _sgn(v: float) -> float:
    return 0.0 if v == 0.0 else math.copysign(1.0, v)


@jit
def model_hei(C) -> tuple[float, float, float, float]:
    """controller.H_e⁻¹ (1/kg), as the law takes it."""
    return (C[C_HEI], C[C_HEI + 1], C[C_HEI + 2], C[C_HEI + 3])


# -- sliding law (eqs. 4-18) ---------------------------------------------------------------
@jit
def uncertainty_bound(C, cx, kx, D_k, Hei) -> tuple[float, float]:
    """p of eq. 16 (m/s²) for Ĉ_e ẋ_e = cx and K̂_e x_e = kx (N) and the law's H_e⁻¹ Hei."""
    if C[C_BOUND] == BOUND_ELEMENTWISE:  # elementwise: a true bound (ERRATA 3)
        dc = _mv(C[C_DC:C_DC + 4], abs(cx[0]), abs(cx[1]))
        dk = _mv(D_k, abs(kx[0]), abs(kx[1]))
        return _mv((abs(Hei[0]), abs(Hei[1]), abs(Hei[2]), abs(Hei[3])), dc[0] + dk[0],
                   dc[1] + dk[1])
    # |a_1| + |a_2| as printed (eq. 16)
    dcx = _mv(C[C_DC:C_DC + 4], cx[0], cx[1])
    dkx = _mv(D_k, kx[0], kx[1])
    a1 = _mv(Hei, dcx[0], dcx[1])
    a2 = _mv(Hei, dkx[0], dkx[1])
    return (abs(a1[0]) + abs(a2[0]), abs(a1[1]) + abs(a2[1]))


@jit
def sliding_law(C, H_r, C_r, g_r, dx_r, F, dF, x_e, dx_e, Fd, dFd, ddFd, K_hat, D_k, phi,
                Hei):
    """(u, s): the Cartesian force u (N) of eq. 9 and the sliding variable s (N/s), a pure
    function of the signals (the continuous mode passes the exact Ḟ_s); phi is the
    saturation's boundary layer per axis (N/s), Hei the H_e⁻¹ of eqs. 5 and 16 (1/kg:
    controller.H_e's, or the estimate of estimator.inertia)."""
    z = (0.0, 0.0)
    return relative_sliding_law(C, H_r, C_r, g_r, dx_r, F, dF, x_e, dx_e, Fd, dFd, ddFd, K_hat,
                                D_k, phi, Hei, z, z)


@jit
def relative_sliding_law(C, H_r, C_r, g_r, dx_r, F, dF, x_e, dx_e, Fd, dFd, ddFd, K_hat, D_k,
                         phi, Hei, v_d, a_d):
    """:func:`sliding_law` with eq. 18 absorbing the robot's motion relative to a reference
    motion v_d (m/s, its rate a_d m/s²): ẋ_r − v_d in place of ẋ_r, and H_r a_d + C_r v_d
    taken out of the power it removes (docs/real_sensor.md, step 12); v_d = a_d = 0 is eq. 18."""
    lam0, lam1 = C[C_LAM], C[C_LAM + 1]
    Ksi = C[KSI:KSI + 4]
    # eq. 4
    eF0, eF1 = F[0] - Fd[0], F[1] - Fd[1]
    edF0, edF1 = dF[0] - dFd[0], dF[1] - dFd[1]
    s0, s1 = edF0 + lam0 * eF0, edF1 + lam1 * eF1
    # eq. 5 (with F̈_d, ERRATA 1)
    Crdx = _mv(C_r, dx_r[0], dx_r[1])
    acc = _mv(Ksi, ddFd[0] - lam0 * edF0, ddFd[1] - lam1 * edF1)
    cx = _mv(C[C_CEHAT:C_CEHAT + 4], dx_e[0], dx_e[1])
    kx = _mv(K_hat, x_e[0], x_e[1])
    env = _mv(Hei, F[0] - cx[0] - kx[0], F[1] - cx[1] - kx[1])
    Ha = _mv(H_r, acc[0] + env[0], acc[1] + env[1])
    uh0 = F[0] + Crdx[0] + g_r[0] + Ha[0]
    uh1 = F[1] + Crdx[1] + g_r[1] + Ha[1]
    # eqs. 14-17: Qσ = H_r (N σ + m)
    ns = math.hypot(s0, s1)
    delta = C[C_DELTA]
    sig0, sig1 = s0 / (ns + delta), s1 / (ns + delta)
    pb = uncertainty_bound(C, cx, kx, D_k, Hei)
    if C[C_SWITCH] == SWITCH_SIGN:
        m0, m1 = pb[0] * _sgn(s0), pb[1] * _sgn(s1)
    else:
        m0 = pb[0] * max(-1.0, min(1.0, s0 / phi[0]))
        m1 = pb[1] * max(-1.0, min(1.0, s1 / phi[1]))
    Qs = _mv(H_r, C[C_N] * sig0 + m0, C[C_N + 1] * sig1 + m1)
    # eq. 18
    kd0, kd1 = 0.0, 0.0
    mode = C[C_ABSORB]
    if mode != ABSORB_OFF:
        Hi = inv2(H_r[0], H_r[1], H_r[2], H_r[3])
        Hs = _mv(Hi, s0, s1)
        r0, r1 = dx_r[0] - v_d[0], dx_r[1] - v_d[1]
        w0, w1 = Hs[0] + r0, Hs[1] + r1
        Gx = _mv(C[C_G:C_G + 4], r0, r1)
        Ha_d, Cv_d = _mv(H_r, a_d[0], a_d[1]), _mv(C_r, v_d[0], v_d[1])
        b0 = uh0 - Qs[0] - F[0] - g_r[0] - (Ha_d[0] + Cv_d[0]) + Gx[0]
        b1 = uh1 - Qs[1] - F[1] - g_r[1] - (Ha_d[1] + Cv_d[1]) + Gx[1]
        phi = r0 * b0 + r1 * b1
        w2 = w0 * w0 + w1 * w1
        den = w2 + C[C_EPS] if mode == ABSORB_SQUARED else math.sqrt(w2) + C[C_EPS]
        if den != 0.0:
            kd0, kd1 = w0 * phi / den, w1 * phi / den
    return (uh0 - Qs[0] - kd0, uh1 - Qs[1] - kd1), (s0, s1)


# -- estimator (eqs. 24-34) ------------------------------------------------------------------
@jit
def estimator_rates(C, t: float, x_e, ddx_e, F, K_hat, D_k):
    """(K̂̇_e (N/(m·s)), Ḋ_k (1/s), e (N), Δ_k, active): the right-hand side of eqs. 24–34.

    e = H_e ẍ_e + K̂_e x_e − F_s (eqs. 24–25), K̂̇_e = −γ Yᵀ e (eq. 26, γ divided by
    μ + ‖x_e‖² when normalised), Δ_k from eq. 34 (for a diagonal K̂_e its diagonal solution
    δ_ii = −e_i/(k̂_ii x_ei) on each axis with |x_ei| ≥ min_deflection), Δ̇_k from eq. 30,
    ḋ = sign(δ) δ̇ (eq. 32), projected so that d_k stays ≥ 0.
    """
    a = _mv(C[C_HE:C_HE + 4], ddx_e[0], ddx_e[1])
    kx = _mv(K_hat, x_e[0], x_e[1])
    e = (a[0] + kx[0] - F[0], a[1] + kx[1] - F[1])
    dK = (0.0, 0.0, 0.0, 0.0)
    dD = [0.0, 0.0, 0.0, 0.0]
    Delta = [0.0, 0.0, 0.0, 0.0]
    if C[C_E_EN] == 0 or t < C[C_E_START]:
        return dK, (0.0, 0.0, 0.0, 0.0), e, (0.0, 0.0, 0.0, 0.0), False
    x1, x2 = x_e[0], x_e[1]
    g = C[C_E_GAMMA]
    if C[C_E_NORM] != 0:
        g = g / (C[C_E_MU] + x1 * x1 + x2 * x2)
    # eq. 26: ṗ = −γ Yᵀ e
    if C[C_E_STRUCT] == DIAGONAL:
        dK = (-g * x1 * e[0], 0.0, 0.0, -g * x2 * e[1])
    else:
        dk12 = -g * (x2 * e[0] + x1 * e[1])
        dK = (-g * x1 * e[0], dk12, dk12, -g * x2 * e[1])
    if C[C_E_BOUND] != 0:
        xmin = C[C_E_XMIN]
        if C[C_E_STRUCT] == DIAGONAL:
            for i in range(2):
                j = 3 * i
                xi = x_e[i]
                if abs(xi) < xmin or K_hat[j] == 0.0:
                    continue
                dl = -e[i] / (K_hat[j] * xi)                 # eq. 34, diagonal solution
                ddl = -(1.0 + dl) * dK[j] / K_hat[j]          # eq. 30
                dD[j] = math.copysign(1.0, dl) * ddl          # eq. 32
                Delta[j] = dl
        else:
            n2 = x1 * x1 + x2 * x2
            if n2 >= xmin * xmin:
                Ki = inv2(K_hat[0], K_hat[1], K_hat[2], K_hat[3])
                # eq. 34: Δ = −(e x_eᵀ / ‖x_e‖²) K̂⁻¹
                Pm = mm2((e[0] * x1 / n2, e[0] * x2 / n2, e[1] * x1 / n2, e[1] * x2 / n2), Ki)
                for j in range(4):
                    Delta[j] = -Pm[j]
                # eq. 30: Δ̇ = −(I + Δ) K̂̇ K̂⁻¹
                M = mm2((1.0 + Delta[0], Delta[1], Delta[2], 1.0 + Delta[3]), mm2(dK, Ki))
                for j in range(4):
                    if Delta[j] != 0.0:
                        dD[j] = -math.copysign(1.0, Delta[j]) * M[j]   # eq. 32
        for j in range(4):
            if D_k[j] <= 0.0 and dD[j] < 0.0:
                dD[j] = 0.0
    return (dK, (dD[0], dD[1], dD[2], dD[3]), e, (Delta[0], Delta[1], Delta[2], Delta[3]),
            True)


@jit
def estimator_update(C, S, t: float, x_e, ddx_e, F) -> None:
    """One sample of the estimator: an Euler step of :func:`estimator_rates` over T, with
    d_k kept ≥ 0; K̂_e, D_k, Δ_k and e in S."""
    K = S[S_KHAT:S_KHAT + 4]
    D = S[S_DK:S_DK + 4]
    dK, dD, e, Delta, active = estimator_rates(C, t, x_e, ddx_e, F, (K[0], K[1], K[2], K[3]),
                                               (D[0], D[1], D[2], D[3]))
    S[S_ERR], S[S_ERR + 1] = e[0], e[1]
    if not active or S[S_EST_HOLD] != 0.0:  # held: the task's release (kernel/task.py)
        return
    T = C[PERIOD]
    for j in range(4):
        if dD[j] != 0.0:
            S[S_DK + j] = max(0.0, D[j] + T * dD[j])
        if Delta[j] != 0.0:
            S[S_DELTA + j] = Delta[j]
        S[S_KHAT + j] = K[j] + T * dK[j]


@jit
def damping_update(C, S, t: float, x_e, dx_e, y) -> None:
    """Ĉ_e's diagonal (estimator.damping, beyond the paper): per axis a recursive least-squares
    fit of the filtered environment equation y_i = F_i − H_e,ii ẍ_i = k x_i + c ẋ_i (N), from
    θ(0) = (k̂_ii(0), ĉ_ii(0)) with P(0) = k̂_ii(0)² diag(1, t_c²) (layout.CLS_PRIOR_TIME),
    the force noise as its variance, held while |x_ei| < min_deflection; only ĉ = max(0, c)
    is used (K̂_e stays the paper's gradient of eq. 26)."""
    if C[C_E_EN] == 0 or t < C[C_E_START] or S[S_EST_HOLD] != 0.0:
        return
    for i in range(2):
        j = S_CLS + CLS_SIZE * i + CLS_THETA
        pj = S_CLS + CLS_SIZE * i + CLS_P
        R = C[C_OBS_R + i] * C[KS + 3 * i] * C[KS + 3 * i]  # the force's variance, N²
        p0, p1, p2 = S[pj], S[pj + 1], S[pj + 2]
        x, v = x_e[i], dx_e[i]
        if abs(x) < C[C_E_XMIN]:  # held, as eq. 34's bound update, near x_e = 0
            continue
        g0, g1 = p0 * x + p1 * v, p1 * x + p2 * v          # P φ
        den = R + x * g0 + v * g1
        r = y[i] - (S[j] * x + S[j + 1] * v)
        S[j] += g0 * r / den
        S[j + 1] += g1 * r / den
        S[pj], S[pj + 1], S[pj + 2] = p0 - g0 * g0 / den, p1 - g0 * g1 / den, p2 - g1 * g1 / den
        S[S_CHAT + i] = max(0.0, S[j + 1])


@jit
def inertia_update(C, S, t: float, x_e, dx_e, ddx_e, F) -> None:
    """Ĉ_e's and Ĥ_e's diagonals (estimator.inertia, beyond the paper): per axis a recursive
    least squares of eq. 1's environment row on the filtered signals, F_i = m ẍ_i + k x_i +
    c ẋ_i (N), from θ(0) = (k̂_ii(0), ĉ_ii(0), H_e,ii) with P(0) = diag(k̂_ii(0)²,
    (k̂_ii(0) t_c)², H_e,ii²) (layout.CLS_PRIOR_TIME), the force noise as its variance, held
    while |x_ei| < min_deflection; ẍ_i is a regressor only where it stands above the sensor
    noise's share of it (layout.C_E_AMIN: that share is correlated with the filtered force
    and would bias m̂ over a long rest), elsewhere m's inertial force is taken as known
    and only (k, c) learn; ĉ = max(0, c) and m̂ = m within
    estimator.inertia_range × H_e,ii are used (K̂_e stays the paper's gradient of eq. 26)."""
    if C[C_E_EN] == 0 or t < C[C_E_START]:
        return
    for i in range(2):
        j = S_HLS + HLS_SIZE * i + HLS_THETA
        pj = S_HLS + HLS_SIZE * i + HLS_P
        R = C[C_OBS_R + i] * C[KS + 3 * i] * C[KS + 3 * i]  # the force's variance, N²
        x, v, a = x_e[i], dx_e[i], ddx_e[i]
        if abs(x) < C[C_E_XMIN]:
            continue
        y = F[i]
        if abs(a) < C[C_E_AMIN]:  # within the noise: m's inertial force taken as known
            y -= S[j + 2] * a
            a = 0.0
        pkk, pkc, pkm = S[pj], S[pj + 1], S[pj + 2]
        pcc, pcm, pmm = S[pj + 3], S[pj + 4], S[pj + 5]
        g0 = pkk * x + pkc * v + pkm * a                   # P φ, φ = (x, ẋ, ẍ)
        g1 = pkc * x + pcc * v + pcm * a
        g2 = pkm * x + pcm * v + pmm * a
        den = R + x * g0 + v * g1 + a * g2
        r = y - (S[j] * x + S[j + 1] * v + S[j + 2] * a)
        S[j] += g0 * r / den
        S[j + 1] += g1 * r / den
        S[j + 2] += g2 * r / den
        S[pj], S[pj + 1], S[pj + 2] = (pkk - g0 * g0 / den, pkc - g0 * g1 / den,
                                       pkm - g0 * g2 / den)
        S[pj + 3], S[pj + 4], S[pj + 5] = (pcc - g1 * g1 / den, pcm - g1 * g2 / den,
                                           pmm - g2 * g2 / den)
        S[S_CHAT + i] = max(0.0, S[j + 1])
        m = C[C_HE + 3 * i]
        S[S_HHAT + i] = min(C[C_E_HHI] * m, max(C[C_E_HLO] * m, S[j + 2]))


# -- baselines (core/baselines.py) ---------------------------------------------------------
@jit
def _pi_clamp(C, i: int, v: float) -> float:
    ki = C[C_KI + i]
    if ki == 0.0:
        return 0.0
    lim = C[C_ILIM] / ki
    return max(-lim, min(lim, v))


@jit
def pi_law(C, S, g_r, dx_r, F, Fd) -> tuple[float, float]:
    """Explicit PI force control: u = F_d + K_p e + K_i ∫e − K_v ẋ_r + g_r (N)."""
    T = C[PERIOD]
    e0, e1 = Fd[0] - F[0], Fd[1] - F[1]
    S[S_INT] = _pi_clamp(C, 0, S[S_INT] + T * e0)
    S[S_INT + 1] = _pi_clamp(C, 1, S[S_INT + 1] + T * e1)
    return (Fd[0] + C[C_KP] * e0 + C[C_KI] * S[S_INT] - C[C_KV] * dx_r[0] + g_r[0],
            Fd[1] + C[C_KP + 1] * e1 + C[C_KI + 1] * S[S_INT + 1] - C[C_KV + 1] * dx_r[1]
            + g_r[1])


@jit
def admittance_law(C, S, H_r, C_r, g_r, x_r, dx_r, F, Fd) -> tuple[float, float]:
    """M ẍ_c + D ẋ_c + K x_c = F_d − F_s (semi-implicit Euler), tracked by a Cartesian PD with
    inverse dynamics: u = H_r(ẍ_c + K_pd(x_c − x_r) + K_dd(ẋ_c − ẋ_r)) + C_r ẋ_r + g_r + F_s."""
    T = C[PERIOD]
    acc = [0.0, 0.0]
    for i in range(2):
        a = (Fd[i] - F[i] - C[C_AD + i] * S[S_VC + i] - C[C_AK + i] * S[S_XC + i]) / C[C_AM + i]
        S[S_VC + i] += T * a
        S[S_XC + i] += T * S[S_VC + i]
        acc[i] = (a + C[C_KPD + i] * (S[S_XC + i] - x_r[i])
                  + C[C_KDD + i] * (S[S_VC + i] - dx_r[i]))
    Ha = _mv(H_r, acc[0], acc[1])
    Cx = _mv(C_r, dx_r[0], dx_r[1])
    return (Ha[0] + Cx[0] + g_r[0] + F[0], Ha[1] + Cx[1] + g_r[1] + F[1])


# -- safety stage (core/safety.py) ---------------------------------------------------------
@jit
def limit_effort(C, S, tau1: float, tau2: float) -> tuple[float, float]:
    """Per-joint saturation (N·m), then rate limit (N·m per ms), applied last."""
    out = [tau1, tau2]
    step_scale = C[PERIOD] / 1e-3
    for i in range(2):
        m = C[C_MAXE + i]
        v = max(-m, min(m, out[i]))
        step = C[C_MAXR + i] * step_scale
        last = S[S_LAST_TAU + i]
        out[i] = max(last - step, min(last + step, v))
        S[S_LAST_TAU + i] = out[i]
    return (out[0], out[1])


@jit
def input_ok(C, q1: float, q2: float, dq1: float, dq2: float, F1: float, F2: float) -> bool:
    """The input guard: every value finite, |q| ≤ 1000 rad, |q̇| and |F| within the safety
    bounds (beyond them a sample is physically impossible and is dropped)."""
    for v in (q1, q2):
        if not (math.isfinite(v) and abs(v) <= 1e3):
            return False
    for v in (dq1, dq2):
        if not (math.isfinite(v) and abs(v) <= C[C_SMAXDQ]):
            return False
    for v in (F1, F2):
        if not (math.isfinite(v) and abs(v) <= C[C_SMAXF]):
            return False
    return True


# -- the real-sensor front end (kernel/observer.py, docs/real_sensor.md) ------------------
@jit
def reference_motion(C, S, Fd, dFd, ddFd, K_hat, Ki, m0: float, m1: float):
    """The motion the reference implies (docs/real_sensor.md, steps 11–12): the reference
    model's (ẋ_d, ẍ_d, x⃛_d) (observer.reference_model; m/s, m/s², m/s³) and the robot's
    (ẋ_d + K_s⁻¹ Ḟ_d, ẍ_d + K_s⁻¹ F̈_d) that eq. 18 absorbs relative to
    (observer.reference_absorption); zeros where off."""
    z = (0.0, 0.0)
    vd, ad, jd = z, z, z
    if C[C_REF_EN] != 0:
        vd, ad, jd = reference_model(C, S, Fd, dFd, ddFd, K_hat, Ki, m0, m1)
    rv, ra = z, z
    if C[C_REF_ABS] != 0:
        Ksi = C[KSI:KSI + 4]
        kv, ka = _mv(Ksi, dFd[0], dFd[1]), _mv(Ksi, ddFd[0], ddFd[1])
        rv, ra = (vd[0] + kv[0], vd[1] + kv[1]), (ad[0] + ka[0], ad[1] + ka[1])
    return vd, ad, jd, rv, ra


@jit
def injected_reference(C, S, F, dF, fe, ve, K_hat, m0: float, m1: float, Fd, dFd, ddFd,
                       vd, ad, jd):
    """Damping of the environment mode injected through the reference (step 6):
    F_d* = F_d − B (ẋ_e − ẋ_d) with Ḟ_d*, F̈_d* from the contact model (ẍ_e = (F − f_e)/H_e,
    x⃛_e its rate) and the reference model's (ẋ_d, ẍ_d, x⃛_d) (zero: F_d − B ẋ_e);
    with estimator.damping the environment's own Ĉ counts towards B."""
    B = C[C_OBS_B]
    if not B > 0.0:
        return Fd, dFd, ddFd
    c0, c1 = damping_model(C, S, 0), damping_model(C, S, 1)
    B0, B1 = max(0.0, B - c0), max(0.0, B - c1)
    ve0, ve1 = ve
    ae0, ae1 = (F[0] - fe[0]) / m0, (F[1] - fe[1]) / m1
    je0 = (dF[0] - (K_hat[0] * ve0 + K_hat[1] * ve1) - c0 * ae0) / m0
    je1 = (dF[1] - (K_hat[2] * ve0 + K_hat[3] * ve1) - c1 * ae1) / m1
    return ((Fd[0] - B0 * (ve0 - vd[0]), Fd[1] - B1 * (ve1 - vd[1])),
            (dFd[0] - B0 * (ae0 - ad[0]), dFd[1] - B1 * (ae1 - ad[1])),
            (ddFd[0] - B0 * (je0 - jd[0]), ddFd[1] - B1 * (je1 - jd[1])))


@jit
def tool_inertia(C, S) -> tuple[float, float]:
    """The diagonal tool inertia the front end works with, kg: controller.H_e's, or the
    estimate Ĥ_e of estimator.inertia (as it stood after the last sample)."""
    if C[C_E_INERTIA] != 0:
        return S[S_HHAT], S[S_HHAT + 1]
    return C[C_HE], C[C_HE + 3]


@jit
def observed_sliding(C, S, t, H_r, C_r, g_r, x_r, dx_r, Fm0, Fm1, Fd, dFd, ddFd):
    """The sliding law (eqs. 4-18) fed by the contact observer and the delay predictor:
    (u, s, F_s, Ḟ_s, x_e, ẋ_e, F_d as tracked). The reference comes at the time the effort
    acts (the sample's time + observer.delay_periods periods)."""
    T = C[PERIOD]
    m0, m1 = tool_inertia(C, S)
    Ksi = C[KSI:KSI + 4]
    y0 = x_r[0] - (Ksi[0] * Fm0 + Ksi[1] * Fm1)       # eq. 6's deflection
    y1 = x_r[1] - (Ksi[2] * Fm0 + Ksi[3] * Fm1)
    K = S[S_KHAT:S_KHAT + 4]
    if S[S_OBS_HAS] == 0.0:
        observer_start(C, S, y0, y1, K[0], K[3], m0, m1)
        S[S_OBS_HAS] = 1.0
    else:
        b0, b1 = S_OBS + OBS_Z, S_OBS + OBS_SIZE + OBS_Z
        pxr0, pxr1, pvr0, pvr1 = S[S_PREV], S[S_PREV + 1], S[S_PREV + 2], S[S_PREV + 3]
        cross0, cross1 = K[1] * S[b1 + 1], K[2] * S[b0 + 1]   # k̂_12 ẋ_e2, k̂_21 ẋ_e1
        xm0 = 0.5 * (pxr0 + x_r[0]) + T * (pvr0 - dx_r[0]) / 12.0  # mean x_r over the period
        xm1 = 0.5 * (pxr1 + x_r[1]) + T * (pvr1 - dx_r[1]) / 12.0
        observer_step(C, S, 0, xm0, y0, K[0], cross0, m0, x_r[0] - pxr0)
        observer_step(C, S, 1, xm1, y1, K[3], cross1, m1, x_r[1] - pxr1)
    S[S_PREV], S[S_PREV + 1], S[S_PREV + 2], S[S_PREV + 3] = x_r[0], x_r[1], dx_r[0], dx_r[1]
    b0, b1 = S_OBS + OBS_Z, S_OBS + OBS_SIZE + OBS_Z
    xe0, ve0, fe0 = S[b0], S[b0 + 1], S[b0 + 2]
    xe1, ve1, fe1 = S[b1], S[b1 + 1], S[b1 + 2]
    # estimator (eqs. 24-34) on filtered regressors, or on the observer's signals
    if C[C_SVF_W] > 0.0:
        vp0, vp1 = S[S_SVF_X + 1], S[S_SVF_X + 3]
        xf, axf, Ff, vf = svf_filtered(C, S, y0, y1, Fm0, Fm1)
        if C[C_E_INERTIA] != 0:  # e = Ĥ ẍ + K̂ x + Ĉ ẋ − F: Ĉ ẋ and (Ĥ − H_e) ẍ taken out
            # the least squares takes the filter's mean ẍ over the period, (ẋ_k − ẋ_(k−1))/T:
            # its ẍ at the sample's end reads the held input's step, −ω²ẋT/2, as damping
            am = ((vf[0] - vp0) / T, (vf[1] - vp1) / T)
            inertia_update(C, S, t, xf, vf, am, Ff)
            Ff = (Ff[0] - S[S_CHAT] * vf[0] - (S[S_HHAT] - C[C_HE]) * axf[0],
                  Ff[1] - S[S_CHAT + 1] * vf[1] - (S[S_HHAT + 1] - C[C_HE + 3]) * axf[1])
        elif C[C_E_DAMP] != 0:  # e = H_e ẍ + K̂ x + Ĉ ẋ − F: the damping force taken out
            damping_update(C, S, t, xf, vf, (Ff[0] - m0 * axf[0], Ff[1] - m1 * axf[1]))
            Ff = (Ff[0] - S[S_CHAT] * vf[0], Ff[1] - S[S_CHAT + 1] * vf[1])
        estimator_update(C, S, t, xf, axf, Ff)
    else:
        Fo0 = C[KS] * (x_r[0] - xe0) + C[KS + 1] * (x_r[1] - xe1)
        Fo1 = C[KS + 2] * (x_r[0] - xe0) + C[KS + 3] * (x_r[1] - xe1)
        estimator_update(C, S, t, (xe0, xe1), ((Fo0 - fe0) / m0, (Fo1 - fe1) / m1),
                         (Fo0, Fo1))
    if C[C_PROJ] != 0:
        project_stiffness(C, S, S_KHAT)
    Kh = (S[S_KHAT], S[S_KHAT + 1], S[S_KHAT + 2], S[S_KHAT + 3])
    Dk = (S[S_DK], S[S_DK + 1], S[S_DK + 2], S[S_DK + 3])
    # prediction over the loop delay
    st = (x_r[0], x_r[1], dx_r[0], dx_r[1], xe0, xe1, ve0, ve1, fe0, fe1)
    n = int(C[C_OBS_N])
    if n > 0:
        st = predict(C, S, st, n, H_r, C_r, g_r, Kh, m0, m1)
    xr0, xr1, vr0, vr1, xe0, xe1, ve0, ve1, fe0, fe1 = st
    d0, d1, dv0, dv1 = xr0 - xe0, xr1 - xe1, vr0 - ve0, vr1 - ve1
    F = (C[KS] * d0 + C[KS + 1] * d1, C[KS + 2] * d0 + C[KS + 3] * d1)
    dF = (C[KS] * dv0 + C[KS + 1] * dv1, C[KS + 2] * dv0 + C[KS + 3] * dv1)
    Ki = inv2(Kh[0], Kh[1], Kh[2], Kh[3])
    vd, ad, jd, rv, ra = reference_motion(C, S, Fd, dFd, ddFd, Kh, Ki, m0, m1)
    Fd, dFd, ddFd = injected_reference(C, S, F, dF, (fe0, fe1), (ve0, ve1), Kh, m0, m1,
                                       Fd, dFd, ddFd, vd, ad, jd)
    # eq. 5's environment term from the observer: K̂_e x_l = f_e − Ĉ_e ẋ_e
    Ce = C[C_CEHAT:C_CEHAT + 4]
    g0 = fe0 - (Ce[0] * ve0 + Ce[1] * ve1)
    g1 = fe1 - (Ce[2] * ve0 + Ce[3] * ve1)
    xl = (Ki[0] * g0 + Ki[1] * g1, Ki[2] * g0 + Ki[3] * g1)
    phi = (C[C_PHI], C[C_PHI + 1])
    Hei = model_hei(C) if C[C_E_INERTIA] == 0 else (1.0 / m0, 0.0, 0.0, 1.0 / m1)
    if C[C_PHI_RATE] > 0.0:
        cx = _mv(Ce, ve0, ve1)
        kx = _mv(Kh, xl[0], xl[1])
        pb = uncertainty_bound(C, cx, kx, Dk, Hei)
        phi = (max(phi[0], C[KS] * pb[0] / C[C_PHI_RATE]),
               max(phi[1], C[KS + 3] * pb[1] / C[C_PHI_RATE]))
    u, s = relative_sliding_law(C, H_r, C_r, g_r, (vr0, vr1), F, dF, xl, (ve0, ve1), Fd, dFd,
                                ddFd, Kh, Dk, phi, Hei, rv, ra)
    push_u(S, u[0], u[1])
    return u, s, F, dF, xl, (ve0, ve1), Fd


@jit
def lead_periods(C) -> int:
    """Periods ahead of its sample that the law's reference is taken (the predicted delay)."""
    if C[C_TYPE] == SLIDING and C[C_OBS_EN] != 0:
        return int(C[C_OBS_N])
    return 0


# -- one period ------------------------------------------------------------------------------
@jit
def force_law(C, S, t: float, H_r, C_r, g_r, x_r, dx_r, F1: float, F2: float, Fd, dFd,
              ddFd):
    """The selected law at one sample: derivatives, estimator, law. (u (N), s (N/s), F_s,
    Ḟ_s, x_e, ẋ_e, F_d as tracked)."""
    T = C[PERIOD]
    F = (F1, F2)
    kind = int(C[C_TYPE])
    dF = differentiate(S, S_DIFF_F, F1, F2, t, T, C[C_ALPHA])
    x_e, dx_e = environment_state(C[KSI:KSI + 4], x_r[0], x_r[1], dx_r[0], dx_r[1], F1, F2,
                                  dF[0], dF[1])
    s = (0.0, 0.0)
    if kind == SLIDING and C[C_OBS_EN] != 0:
        u, s, F, dF, x_e, dx_e, Fd = observed_sliding(C, S, t, H_r, C_r, g_r, x_r, dx_r,
                                                      F1, F2, Fd, dFd, ddFd)
    elif kind == SLIDING:
        ddx_e = differentiate(S, S_DIFF_V, dx_e[0], dx_e[1], t, T, C[C_ALPHA])
        estimator_update(C, S, t, x_e, ddx_e, F)
        K = S[S_KHAT:S_KHAT + 4]
        D = S[S_DK:S_DK + 4]
        u, s = sliding_law(C, H_r, C_r, g_r, dx_r, F, dF, x_e, dx_e, Fd, dFd, ddFd,
                           (K[0], K[1], K[2], K[3]), (D[0], D[1], D[2], D[3]),
                           (C[C_PHI], C[C_PHI + 1]), model_hei(C))
    elif kind == PI:
        u = pi_law(C, S, g_r, dx_r, F, Fd)
    else:
        u = admittance_law(C, S, H_r, C_r, g_r, x_r, dx_r, F, Fd)
    return u, s, F, dF, x_e, dx_e, Fd


@jit
def controller_step(C, S, t: float, q1: float, q2: float, dq1: float, dq2: float,
                    F1: float, F2: float, Fd, dFd, ddFd) -> None:
    """One sample taken at model time t (s): the task's phase (kernel/task.py, with
    approach.enabled), the selected law (derivatives, estimator), the safety stage. Outputs
    (τ, u, s, F_d, Ḟ_s, x_e, ẋ_e) land in S[S_TAU:]."""
    H_r, C_r, g_r, J, _ = cartesian(C, q1, q2, dq1, dq2)
    x_r = displacement(C, q1, q2)
    dx_r = (J[0] * dq1 + J[1] * dq2, J[2] * dq1 + J[3] * dq2)
    ran = True  # the force law ran
    if C[C_AP_EN] == 0.0:
        u, s, F, dF, x_e, dx_e, Fd = force_law(C, S, t, H_r, C_r, g_r, x_r, dx_r, F1, F2,
                                               Fd, dFd, ddFd)
    else:
        law, u = supervise(C, S, t, H_r, C_r, g_r, x_r, dx_r, F1, F2, Fd)
        if law:  # from the surface it located, the reference handed over
            xs = (x_r[0] - S[S_CONTACT_X], x_r[1] - S[S_CONTACT_X + 1])
            Fh, dFh, ddFh = handed_over(C, S, t, Fd, dFd, ddFd)
            u, s, F, dF, x_e, dx_e, Fd = force_law(C, S, t, H_r, C_r, g_r, xs, dx_r, F1, F2,
                                                   Fh, dFh, ddFh)
            u = faded(C, S, t, u)
        else:  # the servo moves the arm: the force's difference and the commands go on
            ran = False
            s = (0.0, 0.0)
            dF = differentiate(S, S_DIFF_F, F1, F2, t, C[PERIOD], C[C_ALPHA])
            tool = environment_state(C[KSI:KSI + 4], x_r[0], x_r[1], dx_r[0], dx_r[1], F1,
                                     F2, dF[0], dF[1])
            x_e = (tool[0][0] - C[C_AP_TOLD], tool[0][1] - C[C_AP_TOLD + 1])
            dx_e = tool[1]
            push_u(S, u[0], u[1])
    tau1, tau2 = J[0] * u[0] + J[2] * u[1], J[1] * u[0] + J[3] * u[1]
    dob = C[C_TYPE] == SLIDING and C[C_OBS_EN] != 0 and C[C_DOB_W] > 0.0
    if dob and ran:  # the joints' disturbance (kernel/disturbance.py) taken out
        dh = joint_disturbance(C, S, t, q1, q2, dq1, dq2, J, F1, F2)
        tau1, tau2 = tau1 - dh[0], tau2 - dh[1]
    tau = limit_effort(C, S, tau1, tau2)
    if dob:
        record_effort(S, tau[0], tau[1])
    S[S_TAU], S[S_TAU + 1] = tau
    S[S_U], S[S_U + 1] = u
    S[S_S], S[S_S + 1] = s
    S[S_FD], S[S_FD + 1] = Fd
    S[S_DF], S[S_DF + 1] = dF
    S[S_XE], S[S_XE + 1] = x_e
    S[S_DXE], S[S_DXE + 1] = dx_e
