"""The task around the force law, compiled: an approach from free space, the contact, a
release (issue 25; docs/contact.md). Without ``approach.enabled`` the law runs from the
first sample, as the paper's examples start (in contact, at zero force).

Phases (layout.PHASES), per sample:

- **approach**: a guarded move along n = reference.value/|reference.value| at
  ``approach.speed`` (reached by a smoothstep over ACCEL_TIME), by a Cartesian motion servo
  with the arm's model (eq. 3): u = H_r (ẍ_t + K_p (x_t − x_r) + K_v (ẋ_t − ẋ_r)) + C_r ẋ_r
  + g_r + F_s. Contact is the measured force along n above ``approach.threshold`` for
  ``approach.debounce`` samples in a row. The surface is located from the samples of the
  touch (the force above ``approach.touch_level``): a least-squares line F = k x + b of the
  force against the tool's position x_r − K_s⁻¹ F per axis, x_s = −b/k, so that the law's
  x_e (eq. 6), its estimator and its observer start from the surface they touched, not from
  an assumed one. Past the told surface by ``approach.search`` without contact: **missed**
  (hold where it is).
- **contact**: the force law of the scenario (sliding, PI or admittance) with x_r measured
  from the located surface; its reference crosses over from the force at contact to the
  task's over ``approach.handover_time`` (kernel/reference.crossed), and its effort from the
  servo's over ``approach.fade_time``. The observer and the estimator's filters restart at
  every contact (K̂_e is kept: the same surface). The measured force falling below half the
  threshold for ``debounce`` samples while the task asks for more than the threshold is a
  lost contact: counted, and the approach begins again from where the tool is.
- **retract**: once the task's desired force along n has come back below the threshold (a
  press and release), or a release is asked for (the controller's ~/release service), the
  servo backs the tool off by ``approach.retract`` along −n in ``approach.retract_time`` (a
  smoothstep: the tool's acceleration, which the sensor sees as a pull, stays small) and
  holds there.
Every phase change crosses the effort over ``approach.fade_time`` from the last one.
"""

from __future__ import annotations

import math

from .jit import jit
from .layout import (
    C_AP_DEBOUNCE,
    C_AP_FADE,
    C_AP_HANDOVER,
    C_AP_KP,
    C_AP_KV,
    C_AP_RETRACT,
    C_AP_RTIME,
    C_AP_SEARCH,
    C_AP_SPEED,
    C_AP_THRESH,
    C_AP_TOLD,
    C_AP_TOUCH,
    C_KEHAT0,
    C_RVAL,
    KSI,
    PH_APPROACH,
    PH_CONTACT,
    PH_MISSED,
    PH_RETRACT,
    S_CONTACT_F,
    S_CONTACT_T,
    S_CONTACT_X,
    S_LOSSES,
    S_OBS_HAS,
    S_PH_COUNT,
    S_PH_T0,
    S_PH_U,
    S_PH_X0,
    S_PHASE,
    S_PRESSED,
    S_RELEASE,
    S_SVF_HAS,
    S_TOUCH,
    S_TOUCH_HEAD,
    S_U,
    TOUCH_ROWS,
)
from .reference import crossed, smoothstep

ACCEL_TIME = 0.1  # s: the approach speed is reached by a smoothstep over this time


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
def approach_target(C, S, t: float, n) -> tuple:
    """(x_t, ẋ_t, ẍ_t) of the guarded move: from the phase's start, along n at the speed,
    reached by a smoothstep over ACCEL_TIME."""
    tau, v = t - S[S_PH_T0], C[C_AP_SPEED]
    r = tau / ACCEL_TIME
    if r < 1.0:
        s, ds, _ = smoothstep(r, ACCEL_TIME)
        p = ACCEL_TIME * r * r * r * r * (2.5 - 3.0 * r + r * r)  # ∫ of the smoothstep
    else:
        s, ds, p = 1.0, 0.0, 0.5 * ACCEL_TIME + tau - ACCEL_TIME
    x0, x1 = S[S_PH_X0], S[S_PH_X0 + 1]
    return ((x0 + v * p * n[0], x1 + v * p * n[1]), (v * s * n[0], v * s * n[1]),
            (v * ds * n[0], v * ds * n[1]))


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
def locate_surface(C, S, xt0: float, xt1: float, F0: float, F1: float
                   ) -> tuple[float, float]:
    """Where the surface is per axis (m): the least-squares line F = k x + b through the
    kept samples with F above the touch level, x_s = −b/k; with fewer than 4 such samples
    (a stiff surface or a fast approach) x − F/k̂_e(0) of the newest."""
    out = [xt0 - F0 / C[C_KEHAT0], xt1 - F1 / C[C_KEHAT0 + 3]]
    for i in range(2):
        n, sx, sf, sxx, sxf = 0, 0.0, 0.0, 0.0, 0.0
        for r in range(TOUCH_ROWS):
            j = S_TOUCH + 4 * r
            x, f = S[j + i], S[j + 2 + i]
            if f > C[C_AP_TOUCH]:
                n += 1
                sx, sf, sxx, sxf = sx + x, sf + f, sxx + x * x, sxf + x * f
        den = n * sxx - sx * sx
        if n >= 4 and den > 0.0:
            k = (n * sxf - sx * sf) / den
            if k > 0.0:
                out[i] = -((sf - k * sx) / n) / k
    return (out[0], out[1])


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
            xs = locate_surface(C, S, xt0, xt1, F1, F2)
            S[S_CONTACT_T] = t
            S[S_CONTACT_X], S[S_CONTACT_X + 1] = xs
            S[S_CONTACT_F], S[S_CONTACT_F + 1] = F1, F2
            S[S_OBS_HAS] = S[S_SVF_HAS] = 0.0   # the observer and filters restart here
            _enter(S, PH_CONTACT, t, x_r)
        elif xt[0] * n[0] + xt[1] * n[1] > told + C[C_AP_SEARCH]:
            _enter(S, PH_MISSED, t, x_r)
        else:
            return False, faded(C, S, t, servo(C, H_r, C_r, g_r, x_r, dx_r, F, xt, vt, at))
    if S[S_PHASE] == PH_CONTACT:
        asked = Fd[0] * n[0] + Fd[1] * n[1]
        if asked > thr and t - S[S_CONTACT_T] > C[C_AP_HANDOVER]:
            S[S_PRESSED] = 1.0
            S[S_PH_COUNT] = S[S_PH_COUNT] + 1.0 if Fn < 0.5 * thr else 0.0
            if S[S_PH_COUNT] >= C[C_AP_DEBOUNCE]:  # lost: approach again from here
                S[S_LOSSES] += 1.0
                S[S_TOUCH:S_TOUCH + 4 * TOUCH_ROWS] = 0.0
                _enter(S, PH_APPROACH, t, x_r)
                xt, vt, at = approach_target(C, S, t, n)
                return False, faded(C, S, t, servo(C, H_r, C_r, g_r, x_r, dx_r, F, xt, vt,
                                                   at))
        if S[S_RELEASE] != 0.0 or (S[S_PRESSED] != 0.0 and asked < thr):
            _enter(S, PH_RETRACT, t, x_r)
        else:
            return True, (0.0, 0.0)
    if S[S_PHASE] == PH_RETRACT:
        xt, vt, at = retract_target(C, S, t, n)
    else:  # missed: hold where it gave up
        xt, vt, at = (S[S_PH_X0], S[S_PH_X0 + 1]), (0.0, 0.0), (0.0, 0.0)
    return False, faded(C, S, t, servo(C, H_r, C_r, g_r, x_r, dx_r, F, xt, vt, at))


@jit
def handed_over(C, S, t: float, Fd, dFd, ddFd):
    """The law's reference in contact: from the force at contact (at rest) to the task's
    over the hand-over time."""
    T = C[C_AP_HANDOVER]
    tau = t - S[S_CONTACT_T]
    if T <= 0.0 or tau >= T:
        return Fd, dFd, ddFd
    s, ds, dds = smoothstep(max(tau, 0.0) / T, T)
    x = crossed(S[S_CONTACT_F], 0.0, 0.0, Fd[0], dFd[0], ddFd[0], s, ds, dds)
    y = crossed(S[S_CONTACT_F + 1], 0.0, 0.0, Fd[1], dFd[1], ddFd[1], s, ds, dds)
    return (x[0], y[0]), (x[1], y[1]), (x[2], y[2])
