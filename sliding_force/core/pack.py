"""Packing a scenario's parameters into the kernel's arrays (kernel/layout.py declares the
slots): one packer per block, and every path (headless loop, nodes, sweeps, the readable
classes) packs through these.

- ``pack_plant(sc)`` → P; ``pack_controller(sc)`` → C; ``controller_state(C)`` → S at start;
- the blocks, for the classes that own a part: ``pack_shared`` (arm, K_s, T), ``pack_sensor``,
  ``pack_environment``, ``pack_limits``, ``pack_faults``, ``pack_law`` (sliding with its
  estimator and observer, pi, admittance), ``pack_safety``, ``pack_reference``.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Any

import numpy as np

from .kernel.layout import (
    A_A,
    A_B,
    A_C,
    ABSORPTIONS,
    BOUNDS,
    C_ABSORB,
    C_AD,
    C_AHEI,
    C_AK,
    C_ALPHA,
    C_AM,
    C_AP_ACCEL,
    C_AP_ARMFIT,
    C_AP_CSPEED,
    C_AP_DEBOUNCE,
    C_AP_EN,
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
    C_BOUND,
    C_CEHAT,
    C_DC,
    C_DELTA,
    C_DK0,
    C_DOB_DEAD,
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
    C_KEHAT0,
    C_KI,
    C_KMAX,
    C_KMIN,
    C_KP,
    C_KPD,
    C_KV,
    C_LAM,
    C_MAXE,
    C_MAXR,
    C_N,
    C_OBS_B,
    C_OBS_EN,
    C_OBS_INFLATE,
    C_OBS_N,
    C_OBS_R,
    C_OBS_RAMP,
    C_OBS_SF,
    C_OBS_SV,
    C_PHI,
    C_PHI_RATE,
    C_PROJ,
    C_RAMP,
    C_REF_ABS,
    C_REF_B,
    C_REF_EN,
    C_REF_KT,
    C_RFREQ,
    C_RFREQ1,
    C_RHOLD,
    C_RINIT,
    C_RKIND,
    C_RRAMP,
    C_RREL,
    C_RSTART,
    C_RSWEEP,
    C_RVAL,
    C_RWP_F,
    C_RWP_M,
    C_RWP_N,
    C_RWP_T,
    C_SIZE,
    C_SMAXDQ,
    C_SMAXF,
    C_SVF_AD,
    C_SVF_BD,
    C_SVF_W,
    C_SWITCH,
    C_TYPE,
    CLS_P,
    CLS_PRIOR_TIME,
    CLS_SIZE,
    CLS_THETA,
    CONTACTS,
    CONTROLLER_TYPES,
    FIFO_COLS,
    GX,
    GY,
    HLS_P,
    HLS_SIZE,
    HLS_THETA,
    KS,
    KSI,
    L1,
    L2,
    LC1,
    LC2,
    LINEAR,
    M1,
    M2,
    MAX_WAYPOINTS,
    P_ADELAY,
    P_BIAS,
    P_CE,
    P_COUL,
    P_DL_K0,
    P_DL_K1,
    P_DL_N,
    P_DROP_K0,
    P_DROP_K1,
    P_FRICTION,
    P_HE,
    P_HEI,
    P_KE,
    P_LAG,
    P_LIM_DQ,
    P_LIM_F,
    P_LIM_X,
    P_NAN_COUNT,
    P_NAN_K0,
    P_NAN_SPACING,
    P_NB_K0,
    P_NB_K1,
    P_NB_SEED,
    P_NB_STD,
    P_NOISE,
    P_NSUB,
    P_QUANTUM,
    P_SDELAY,
    P_SEED,
    P_SIZE,
    P_SLOPE,
    P_SMODEL,
    P_STEP_FACTOR,
    P_STEP_K,
    P_STIC,
    P_SURFACE,
    P_TMAX,
    P_UNILATERAL,
    P_VISC,
    P_VSMOOTH,
    P_VSTRIBECK,
    PERIOD,
    PH_APPROACH,
    PH_FORCE,
    Q0,
    REFERENCE_KINDS,
    S_CHAT,
    S_CLS,
    S_DK,
    S_HHAT,
    S_HLS,
    S_KHAT,
    S_PHASE,
    S_SIZE,
    SATURATING,
    SHARED,
    SLIDING,
    STRUCTURES,
    SWITCHINGS,
    UNILATERAL,
    X0,
    X_CONTACT,
    X_Q,
    X_SIZE,
)
from .kernel.observer import expm_taylor
from .params import (
    AdmittanceParams,
    ApproachParams,
    ArmParams,
    DriveParams,
    EstimatorParams,
    FaultParams,
    PIParams,
    ReferenceProfile,
    SafetyParams,
    SensorParams,
    SlidingParams,
    sensor_stiffness,
)

if TYPE_CHECKING:
    from .environment import Environment
    from .scenario import Limits, Scenario

Mat = tuple[float, float, float, float]


def _put(a: np.ndarray, i: int, values: tuple[float, ...] | float) -> None:
    if isinstance(values, tuple | list):
        a[i:i + len(values)] = values
    else:
        a[i] = values


def _inv(m: tuple[float, ...]) -> Mat:
    det = m[0] * m[3] - m[1] * m[2]
    if det == 0.0:
        raise ValueError(f"matrix {tuple(m)} is singular")
    return (m[3] / det, -m[1] / det, -m[2] / det, m[0] / det)


# -- time ------------------------------------------------------------------------------------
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


# -- the shared block ----------------------------------------------------------------------------
def pack_shared(a: np.ndarray, arm: ArmParams, k_s: Mat, period: float) -> None:
    """The block both arrays start with: arm constants (kg·m², m, m/s²), K_s, K_s⁻¹, T (s)."""
    l1, l2 = arm.lengths
    m1, m2 = arm.masses
    if arm.mass_model == "point":
        lc1, lc2, i1, i2 = l1, l2, 0.0, 0.0
    else:
        lc1, lc2 = 0.5 * l1, 0.5 * l2
        i1, i2 = m1 * l1 * l1 / 12.0, m2 * l2 * l2 / 12.0
    a[L1], a[L2] = l1, l2
    # Constant parts of H*(q): H11 = a + 2 b cos q2, H12 = c + b cos q2, H22 = c.
    a[A_A] = m1 * lc1 * lc1 + i1 + m2 * (l1 * l1 + lc2 * lc2) + i2
    a[A_B] = m2 * l1 * lc2
    a[A_C] = m2 * lc2 * lc2 + i2
    a[M1], a[M2], a[LC1], a[LC2] = m1, m2, lc1, lc2
    mp = arm.payload
    if mp:  # a point mass at link 2's tip: in H*, and in link 2's mass and centre (for g)
        a[A_A] += mp * (l1 * l1 + l2 * l2)
        a[A_B] += mp * l1 * l2
        a[A_C] += mp * l2 * l2
        a[M2], a[LC2] = m2 + mp, (m2 * lc2 + mp * l2) / (m2 + mp)
    a[GX], a[GY] = arm.gravity
    q0 = arm.q0
    _put(a, X0, (l1 * math.cos(q0[0]) + l2 * math.cos(q0[0] + q0[1]),
                 l1 * math.sin(q0[0]) + l2 * math.sin(q0[0] + q0[1])))
    _put(a, Q0, tuple(q0))
    _put(a, KS, tuple(k_s))
    _put(a, KSI, _inv(k_s))
    a[PERIOD] = period


def pack_arm(arm: ArmParams) -> np.ndarray:
    """Only the shared block's arm part (for the Arm class); K_s = I, T = 1."""
    a = np.zeros(SHARED)
    pack_shared(a, arm, (1.0, 0.0, 0.0, 1.0), 1.0)
    return a


# -- P ---------------------------------------------------------------------------------------------
def pack_sensor(P: np.ndarray, sensor: SensorParams) -> None:
    """The measurement model: noise std (N), quantum (N), seed, transport delay (periods),
    bias (N)."""
    P[P_NOISE], P[P_QUANTUM], P[P_SEED], P[P_SDELAY] = (sensor.noise_std, sensor.quantum,
                                                        sensor.seed, sensor.delay_periods)
    _put(P, P_BIAS, tuple(sensor.bias))


def pack_environment(P: np.ndarray, env: Environment) -> None:
    """H_e (kg), H_e⁻¹, C_e (N·s/m) and the stiffness model (N/m, or section 4.2's f(x))."""
    _put(P, P_HE, tuple(env.inertia))
    _put(P, P_HEI, _inv(env.inertia))
    _put(P, P_CE, tuple(env.damping))
    P[P_UNILATERAL] = CONTACTS.index(env.contact) == UNILATERAL
    _put(P, P_SURFACE, tuple(env.surface))
    st = env.stiffness
    if st.constant:
        P[P_SMODEL] = LINEAR
        _put(P, P_KE, tuple(st.matrix))
    else:
        P[P_SMODEL] = SATURATING
        _put(P, P_SLOPE, (st.slope, st.knee, st.plateau, st.coupling))


def pack_drive(P: np.ndarray, d: DriveParams) -> None:
    """The joints' drives: friction (N·m·s/rad, N·m, rad/s), saturation (N·m), lag (s)."""
    P[P_FRICTION] = d.friction
    _put(P, P_VISC, tuple(d.viscous))
    _put(P, P_COUL, tuple(d.coulomb))
    _put(P, P_STIC, tuple(d.stiction))
    _put(P, P_VSTRIBECK, tuple(d.stribeck_velocity))
    _put(P, P_VSMOOTH, tuple(d.smoothing_velocity))
    _put(P, P_TMAX, tuple(d.max_torque))
    _put(P, P_LAG, (1e-3 * d.lag_ms[0], 1e-3 * d.lag_ms[1]))


def pack_physics(P: np.ndarray, arm: ArmParams, sensor: SensorParams, env: Environment,
                 period: float, drive: DriveParams | None = None) -> None:
    """Arm, drives (default ideal), sensor (stiffness and measurement model) and environment
    slots of P; every fault off."""
    pack_shared(P, arm, sensor_stiffness(sensor), period)
    pack_drive(P, DriveParams() if drive is None else drive)
    pack_environment(P, env)
    pack_sensor(P, sensor)
    P[P_DROP_K0] = P[P_NB_K0] = P[P_DL_K0] = P[P_NAN_K0] = P[P_STEP_K] = -1


def pack_limits(P: np.ndarray, limits: Limits) -> None:
    """The divergence bounds (rad/s, m, N) of a scenario's ``limits`` section."""
    P[P_LIM_DQ], P[P_LIM_X], P[P_LIM_F] = (limits.max_joint_speed, limits.max_displacement,
                                           limits.max_force)


def pack_faults(P: np.ndarray, fp: FaultParams, r: float) -> None:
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


def pack_plant(sc: Scenario, faults: FaultParams | None = None) -> np.ndarray:
    """P for ``sc`` (faults: a FaultParams, default the scenario's)."""
    P = np.zeros(P_SIZE)
    T = sc.period
    pack_physics(P, sc.arm, sc.sensor, sc.environment, T, sc.drive)
    P[P_NSUB] = substeps(T, sc.integration_step)
    P[P_ADELAY] = sc.actuation_delay
    pack_limits(P, sc.limits)
    pack_faults(P, sc.faults if faults is None else faults, sc.control_rate)
    return P


def plant_state(P: np.ndarray, q0: tuple[float, float]) -> np.ndarray:
    """x at start (layout.X_*): at rest at the contact pose q0 (rad), the environment
    undeformed, the drives at zero torque, touching a unilateral surface at or behind the
    tool's start."""
    x = np.zeros(X_SIZE)
    x[X_Q], x[X_Q + 1] = q0
    if P[P_UNILATERAL]:
        for i in range(2):
            x[X_CONTACT + i] = 1.0 if P[P_SURFACE + i] <= 0.0 else 0.0
    return x


def fifo_capacity(P: np.ndarray) -> int:
    """Rows the sensor-output FIFO needs: both delays at once, plus the current sample."""
    return int(P[P_SDELAY] + P[P_DL_N]) + 1


def fifo(P: np.ndarray) -> np.ndarray:
    """An empty sensor-output FIFO for P (rows of kernel/layout's FIFO_* columns)."""
    return np.zeros((fifo_capacity(P), FIFO_COLS))


# -- C ---------------------------------------------------------------------------------------------
def pack_estimator(C: np.ndarray, e: EstimatorParams, T: float) -> None:
    """Eqs. 24–34's settings, the projection, the damping estimate and the state-variable
    filter's exact discretisation at period T (s)."""
    C[C_E_EN], C[C_E_GAMMA], C[C_E_NORM], C[C_E_MU] = e.enabled, e.gamma, e.normalised, e.mu
    C[C_PROJ], C[C_KMIN], C[C_KMAX] = e.projection, e.k_min, e.k_max
    C[C_E_DAMP] = e.damping
    C[C_E_INERTIA] = e.inertia
    C[C_E_HLO], C[C_E_HHI] = e.inertia_range
    w = e.filter_bandwidth
    C[C_SVF_W] = w
    if w > 0.0:
        Ad, Gd = expm_taylor(np.array([[0.0, 1.0], [-w * w, -2.0 * w]]), T)
        C[C_SVF_AD:C_SVF_AD + 4] = Ad.ravel()
        C[C_SVF_BD], C[C_SVF_BD + 1] = Gd[0, 1] * w * w, Gd[1, 1] * w * w
        if e.inertia:  # 3σ of ẍ_f from the deflection's noise (C_OBS_R, packed before)
            C[C_E_AMIN] = 3.0 * math.sqrt(C[C_OBS_R]) * svf_acceleration_gain(C)
    C[C_E_STRUCT] = STRUCTURES.index(e.structure)
    C[C_E_START], C[C_E_BOUND], C[C_E_XMIN] = e.start_time, e.bound_update, e.min_deflection


def svf_acceleration_gain(C: np.ndarray, samples: int = 5000) -> float:
    """‖h‖₂ of the state-variable filter's mean ẍ over a period, (ẋ_k − ẋ_(k−1))/T, for a
    white input sample (estimator.inertia's regressor): its noise is σ_y times this, 1/s²."""
    ad, bd = C[C_SVF_AD:C_SVF_AD + 4], C[C_SVF_BD:C_SVF_BD + 2]
    a = v = 0.0
    total = 0.0
    for k in range(samples):
        y = 1.0 if k == 0 else 0.0
        last = v
        a, v = ad[0] * a + ad[1] * v + bd[0] * y, ad[2] * a + ad[3] * v + bd[1] * y
        total += ((v - last) / C[PERIOD]) ** 2
    return math.sqrt(total)


def pack_sliding(C: np.ndarray, p: SlidingParams, T: float) -> None:
    """The sliding law's, the estimator's and the observer's slots of C at period T (s);
    C's K_s (the shared block) must be packed first."""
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
    C[C_SWITCH] = SWITCHINGS.index(p.switching)
    _put(C, C_PHI, tuple(p.phi))
    C[C_BOUND] = BOUNDS.index(p.bound)
    C[C_ABSORB] = ABSORPTIONS.index(p.absorption)
    C[C_EPS] = p.epsilon
    fc = p.force_rate_cutoff_hz
    C[C_ALPHA] = 1.0 if fc == 0.0 else 1.0 - math.exp(-2.0 * math.pi * fc * T)
    C[C_PHI_RATE] = p.phi_rate
    o = p.observer
    C[C_OBS_EN], C[C_OBS_SF], C[C_OBS_SV] = o.enabled, o.force_drift, o.accel_noise
    C[C_OBS_N], C[C_OBS_B] = o.delay_periods, o.damping
    C[C_REF_EN], C[C_REF_B], C[C_REF_ABS] = (o.reference_model, o.reference_damping,
                                              o.reference_absorption)
    C[C_OBS_RAMP], C[C_OBS_INFLATE] = o.input_ramp, o.model_change_variance
    C[C_REF_KT] = o.reference_stiffness_time
    C[C_DOB_W], C[C_DOB_DEAD] = o.disturbance_bandwidth, o.disturbance_deadband
    for i in range(2):
        ks = C[KS + 3 * i]
        C[C_OBS_R + i] = (o.force_noise ** 2 + 1e-8) / (ks * ks)
    pack_estimator(C, p.estimator, T)


def pack_pi(C: np.ndarray, p: PIParams) -> None:
    _put(C, C_KP, tuple(p.K_p))
    _put(C, C_KI, tuple(p.K_i))
    _put(C, C_KV, tuple(p.K_v))
    C[C_ILIM] = p.integral_limit


def pack_admittance(C: np.ndarray, p: AdmittanceParams) -> None:
    _put(C, C_AM, tuple(p.mass))
    _put(C, C_AD, tuple(p.damping))
    _put(C, C_AK, tuple(p.stiffness))
    _put(C, C_KPD, tuple(p.K_pd))
    _put(C, C_KDD, tuple(p.K_dd))


def pack_law(C: np.ndarray, kind: str, p: Any) -> None:
    """The slots of law ``kind`` (CONTROLLER_TYPES) from its parameters ``p``; the
    baselines use the raw backward difference of the force (C_ALPHA = 1)."""
    if kind == "sliding":
        pack_sliding(C, p, C[PERIOD])
        return
    if kind == "pi":
        pack_pi(C, p)
    else:
        pack_admittance(C, p)
    C[C_ALPHA] = 1.0


def pack_approach(C: np.ndarray, a: ApproachParams) -> None:
    """The task around the law (kernel/task.py): approach, contact detection, release."""
    C[C_AP_EN], C[C_AP_SPEED] = a.enabled, a.speed
    _put(C, C_AP_TOLD, tuple(a.surface))
    C[C_AP_SEARCH], C[C_AP_THRESH], C[C_AP_TOUCH] = a.search, a.threshold, a.touch_level
    C[C_AP_DEBOUNCE], C[C_AP_HANDOVER], C[C_AP_FADE] = a.debounce, a.handover_time, a.fade_time
    C[C_AP_KP], C[C_AP_KV] = a.kp, a.kv
    C[C_AP_RETRACT], C[C_AP_RTIME] = a.retract, a.retract_time
    C[C_AP_MOVING], C[C_AP_RATE] = a.start_moving, a.handover_rate
    C[C_AP_SEED], C[C_AP_REFINE] = a.seed_stiffness, a.refine_time
    C[C_AP_RELEASE], C[C_AP_HOLD] = a.release_level, a.hold_estimate
    C[C_AP_ACCEL], C[C_AP_CSPEED], C[C_AP_SLOW] = a.accel_time, a.contact_speed, a.slow_distance
    C[C_AP_ARMFIT], C[C_AP_EST_AFTER] = a.touch_on_arm, a.estimate_after


def pack_safety(C: np.ndarray, sf: SafetyParams) -> None:
    """Effort saturation (N·m) and rate limit (N·m/ms); the input guard's bounds."""
    _put(C, C_MAXE, tuple(sf.max_effort))
    _put(C, C_MAXR, tuple(sf.max_effort_rate))
    C[C_SMAXF], C[C_SMAXDQ] = sf.max_force, sf.max_joint_speed


def pack_reference(C: np.ndarray, r: ReferenceProfile) -> None:
    """The profile's slots; for piecewise, the knot slopes of its interpolation."""
    C[C_RKIND] = REFERENCE_KINDS.index(r.kind)
    _put(C, C_RVAL, tuple(r.value))
    _put(C, C_RINIT, tuple(r.initial))
    C[C_RSTART], C[C_RRAMP], C[C_RFREQ] = r.start, r.ramp_time, r.frequency_hz
    _put(C, C_RAMP, tuple(r.amplitude))
    C[C_RFREQ1], C[C_RSWEEP] = r.frequency_end_hz, r.sweep_time
    C[C_RHOLD], C[C_RREL] = r.hold_time, r.release_time
    wp = r.waypoints
    C[C_RWP_N] = len(wp)
    C[C_RWP_T:C_RWP_T + MAX_WAYPOINTS] = 0.0
    C[C_RWP_F:C_RWP_F + 2 * MAX_WAYPOINTS] = 0.0
    C[C_RWP_M:C_RWP_M + 2 * MAX_WAYPOINTS] = 0.0
    times = [w[0] for w in wp]
    C[C_RWP_T:C_RWP_T + len(wp)] = times
    for axis in range(2):
        f = [w[1 + axis] for w in wp]
        C[C_RWP_F + MAX_WAYPOINTS * axis:C_RWP_F + MAX_WAYPOINTS * axis + len(wp)] = f
        C[C_RWP_M + MAX_WAYPOINTS * axis:C_RWP_M + MAX_WAYPOINTS * axis + len(wp)] = (
            knot_slopes(times, f))


def knot_slopes(t: list[float], f: list[float]) -> list[float]:
    """Slopes (N/s) at the waypoints for kernel/reference.py's quintic Hermite: 0 at both
    ends and where the data turn or flatten, else the weighted harmonic mean of the two
    secants (Fritsch–Butland, as PCHIP) held within twice the smaller one, the region where
    a quintic Hermite with zero knot curvature stays monotone (so no overshoot)."""
    n = len(t)
    m = [0.0] * n
    d = [(f[i + 1] - f[i]) / (t[i + 1] - t[i]) for i in range(n - 1)]
    for i in range(1, n - 1):
        a, b = d[i - 1], d[i]
        if a * b <= 0.0:
            continue
        h0, h1 = t[i] - t[i - 1], t[i + 1] - t[i]
        w0, w1 = 2.0 * h1 + h0, h1 + 2.0 * h0
        mi = (w0 + w1) / (w0 / a + w1 / b)
        cap = 2.0 * min(abs(a), abs(b))
        m[i] = max(-cap, min(cap, mi))
    return m


def pack_controller(sc: Scenario, law: Any = None, safety: SafetyParams | None = None,
                    reference: ReferenceProfile | None = None) -> np.ndarray:
    """C for ``sc``; ``law`` (the selected type's params), ``safety`` and ``reference``
    replace the scenario's (live changes). The other laws' slots hold the scenario's."""
    C = np.zeros(C_SIZE)
    T = sc.period
    pack_shared(C, sc.model_arm, sensor_stiffness(sc.model_sensor), T)  # what it believes
    kind = sc.controller_type
    C[C_TYPE] = CONTROLLER_TYPES.index(kind)
    if kind != "sliding":
        pack_sliding(C, sc.controller, T)
    if kind != "pi":
        pack_pi(C, sc.pi)
    if kind != "admittance":
        pack_admittance(C, sc.admittance)
    pack_law(C, kind, sc.law_params if law is None else law)
    pack_safety(C, sc.safety if safety is None else safety)
    pack_reference(C, sc.reference if reference is None else reference)
    pack_approach(C, sc.approach)
    return C


def controller_state(C: np.ndarray) -> np.ndarray:
    """S at start: for the sliding law K̂_e(0), D_k(0), Ĉ_e(0)'s and H_e's diagonals and the
    least squares' priors from C; everything else zero."""
    S = np.zeros(S_SIZE)
    S[S_PHASE] = PH_APPROACH if C[C_AP_EN] else PH_FORCE
    if C[C_TYPE] == SLIDING:
        S[S_KHAT:S_KHAT + 4] = C[C_KEHAT0:C_KEHAT0 + 4]
        S[S_DK:S_DK + 4] = C[C_DK0:C_DK0 + 4]
        S[S_CHAT], S[S_CHAT + 1] = C[C_CEHAT], C[C_CEHAT + 3]
        for i in range(2):  # θ(0) = (k̂_ii(0), ĉ_ii(0)), P(0) = k̂_ii(0)² diag(1, t_c²)
            j, k0 = S_CLS + CLS_SIZE * i, abs(C[C_KEHAT0 + 3 * i])
            S[j + CLS_THETA], S[j + CLS_THETA + 1] = C[C_KEHAT0 + 3 * i], C[C_CEHAT + 3 * i]
            S[j + CLS_P], S[j + CLS_P + 1], S[j + CLS_P + 2] = (k0 * k0, 0.0,
                                                                 (k0 * CLS_PRIOR_TIME) ** 2)
            # (k, c, m) of estimator.inertia: the same prior, and H_e,ii ± H_e,ii for m
            m0, h = C[C_HE + 3 * i], S_HLS + HLS_SIZE * i
            S[S_HHAT + i] = m0
            S[h + HLS_THETA:h + HLS_THETA + 3] = (C[C_KEHAT0 + 3 * i], C[C_CEHAT + 3 * i], m0)
            S[h + HLS_P:h + HLS_P + 6] = (k0 * k0, 0.0, 0.0, (k0 * CLS_PRIOR_TIME) ** 2, 0.0,
                                          m0 * m0)
    return S
