"""The real-sensor front end of the sliding law, compiled (issue 11, docs/real_sensor.md).

- a contact Kalman filter per axis on the eq.-6 deflection y = x_r − K_s⁻¹ F_m, with state
  z = (x_e, ẋ_e, f_e) (environment deformation m, its rate m/s, its internal force N):

      H_e ẍ_e = k_s (x_r − x_e) − f_e,   ḟ_e = k̂ ẋ_e + ĉ ẍ_e + w_f   (w_f white, S_f N²/s)

  (ĉ = 0 unless estimator.damping) exact-discretised (ZOH of the mean x_r over the period)
  and re-discretised when the estimator's k̂ or ĉ moves by more than 0.1 %;
- a second-order state-variable filter ω²/(s + ω)² that gives the estimator filtered
  regressors (x, ẋ, ẍ) without differencing the noise;
- a predictor that integrates the arm (eq. 3, H_r, C_r, g_r frozen at the sample) and the
  contact model over the loop delay with the Cartesian forces already commanded.

Per-axis scalars assume a diagonal K_s and H_e (sensor frame aligned with the base).
"""

from __future__ import annotations

import math

import numpy as np

from .arm import inv2
from .jit import jit
from .layout import (
    C_E_DAMP,
    C_KMAX,
    C_KMIN,
    C_OBS_INFLATE,
    C_OBS_R,
    C_OBS_RAMP,
    C_OBS_SF,
    C_OBS_SV,
    C_REF_B,
    C_REF_KT,
    C_SVF_AD,
    C_SVF_BD,
    C_SVF_W,
    KS,
    OBS_AD,
    OBS_BD,
    OBS_BR,
    OBS_KMODEL,
    OBS_P,
    OBS_QD,
    OBS_SIZE,
    OBS_WORK,
    OBS_XM,
    OBS_Z,
    PERIOD,
    S_CHAT,
    S_CMODEL,
    S_HMODEL,
    S_OBS,
    S_REF,
    S_REF_HAS,
    S_REF_K,
    S_SVF_F,
    S_SVF_HAS,
    S_SVF_X,
    S_UH,
    S_UH_HEAD,
    UH_ROWS,
)

INFLATE_STEP = 0.01  # the relative change of k̂ that inflates f_e's variance
INFLATE_TIME = 0.05  # s, over which that variance enters


@jit
def taylor_series(A, T: float):
    """(e^{AT}, ∫₀ᵀ e^{As} ds, ∫₀ᵀ e^{A(T−s)} (s/T) ds) of a small square matrix from one
    Taylor series of 20 terms t_i = (AT)ⁱ/i! (accurate for ‖AT‖ ≲ 1): Σ t_i, T Σ t_i/(i+1)
    and T Σ t_i/((i+1)(i+2)), the last the response to an input rising from 0 to 1 over T;
    explicit loops, so the same bits compiled or interpreted."""
    n = A.shape[0]
    Ad = np.eye(n)
    Gd = np.eye(n) * T
    W = np.eye(n) * (T / 2.0)
    term = np.eye(n)
    new = np.zeros((n, n))
    for i in range(1, 20):
        for r in range(n):
            for c in range(n):
                acc = 0.0
                for m in range(n):
                    acc += term[r, m] * A[m, c] * T
                new[r, c] = acc / i
        for r in range(n):
            for c in range(n):
                term[r, c] = new[r, c]
                Ad[r, c] += term[r, c]
                Gd[r, c] += term[r, c] * T / (i + 1)
                W[r, c] += term[r, c] * T / ((i + 1) * (i + 2))
    return Ad, Gd, W


@jit
def expm_taylor(A, T: float):
    """(e^{AT}, ∫₀ᵀ e^{As} ds) of :func:`taylor_series`."""
    Ad, Gd, _ = taylor_series(A, T)
    return Ad, Gd


@jit
def ramp_taylor(A, T: float):
    """∫₀ᵀ e^{A(T−s)} (s/T) ds of :func:`taylor_series`."""
    return taylor_series(A, T)[2]


@jit
def _model(C, S, b: int, ks: float, m: float, k: float, cd: float = 0.0) -> None:
    """Ad, Bd, Qd of axis block b for model stiffness k (N/m) and damping cd (N·s/m); with
    observer.input_ramp also Br, the column of x_r's change over the period."""
    T = C[PERIOD]
    A = np.zeros((3, 3))
    A[0, 1] = 1.0
    A[1, 0], A[1, 2] = -ks / m, -1.0 / m
    A[2, 1] = k
    if cd != 0.0:  # ḟ_e = k ẋ_e + cd ẍ_e, ẍ_e from the contact model
        A[2, 0], A[2, 2] = -cd * ks / m, -cd / m
    Ad, Gd, W = taylor_series(A, T)  # one series for the three
    qc1, qc2 = C[C_OBS_SV], C[C_OBS_SF]
    if C[C_OBS_RAMP] != 0:  # x_r(s) = x̄ + (s/T − 1/2) Δx: Br = (W − Gd/2) B
        for r in range(3):
            S[b + OBS_BR + r] = (W[r, 1] - 0.5 * Gd[r, 1]) * ks / m
            if cd != 0.0:
                S[b + OBS_BR + r] += (W[r, 2] - 0.5 * Gd[r, 2]) * cd * ks / m
    for r in range(3):
        S[b + OBS_BD + r] = Gd[r, 1] * ks / m
        if cd != 0.0:
            S[b + OBS_BD + r] += Gd[r, 2] * cd * ks / m
        for c in range(3):
            S[b + OBS_AD + 3 * r + c] = Ad[r, c]
            S[b + OBS_QD + 3 * r + c] = (Gd[r, 1] * qc1 * Gd[c, 1] + Gd[r, 2] * qc2 * Gd[c, 2]) / T
    S[b + OBS_KMODEL] = k


@jit
def _predict_cov(S, b: int) -> None:
    """P ← Ad P Adᵀ + Qd for axis block b."""
    ad, pc, work = b + OBS_AD, b + OBS_P, b + OBS_WORK
    for r in range(3):
        for c in range(3):
            acc = 0.0
            for m in range(3):
                for n in range(3):
                    acc += S[ad + 3 * r + m] * S[pc + 3 * m + n] * S[ad + 3 * c + n]
            S[work + 3 * r + c] = acc + S[b + OBS_QD + 3 * r + c]
    for j in range(9):
        S[pc + j] = S[work + j]


@jit
def _update_cov(S, b: int, R: float):
    """Kalman gain on the first state and P ← P − L P[0, :]; returns L."""
    pc = b + OBS_P
    den = S[pc] + R
    L = (S[pc] / den, S[pc + 3] / den, S[pc + 6] / den)
    row0 = (S[pc], S[pc + 1], S[pc + 2])
    for r in range(3):
        for c in range(3):
            S[pc + 3 * r + c] -= L[r] * row0[c]
    return L


@jit
def damping_model(C, S, i: int) -> float:
    """ĉ_ii of the contact model (N·s/m): the estimate with estimator.damping, else 0."""
    return S[S_CHAT + i] if C[C_E_DAMP] != 0 else 0.0


@jit
def observer_start(C, S, y0: float, y1: float, k0: float, k1: float, m0: float,
                   m1: float) -> None:
    """z = (y, 0, k̂ y) per axis; P from the steady state of the filter with k = 0."""
    for i in range(2):
        b = S_OBS + OBS_SIZE * i
        ks = C[KS + 3 * i]
        m = m0 if i == 0 else m1
        R = C[C_OBS_R + i]
        _model(C, S, b, ks, m, 0.0)
        for j in range(9):
            S[b + OBS_P + j] = 0.0
        S[b + OBS_P], S[b + OBS_P + 4], S[b + OBS_P + 8] = 1e-6, 1e-6, 1e-6
        last = 0.0
        for _ in range(20000):
            _predict_cov(S, b)
            _update_cov(S, b, R)
            if abs(S[b + OBS_P + 8] - last) <= 1e-14 * abs(last):
                break
            last = S[b + OBS_P + 8]
        y = y0 if i == 0 else y1
        k = k0 if i == 0 else k1
        S[b + OBS_Z], S[b + OBS_Z + 1], S[b + OBS_Z + 2] = y, 0.0, k * y
        S[b + OBS_KMODEL] = math.nan  # re-discretise at the first step
        S[b + OBS_XM] = math.nan      # model_change_variance: no last k̂ yet


@jit
def _inflate(S, b: int, k: float, c: float, T: float) -> None:
    """observer.model_change_variance: once k̂ has moved by more than INFLATE_STEP of itself
    since the last time, and x̂_e by more than INFLATE_STEP of itself meanwhile (f_e was
    being integrated with the old k̂ over a changing deflection), ((k̂ − k̂_last) x̂_e)² is
    what f_e may be off by (ĉ likewise with v̂_e); that variance enters f_e's over
    INFLATE_TIME (a process noise, not a jump of the gain)."""
    kl, cl, xl = S[b + OBS_XM], S[b + OBS_XM + 1], S[b + OBS_XM + 2]
    x, v = S[b + OBS_Z], S[b + OBS_Z + 1]
    if not math.isfinite(kl):
        S[b + OBS_XM], S[b + OBS_XM + 1], S[b + OBS_XM + 2] = k, c, x
        S[b + OBS_XM + 3] = 0.0
        return
    if abs(k - kl) > INFLATE_STEP * abs(kl):
        if abs(x - xl) > INFLATE_STEP * abs(x):
            df = (k - kl) * x
            S[b + OBS_XM + 3] += df * df
        S[b + OBS_XM], S[b + OBS_XM + 2] = k, x
    if abs(c - cl) > INFLATE_STEP * max(abs(cl), 1.0):
        df = (c - cl) * v
        S[b + OBS_XM + 3] += df * df
        S[b + OBS_XM + 1] = c
    q = S[b + OBS_XM + 3] * (1.0 - math.exp(-T / INFLATE_TIME))
    S[b + OBS_P + 8] += q
    S[b + OBS_XM + 3] -= q


@jit
def observer_step(C, S, i: int, xm: float, y: float, k: float, cross: float, m: float,
                  dx: float = 0.0) -> None:
    """One period of axis i: time update with the mean x_r over it (m) (and, with
    observer.input_ramp, its change dx over it, m), the estimator's k̂_ii (N/m), ĉ_ii (N·s/m,
    estimator.damping), the tool inertia m (kg; Ĥ_e,ii with estimator.inertia) and the
    cross-axis drift k̂_ij ẋ_ej (N/s), then the measurement y (m); the matrices are made
    again when k̂, ĉ or m moved by more than 0.1 %."""
    b = S_OBS + OBS_SIZE * i
    ks = C[KS + 3 * i]
    km = S[b + OBS_KMODEL]
    c, cm = damping_model(C, S, i), S[S_CMODEL + i]
    mm = S[S_HMODEL + i]
    if not (abs(k - km) <= 1e-3 * max(abs(km), 1.0)
            and abs(c - cm) <= 1e-3 * max(abs(cm), 1.0)
            and abs(m - mm) <= 1e-3 * m):
        _model(C, S, b, ks, m, k, c)
        S[S_CMODEL + i] = c
        S[S_HMODEL + i] = m
    if C[C_OBS_INFLATE] != 0:
        _inflate(S, b, k, c, C[PERIOD])
    z0, z1, z2 = S[b + OBS_Z], S[b + OBS_Z + 1], S[b + OBS_Z + 2]
    ad, bd = b + OBS_AD, b + OBS_BD
    n0 = S[ad] * z0 + S[ad + 1] * z1 + S[ad + 2] * z2 + S[bd] * xm
    n1 = S[ad + 3] * z0 + S[ad + 4] * z1 + S[ad + 5] * z2 + S[bd + 1] * xm
    n2 = S[ad + 6] * z0 + S[ad + 7] * z1 + S[ad + 8] * z2 + S[bd + 2] * xm
    n2 += C[PERIOD] * cross
    if C[C_OBS_RAMP] != 0:
        br = b + OBS_BR
        n0, n1, n2 = n0 + S[br] * dx, n1 + S[br + 1] * dx, n2 + S[br + 2] * dx
    _predict_cov(S, b)
    L = _update_cov(S, b, C[C_OBS_R + i])
    innov = y - n0
    S[b + OBS_Z], S[b + OBS_Z + 1], S[b + OBS_Z + 2] = (n0 + L[0] * innov, n1 + L[1] * innov,
                                                        n2 + L[2] * innov)


@jit
def svf_step(C, S, j: int, y: float) -> tuple[float, float, float]:
    """ω²/(s + ω)² of one signal (ZOH-exact), its state at S[j:j+2]: (y_f, ẏ_f, ÿ_f)."""
    w = C[C_SVF_W]
    a, v = S[j], S[j + 1]
    a2 = C[C_SVF_AD] * a + C[C_SVF_AD + 1] * v + C[C_SVF_BD] * y
    v2 = C[C_SVF_AD + 2] * a + C[C_SVF_AD + 3] * v + C[C_SVF_BD + 1] * y
    S[j], S[j + 1] = a2, v2
    return a2, v2, w * w * (y - a2) - 2.0 * w * v2


@jit
def svf_filtered(C, S, x0: float, x1: float, F0: float, F1: float):
    """Filtered deflection (m), its second derivative (m/s²), filtered force (N) and the
    deflection's rate (m/s)."""
    if S[S_SVF_HAS] == 0.0:
        for i in range(2):
            S[S_SVF_X + 2 * i], S[S_SVF_X + 2 * i + 1] = (x0, 0.0) if i == 0 else (x1, 0.0)
            S[S_SVF_F + 2 * i], S[S_SVF_F + 2 * i + 1] = (F0, 0.0) if i == 0 else (F1, 0.0)
        S[S_SVF_HAS] = 1.0
    x0f, v0f, a0f = svf_step(C, S, S_SVF_X, x0)
    x1f, v1f, a1f = svf_step(C, S, S_SVF_X + 2, x1)
    f0f = svf_step(C, S, S_SVF_F, F0)[0]
    f1f = svf_step(C, S, S_SVF_F + 2, F1)[0]
    return (x0f, x1f), (a0f, a1f), (f0f, f1f), (v0f, v1f)


@jit
def project_stiffness(C, S, i: int) -> None:
    """Eigenvalues of K̂_e's symmetric part clipped into [k_min, k_max] (N/m)."""
    a, b, c, d = S[i], S[i + 1], S[i + 2], S[i + 3]
    o = 0.5 * (b + c)
    mean, half = 0.5 * (a + d), math.sqrt(0.25 * (a - d) ** 2 + o * o)
    lo, hi = mean - half, mean + half
    klo, khi = C[C_KMIN], C[C_KMAX]
    if klo <= lo and hi <= khi:
        return
    l1, l2 = min(max(lo, klo), khi), min(max(hi, klo), khi)
    if half == 0.0:
        S[i], S[i + 1], S[i + 2], S[i + 3] = l1, 0.0, 0.0, l1
        return
    # eigenvector of hi: (o, hi − a) or (hi − d, o)
    vx, vy = (o, hi - a) if abs(o) + abs(hi - a) > abs(hi - d) + abs(o) else (hi - d, o)
    n = math.hypot(vx, vy)
    vx, vy = vx / n, vy / n
    S[i] = l2 * vx * vx + l1 * vy * vy
    S[i + 1] = S[i + 2] = (l2 - l1) * vx * vy
    S[i + 3] = l2 * vy * vy + l1 * vx * vx


@jit
def push_u(S, u0: float, u1: float) -> None:
    h = int(S[S_UH_HEAD])
    S[S_UH + 2 * h], S[S_UH + 2 * h + 1] = u0, u1
    S[S_UH_HEAD] = (h + 1) % UH_ROWS


@jit
def past_u(S, back: int) -> tuple[float, float]:
    """The Cartesian force commanded ``back`` samples ago (1: the last one)."""
    h = (int(S[S_UH_HEAD]) - back) % UH_ROWS
    return S[S_UH + 2 * h], S[S_UH + 2 * h + 1]


@jit
def _contact_rates(C, s, u0, u1, H_r, C_r, g_r, K, m0, m1, c0=0.0, c1=0.0):
    """d/dt of (x_r, ẋ_r, x_e, ẋ_e, f_e) under the Cartesian force u (eq. 3 with frozen
    H_r, C_r, g_r; the observer's contact model, ĉ = (c0, c1) N·s/m)."""
    xr0, xr1, vr0, vr1, xe0, xe1, ve0, ve1, f0, f1 = s
    d0, d1 = xr0 - xe0, xr1 - xe1
    F0 = C[KS] * d0 + C[KS + 1] * d1
    F1 = C[KS + 2] * d0 + C[KS + 3] * d1
    r0 = u0 - F0 - (C_r[0] * vr0 + C_r[1] * vr1) - g_r[0]
    r1 = u1 - F1 - (C_r[2] * vr0 + C_r[3] * vr1) - g_r[1]
    det = H_r[0] * H_r[3] - H_r[1] * H_r[2]
    ar0 = (H_r[3] * r0 - H_r[1] * r1) / det
    ar1 = (H_r[0] * r1 - H_r[2] * r0) / det
    ae0, ae1 = (F0 - f0) / m0, (F1 - f1) / m1
    return (vr0, vr1, ar0, ar1, ve0, ve1, ae0, ae1,
            K[0] * ve0 + K[1] * ve1 + c0 * ae0, K[2] * ve0 + K[3] * ve1 + c1 * ae1)


@jit
def predict(C, S, s, n: int, H_r, C_r, g_r, K, m0: float, m1: float):
    """The contact state s (10-tuple) n periods ahead, RK4 one step per period with the
    Cartesian forces commanded over them (the last n, oldest first)."""
    h = C[PERIOD]
    c0, c1 = damping_model(C, S, 0), damping_model(C, S, 1)
    for j in range(n):
        u0, u1 = past_u(S, n - j)
        a = _contact_rates(C, s, u0, u1, H_r, C_r, g_r, K, m0, m1, c0, c1)
        s2 = (s[0] + 0.5 * h * a[0], s[1] + 0.5 * h * a[1], s[2] + 0.5 * h * a[2],
              s[3] + 0.5 * h * a[3], s[4] + 0.5 * h * a[4], s[5] + 0.5 * h * a[5],
              s[6] + 0.5 * h * a[6], s[7] + 0.5 * h * a[7], s[8] + 0.5 * h * a[8],
              s[9] + 0.5 * h * a[9])
        b = _contact_rates(C, s2, u0, u1, H_r, C_r, g_r, K, m0, m1, c0, c1)
        s3 = (s[0] + 0.5 * h * b[0], s[1] + 0.5 * h * b[1], s[2] + 0.5 * h * b[2],
              s[3] + 0.5 * h * b[3], s[4] + 0.5 * h * b[4], s[5] + 0.5 * h * b[5],
              s[6] + 0.5 * h * b[6], s[7] + 0.5 * h * b[7], s[8] + 0.5 * h * b[8],
              s[9] + 0.5 * h * b[9])
        c = _contact_rates(C, s3, u0, u1, H_r, C_r, g_r, K, m0, m1, c0, c1)
        s4 = (s[0] + h * c[0], s[1] + h * c[1], s[2] + h * c[2], s[3] + h * c[3],
              s[4] + h * c[4], s[5] + h * c[5], s[6] + h * c[6], s[7] + h * c[7],
              s[8] + h * c[8], s[9] + h * c[9])
        e = _contact_rates(C, s4, u0, u1, H_r, C_r, g_r, K, m0, m1, c0, c1)
        s = (s[0] + h / 6 * (a[0] + 2 * b[0] + 2 * c[0] + e[0]),
             s[1] + h / 6 * (a[1] + 2 * b[1] + 2 * c[1] + e[1]),
             s[2] + h / 6 * (a[2] + 2 * b[2] + 2 * c[2] + e[2]),
             s[3] + h / 6 * (a[3] + 2 * b[3] + 2 * c[3] + e[3]),
             s[4] + h / 6 * (a[4] + 2 * b[4] + 2 * c[4] + e[4]),
             s[5] + h / 6 * (a[5] + 2 * b[5] + 2 * c[5] + e[5]),
             s[6] + h / 6 * (a[6] + 2 * b[6] + 2 * c[6] + e[6]),
             s[7] + h / 6 * (a[7] + 2 * b[7] + 2 * c[7] + e[7]),
             s[8] + h / 6 * (a[8] + 2 * b[8] + 2 * c[8] + e[8]),
             s[9] + h / 6 * (a[9] + 2 * b[9] + 2 * c[9] + e[9]))
    return s


# -- the reference's own environment trajectory (docs/real_sensor.md, step 11) -------------
@jit
def _reference_accel(f, v, F, dF, Ki, c, b, m0: float, m1: float):
    """ẍ_d (m/s²) of H_e ẍ_d = F_d − f_d − Ĉ ẋ_d − b (ẋ_d − K̂⁻¹ Ḟ_d) at f_d = f (N), ẋ_d = v
    (m/s): the environment driven by F_d, its free motion damped by b (N·s/m per axis)
    towards the quasi-static rate K̂⁻¹ Ḟ_d."""
    q0, q1 = Ki[0] * dF[0] + Ki[1] * dF[1], Ki[2] * dF[0] + Ki[3] * dF[1]
    return ((F[0] - f[0] - (c[0] + b[0]) * v[0] + b[0] * q0) / m0,
            (F[1] - f[1] - (c[1] + b[1]) * v[1] + b[1] * q1) / m1)


@jit
def _reference_rates(f, v, F, dF, K, Ki, c, b, m0: float, m1: float):
    """(ḟ_d (N/s), ẍ_d (m/s²)) of the reference model; f_d = K̂ x_d, the elastic force."""
    return ((K[0] * v[0] + K[1] * v[1], K[2] * v[0] + K[3] * v[1]),
            _reference_accel(f, v, F, dF, Ki, c, b, m0, m1))


@jit
def _advance_reference(S, h: float, Fd, dFd, ddFd, K, Ki, c, b, m0: float, m1: float) -> None:
    """The model's (f_d, ẋ_d) over the last period h (s): RK4, F_d expanded back from the
    sample's reference, F_d(t − τ) = F_d − τ Ḟ_d + τ²/2 F̈_d."""
    f, v = (S[S_REF], S[S_REF + 1]), (S[S_REF + 2], S[S_REF + 3])
    k1f, k1v = _reference_rates(f, v, _taylor(Fd, dFd, ddFd, -h), _taylor1(dFd, ddFd, -h),
                                K, Ki, c, b, m0, m1)
    Fm, dFm = _taylor(Fd, dFd, ddFd, -0.5 * h), _taylor1(dFd, ddFd, -0.5 * h)
    f2, v2 = _axpy(f, 0.5 * h, k1f), _axpy(v, 0.5 * h, k1v)
    k2f, k2v = _reference_rates(f2, v2, Fm, dFm, K, Ki, c, b, m0, m1)
    f3, v3 = _axpy(f, 0.5 * h, k2f), _axpy(v, 0.5 * h, k2v)
    k3f, k3v = _reference_rates(f3, v3, Fm, dFm, K, Ki, c, b, m0, m1)
    f4, v4 = _axpy(f, h, k3f), _axpy(v, h, k3v)
    k4f, k4v = _reference_rates(f4, v4, Fd, dFd, K, Ki, c, b, m0, m1)
    for j in range(2):
        S[S_REF + j] = f[j] + h / 6.0 * (k1f[j] + 2.0 * k2f[j] + 2.0 * k3f[j] + k4f[j])
        S[S_REF + 2 + j] = v[j] + h / 6.0 * (k1v[j] + 2.0 * k2v[j] + 2.0 * k3v[j] + k4v[j])


@jit
def _reference_stiffness(C, S, K, Ki):
    """(K̂, K̂⁻¹) the reference model uses: the estimator's, or with
    observer.reference_stiffness_time τ > 0 the estimator's through a first-order lag
    (exact for a K̂_e held over the period), started at the estimator's."""
    lag = C[C_REF_KT]
    if S[S_REF_HAS] == 0.0 or not lag > 0.0:
        for j in range(4):
            S[S_REF_K + j] = K[j]
        return K, Ki
    alpha = 1.0 - math.exp(-C[PERIOD] / lag)
    for j in range(4):
        S[S_REF_K + j] += alpha * (K[j] - S[S_REF_K + j])
    Kf = (S[S_REF_K], S[S_REF_K + 1], S[S_REF_K + 2], S[S_REF_K + 3])
    return Kf, inv2(Kf[0], Kf[1], Kf[2], Kf[3])


@jit
def reference_model(C, S, Fd, dFd, ddFd, K, Ki, m0: float, m1: float):
    """The reference model one period on, or started on the reference at rest relative to it
    (f_d = F_d, ẋ_d = K̂⁻¹ Ḟ_d); returns (ẋ_d, ẍ_d, x⃛_d) at the reference's time, each a
    2-tuple (m/s, m/s², m/s³). Its state is a force, not a deflection, so a constant F_d with
    the model at rest leaves it at rest whatever K̂ and Ĉ do."""
    c = (damping_model(C, S, 0), damping_model(C, S, 1))
    # reference_damping less the environment's own estimated Ĉ (as B in step 6)
    b = (max(0.0, C[C_REF_B] - c[0]), max(0.0, C[C_REF_B] - c[1]))
    K, Ki = _reference_stiffness(C, S, K, Ki)
    if S[S_REF_HAS] == 0.0:
        S[S_REF], S[S_REF + 1] = Fd[0], Fd[1]
        S[S_REF + 2], S[S_REF + 3] = (Ki[0] * dFd[0] + Ki[1] * dFd[1],
                                      Ki[2] * dFd[0] + Ki[3] * dFd[1])
        S[S_REF_HAS] = 1.0
    else:
        _advance_reference(S, C[PERIOD], Fd, dFd, ddFd, K, Ki, c, b, m0, m1)
    f, v = (S[S_REF], S[S_REF + 1]), (S[S_REF + 2], S[S_REF + 3])
    a = _reference_accel(f, v, Fd, dFd, Ki, c, b, m0, m1)
    # x⃛_d: the model's equation differentiated once (K̂, Ĉ held), ḟ_d = K̂ ẋ_d
    df = (K[0] * v[0] + K[1] * v[1], K[2] * v[0] + K[3] * v[1])
    j = _reference_accel(df, a, dFd, ddFd, Ki, c, b, m0, m1)
    return v, a, j


@jit
def _axpy(x, a: float, y) -> tuple[float, float]:
    return (x[0] + a * y[0], x[1] + a * y[1])


@jit
def _taylor(F, dF, ddF, tau: float) -> tuple[float, float]:
    return (F[0] + tau * dF[0] + 0.5 * tau * tau * ddF[0],
            F[1] + tau * dF[1] + 0.5 * tau * tau * ddF[1])


@jit
def _taylor1(dF, ddF, tau: float) -> tuple[float, float]:
    return (dF[0] + tau * ddF[0], dF[1] + tau * ddF[1])
