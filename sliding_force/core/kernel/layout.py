"""Index constants of the kernel's parameter and state arrays, and the packing from a Scenario.

Two parameter arrays, built once per scenario (and again on a live parameter change):

- ``P`` (plant side: arm, sensor, environment, sensor model, faults, divergence limits);
- ``C`` (controller side: arm model, sensor stiffness, law, estimator, baselines, safety
  limits, reference profile).

Both start with the same block (arm, K_s, K_s⁻¹, period T), so kinematics take either.
Matrices are row-major 2×2 in 4 consecutive slots; choices are small integers (see the
``*_CODES`` tuples). State arrays: ``S`` (controller), ``FS`` and ``fifo`` (faults), and the
plant state ``x`` (q1, q2, q̇1, q̇2, x_e1, x_e2, ẋ_e1, ẋ_e2).
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from ..scenario import Scenario

# -- shared block ------------------------------------------------------------------------
L1, L2, A_A, A_B, A_C, M1, M2, LC1, LC2, GX, GY = range(11)
X0 = 11        # fk(q0), 2 slots
Q0 = 13        # 2 slots
KS = 15        # K_s, 4
KSI = 19       # K_s⁻¹, 4
PERIOD = 23    # T, s
SHARED = 24

# -- plant ---------------------------------------------------------------------------------
P_HE = 24       # H_e, 4
P_HEI = 28      # H_e⁻¹, 4
P_CE = 32       # C_e, 4
P_SMODEL = 36   # 0 linear, 1 saturating
P_KE = 37       # K_e, 4
P_SLOPE, P_KNEE, P_PLATEAU, P_COUPLING = 41, 42, 43, 44
P_NSUB = 45     # RK4 steps per period
P_NOISE = 46    # sensor noise std, N
P_BIAS = 47     # 2
P_QUANTUM = 49  # N
P_SEED = 50
P_SDELAY = 51   # sensor transport delay, periods
P_LIM_DQ, P_LIM_X, P_LIM_F = 52, 53, 54
# faults as sample indices (-1: off); intervals are [k0, k1)
P_DROP_K0, P_DROP_K1 = 55, 56
P_NB_K0, P_NB_K1, P_NB_STD, P_NB_SEED = 57, 58, 59, 60
P_DL_K0, P_DL_K1, P_DL_N = 61, 62, 63
P_NAN_K0, P_NAN_COUNT, P_NAN_SPACING = 64, 65, 66
P_STEP_K, P_STEP_FACTOR = 67, 68
P_ADELAY = 69   # declared actuation delay, periods
P_SIZE = 70

# -- controller ------------------------------------------------------------------------------
C_TYPE = 24       # TYPE_CODES
C_LAM = 25        # 2
C_N = 27          # 2
C_G = 29          # 4
C_DELTA = 33
C_KEHAT0 = 34     # 4
C_CEHAT = 38      # 4
C_DK0 = 42        # 4
C_DC = 46         # 4
C_HE = 50         # 4
C_HEI = 54        # 4
C_AHEI = 58       # |H_e⁻¹|, 4
C_SWITCH = 62     # SWITCHING_CODES
C_PHI = 63        # 2
C_BOUND = 65      # BOUND_CODES
C_ABSORB = 66     # ABSORPTION_CODES
C_EPS = 67
C_ALPHA = 68      # low-pass coefficient of the derivatives (1: raw backward difference)
C_E_EN, C_E_GAMMA, C_E_NORM, C_E_MU, C_E_STRUCT, C_E_START, C_E_BOUND, C_E_XMIN = range(69, 77)
C_KP, C_KI, C_KV, C_ILIM = 77, 79, 81, 83            # PI: 2, 2, 2, 1
C_AM, C_AD, C_AK, C_KPD, C_KDD = 84, 86, 88, 90, 92  # admittance: 2 each
C_MAXE, C_MAXR = 94, 96                              # effort limits: 2 each (rate: N·m/ms)
C_SMAXF, C_SMAXDQ = 98, 99                           # input guard bounds
C_RKIND, C_RVAL, C_RINIT, C_RSTART, C_RRAMP, C_RAMP, C_RFREQ = 100, 101, 103, 105, 106, 107, 109
# real-sensor front end (kernel/observer.py)
C_OBS_EN = 110    # contact observer on
C_OBS_R = 111     # measurement variance of the deflection per axis, m² (2)
C_OBS_SF = 113    # f_e random-walk density, N²/s
C_OBS_SV = 114    # unmodelled tool acceleration density, m²/s³
C_OBS_N = 115     # loop delay predicted across, periods
C_OBS_B = 116     # injected environment damping, N·s/m
C_PHI_RATE = 117  # boundary layer from the robust term's size (1/s; 0: off)
C_SVF_W = 118     # estimator's state-variable filter bandwidth, rad/s (0: off)
C_SVF_AD = 119    # its ZOH matrices: Ad (4), Bd (2)
C_SVF_BD = 123
C_PROJ, C_KMIN, C_KMAX = 125, 126, 127  # projection of K̂_e's eigenvalues, N/m
C_E_DAMP = 128    # estimate a diagonal Ĉ_e beside K̂_e (observer's model and injection too)
C_SIZE = 129

TYPE_CODES = ("sliding", "pi", "admittance")
SWITCHING_CODES = ("sign", "saturation")
BOUND_CODES = ("elementwise", "paper")
ABSORPTION_CODES = ("squared", "paper", "off")
STRUCTURE_CODES = ("diagonal", "symmetric")
REFERENCE_CODES = ("constant", "step", "ramp", "sine")
STIFFNESS_CODES = ("linear", "saturating")

# -- controller state S ------------------------------------------------------------------------
S_F_LAST, S_F_T, S_F_HAS, S_F_RATE = 0, 2, 3, 4     # Ḟ_s differentiator: last(2), t, has, rate(2)
S_V_LAST, S_V_T, S_V_HAS, S_V_RATE = 6, 8, 9, 10    # ẍ_e differentiator
S_KHAT, S_DK, S_DELTA, S_ERR = 12, 16, 20, 24       # K̂_e(4), D_k(4), Δ_k(4), e(2)
S_INT, S_XC, S_VC, S_LAST_TAU = 26, 28, 30, 32      # PI ∫e, admittance x_c, ẋ_c, limiter
# outputs of the last step
S_TAU, S_U, S_S, S_FD, S_DF, S_XE, S_DXE = 34, 36, 38, 40, 42, 44, 46
S_DROPPED = 48  # samples refused by the input guard (headless loop)
S_OBS, S_OBS_AXIS = 49, 34  # contact observer: per axis z (3), P (9), k, Ad (9), Bd (3), Qd (9)
S_OBS_HAS = 117             # observer started
S_PREV = 118                # x_r, ẋ_r of the previous sample (4)
S_SVF_X, S_SVF_F, S_SVF_HAS = 122, 126, 130   # the estimator's filters (4, 4), started
UH_ROWS = 10
S_UH, S_UH_HEAD = 131, 151  # the last UH_ROWS Cartesian forces commanded (ring), its head
S_CHAT, S_CMODEL = 152, 154  # estimated diagonal Ĉ_e (2), the observer's model ĉ per axis (2)
S_CLS = 156       # its least squares per axis: θ = (k, c) (2), P (3: pkk, pkc, pcc)
CLS_PRIOR_TIME = 0.1  # s: the prior spread of ĉ is k̂(0)·t_c (that of k is k̂(0) itself)
S_SIZE = 166

# -- fault state FS (fifo rows: k, q1, q2, q̇1, q̇2, τ1, τ2, F1, F2) ----------------------------
FS_HEAD, FS_COUNT = 0, 1
FS_SUPPRESSED, FS_DROPPED, FS_NOISY, FS_NAN, FS_DELAYED, FS_DISCARDED = range(2, 8)
FS_SIZE = 8
FIFO_COLS = 9
FAULT_COUNTERS = ("suppressed", "dropped", "noisy", "nan", "delayed", "discarded")


def _put(a: np.ndarray, i: int, values: tuple[float, ...] | float) -> None:
    if isinstance(values, tuple | list):
        a[i:i + len(values)] = values
    else:
        a[i] = values


def _inv(m: tuple[float, ...]) -> tuple[float, float, float, float]:
    det = m[0] * m[3] - m[1] * m[2]
    if det == 0.0:
        raise ValueError(f"matrix {tuple(m)} is singular")
    return (m[3] / det, -m[1] / det, -m[2] / det, m[0] / det)


def pack_shared(a: np.ndarray, arm, k_s: tuple[float, float, float, float], period: float) -> None:
    """The block both arrays start with: arm constants (kg·m², m, m/s²), K_s, K_s⁻¹, T (s)."""
    l1, l2 = arm.lengths
    m1, m2 = arm.masses
    if arm.mass_model == "point":
        lc1, lc2, i1, i2 = l1, l2, 0.0, 0.0
    else:
        lc1, lc2 = 0.5 * l1, 0.5 * l2
        i1, i2 = m1 * l1 * l1 / 12.0, m2 * l2 * l2 / 12.0
    # Constant parts of H*(q): H11 = a + 2 b cos q2, H12 = c + b cos q2, H22 = c.
    _put(a, L1, (l1, l2, m1 * lc1 * lc1 + i1 + m2 * (l1 * l1 + lc2 * lc2) + i2, m2 * l1 * lc2,
                 m2 * lc2 * lc2 + i2, m1, m2, lc1, lc2, arm.gravity[0], arm.gravity[1]))
    q0 = arm.q0
    _put(a, X0, (l1 * math.cos(q0[0]) + l2 * math.cos(q0[0] + q0[1]),
                 l1 * math.sin(q0[0]) + l2 * math.sin(q0[0] + q0[1])))
    _put(a, Q0, tuple(q0))
    _put(a, KS, tuple(k_s))
    _put(a, KSI, _inv(k_s))
    a[PERIOD] = period


def pack_arm(arm) -> np.ndarray:
    """Only the shared block's arm part (for the Arm class); K_s = I, T = 1."""
    a = np.zeros(SHARED)
    pack_shared(a, arm, (1.0, 0.0, 0.0, 1.0), 1.0)
    return a


def substeps(duration: float, step: float) -> int:
    """Equal RK4 steps no longer than ``step`` s over ``duration`` s."""
    return max(1, math.ceil(duration / min(step, duration) - 1e-9))


def first_sample(t: float, rate: float) -> int:
    """Index of the first sample k with k / rate ≥ t (up to 1e-6 period of rounding)."""
    return math.ceil(t * rate - 1e-6)


def _window(start: float, duration: float, rate: float) -> tuple[int, int]:
    if start < 0.0:
        return -1, -1
    return first_sample(start, rate), first_sample(start + duration, rate)


def pack_physics(P: np.ndarray, arm, sensor, env, period: float) -> None:
    """Arm, sensor (stiffness and measurement model) and environment slots of P."""
    from ..sensor import sensor_stiffness

    pack_shared(P, arm, sensor_stiffness(sensor), period)
    _put(P, P_HE, tuple(env.inertia))
    _put(P, P_HEI, _inv(env.inertia))
    _put(P, P_CE, tuple(env.damping))
    st = env.stiffness
    if st.constant:
        P[P_SMODEL] = 0
        _put(P, P_KE, tuple(st.matrix))
    else:
        P[P_SMODEL] = 1
        _put(P, P_SLOPE, (st.slope, st.knee, st.plateau, st.coupling))
    P[P_NOISE], P[P_QUANTUM], P[P_SEED], P[P_SDELAY] = (sensor.noise_std, sensor.quantum,
                                                        sensor.seed, sensor.delay_periods)
    _put(P, P_BIAS, tuple(sensor.bias))
    P[P_DROP_K0] = P[P_NB_K0] = P[P_DL_K0] = P[P_NAN_K0] = P[P_STEP_K] = -1


def pack_limits(P: np.ndarray, limits) -> None:
    """The divergence bounds (rad/s, m, N) of a scenario's ``limits`` section."""
    P[P_LIM_DQ], P[P_LIM_X], P[P_LIM_F] = (limits.max_joint_speed, limits.max_displacement,
                                           limits.max_force)


def pack_faults(P: np.ndarray, fp, r: float) -> None:
    """The fault slots of P from a FaultParams, as sample indices at rate ``r`` (Hz)."""
    P[P_DROP_K0], P[P_DROP_K1] = _window(fp.dropout_start, fp.dropout_duration, r)
    P[P_NB_K0], P[P_NB_K1] = _window(fp.noise_start, fp.noise_duration, r)
    P[P_NB_STD], P[P_NB_SEED] = fp.noise_std, fp.noise_seed
    P[P_DL_K0], P[P_DL_K1] = _window(fp.delay_start, fp.delay_duration, r)
    P[P_DL_N] = fp.delay_periods
    P[P_NAN_K0] = -1 if fp.nan_time < 0.0 else first_sample(fp.nan_time, r)
    P[P_NAN_COUNT], P[P_NAN_SPACING] = fp.nan_count, fp.nan_spacing
    P[P_STEP_K] = (-1 if fp.stiffness_step_time < 0.0
                   else first_sample(fp.stiffness_step_time, r))
    P[P_STEP_FACTOR] = fp.stiffness_step_factor


def pack_plant(sc: Scenario, faults=None) -> np.ndarray:
    """P for ``sc`` (faults: a FaultParams, default the scenario's)."""
    fp = sc.faults if faults is None else faults
    P = np.zeros(P_SIZE)
    T = sc.period
    pack_physics(P, sc.arm, sc.sensor, sc.environment, T)
    P[P_NSUB] = substeps(T, sc.integration_step)
    P[P_ADELAY] = sc.actuation_delay
    pack_limits(P, sc.limits)
    pack_faults(P, fp, sc.control_rate)
    return P


def pack_controller(sc: Scenario, law=None, safety=None, reference=None) -> np.ndarray:
    """C for ``sc``; ``law`` (the selected type's params), ``safety`` and ``reference``
    replace the scenario's (live changes)."""
    from ..sensor import sensor_stiffness

    C = np.zeros(C_SIZE)
    T = sc.period
    pack_shared(C, sc.arm, sensor_stiffness(sc.sensor), T)
    kind = sc.controller_type
    C[C_TYPE] = TYPE_CODES.index(kind)
    p = sc.controller if kind != "sliding" or law is None else law
    pack_sliding(C, p, T)
    if kind != "sliding":
        C[C_ALPHA] = 1.0  # the baselines use the raw backward difference
    pi = law if kind == "pi" and law is not None else sc.pi
    _put(C, C_KP, tuple(pi.K_p))
    _put(C, C_KI, tuple(pi.K_i))
    _put(C, C_KV, tuple(pi.K_v))
    C[C_ILIM] = pi.integral_limit
    ad = law if kind == "admittance" and law is not None else sc.admittance
    _put(C, C_AM, tuple(ad.mass))
    _put(C, C_AD, tuple(ad.damping))
    _put(C, C_AK, tuple(ad.stiffness))
    _put(C, C_KPD, tuple(ad.K_pd))
    _put(C, C_KDD, tuple(ad.K_dd))
    pack_safety(C, sc.safety if safety is None else safety)
    pack_reference(C, sc.reference if reference is None else reference)
    return C


def pack_sliding(C: np.ndarray, p, T: float) -> None:
    """The sliding law's and estimator's slots of C from SlidingParams ``p``."""
    _put(C, C_LAM, tuple(p.lam))
    _put(C, C_N, tuple(p.N))
    _put(C, C_G, tuple(p.G))
    C[C_DELTA] = p.delta
    _put(C, C_KEHAT0, tuple(p.K_e_hat))
    _put(C, C_CEHAT, tuple(p.C_e_hat))
    _put(C, C_DK0, tuple(p.D_k))
    _put(C, C_DC, tuple(p.D_c))
    _put(C, C_HE, tuple(p.H_e))
    hei = _inv(p.H_e)
    _put(C, C_HEI, hei)
    _put(C, C_AHEI, tuple(abs(v) for v in hei))
    C[C_SWITCH] = SWITCHING_CODES.index(p.switching)
    _put(C, C_PHI, tuple(p.phi))
    C[C_BOUND] = BOUND_CODES.index(p.bound)
    C[C_ABSORB] = ABSORPTION_CODES.index(p.absorption)
    C[C_EPS] = p.epsilon
    fc = p.force_rate_cutoff_hz
    C[C_ALPHA] = 1.0 if fc == 0.0 else 1.0 - math.exp(-2.0 * math.pi * fc * T)
    C[C_PHI_RATE] = p.phi_rate
    o = p.observer
    C[C_OBS_EN], C[C_OBS_SF], C[C_OBS_SV] = o.enabled, o.force_drift, o.accel_noise
    C[C_OBS_N], C[C_OBS_B] = o.delay_periods, o.damping
    for i in range(2):
        ks = C[KS + 3 * i]
        C[C_OBS_R + i] = (o.force_noise ** 2 + 1e-8) / (ks * ks)
    e = p.estimator
    C[C_E_EN], C[C_E_GAMMA], C[C_E_NORM], C[C_E_MU] = e.enabled, e.gamma, e.normalised, e.mu
    C[C_PROJ], C[C_KMIN], C[C_KMAX] = e.projection, e.k_min, e.k_max
    C[C_E_DAMP] = e.damping
    w = e.filter_bandwidth
    C[C_SVF_W] = w
    if w > 0.0:
        from .observer import expm_taylor

        Ad, Gd = expm_taylor(np.array([[0.0, 1.0], [-w * w, -2.0 * w]]), T)
        C[C_SVF_AD:C_SVF_AD + 4] = Ad.ravel()
        C[C_SVF_BD], C[C_SVF_BD + 1] = Gd[0, 1] * w * w, Gd[1, 1] * w * w
    C[C_E_STRUCT] = STRUCTURE_CODES.index(e.structure)
    C[C_E_START], C[C_E_BOUND], C[C_E_XMIN] = e.start_time, e.bound_update, e.min_deflection


def pack_safety(C: np.ndarray, sf) -> None:
    _put(C, C_MAXE, tuple(sf.max_effort))
    _put(C, C_MAXR, tuple(sf.max_effort_rate))
    C[C_SMAXF], C[C_SMAXDQ] = sf.max_force, sf.max_joint_speed


def pack_reference(C: np.ndarray, r) -> None:
    C[C_RKIND] = REFERENCE_CODES.index(r.kind)
    _put(C, C_RVAL, tuple(r.value))
    _put(C, C_RINIT, tuple(r.initial))
    C[C_RSTART], C[C_RRAMP], C[C_RFREQ] = r.start, r.ramp_time, r.frequency_hz
    _put(C, C_RAMP, tuple(r.amplitude))


def controller_state(C: np.ndarray) -> np.ndarray:
    """S at start: for the sliding law K̂_e(0) and D_k(0) from C; everything else zero."""
    S = np.zeros(S_SIZE)
    if C[C_TYPE] == 0:
        S[S_KHAT:S_KHAT + 4] = C[C_KEHAT0:C_KEHAT0 + 4]
        S[S_DK:S_DK + 4] = C[C_DK0:C_DK0 + 4]
        S[S_CHAT], S[S_CHAT + 1] = C[C_CEHAT], C[C_CEHAT + 3]
        for i in range(2):  # θ(0) = (k̂_ii(0), ĉ_ii(0)), P(0) = k̂_ii(0)² diag(1, t_c²)
            j, k0 = S_CLS + 5 * i, abs(C[C_KEHAT0 + 3 * i])
            S[j], S[j + 1] = C[C_KEHAT0 + 3 * i], C[C_CEHAT + 3 * i]
            S[j + 2], S[j + 3], S[j + 4] = k0 * k0, 0.0, (k0 * CLS_PRIOR_TIME) ** 2
    return S


def fifo_capacity(P: np.ndarray) -> int:
    """Rows the sensor-output FIFO needs: both delays at once, plus the current sample."""
    return int(P[P_SDELAY] + P[P_DL_N]) + 1
