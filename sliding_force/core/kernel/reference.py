"""Desired force profiles F_d(t) with analytic Ḟ_d and F̈_d (N, N/s, N/s²), compiled.

Before ``start`` every profile holds ``initial``. After it (τ = t − start):
- constant / step: ``value``;
- ramp: a quintic smoothstep from ``initial`` to ``value`` over ``ramp_time`` (F̈_d bounded);
- sine: ``value + amplitude·sin(2π f τ)``;
- chirp: ``value + amplitude·sin φ(τ)``, the frequency swept linearly from ``frequency_hz``
  to ``frequency_end_hz`` over ``sweep_time``, then held: φ̇ = 2π f(τ);
  both start from ``initial`` at rest: over the first ``ramp_time`` the whole signal
  (offset and oscillation) is faded in by the ramp's smoothstep σ, F = i + σ (v − i + a sin φ);
- trapezoid: the ramp up to ``value`` over ``ramp_time``, ``hold_time`` there, the same
  smoothstep back to ``initial`` over ``release_time`` (a press and a release);
- piecewise: through ``waypoints`` (τ_i, F_i), a quintic Hermite per segment with knot slopes
  that keep it monotone between waypoints (no overshoot) and zero curvature at the knots,
  so F_d is C² (core/pack.py computes the slopes); before the first waypoint its value,
  after the last the last one.
The profile's slots are C's ``C_R*``.
"""

from __future__ import annotations

import math

from .jit import jit
from .layout import (
    C_RAMP,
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
    MAX_WAYPOINTS,
    REF_CONSTANT,
    REF_PIECEWISE,
    REF_RAMP,
    REF_SINE,
    REF_STEP,
    REF_TRAPEZOID,
)


@jit
def smoothstep(r: float, T: float) -> tuple[float, float, float]:
    """The quintic 10r³ − 15r⁴ + 6r⁵ of r = τ/T ∈ [0, 1] and its τ-derivatives (1/s, 1/s²)."""
    sm = r * r * r * (10.0 - 15.0 * r + 6.0 * r * r)
    dsm = 30.0 * r * r * (1.0 - r) ** 2 / T
    ddsm = 60.0 * r * (1.0 - r) * (1.0 - 2.0 * r) / (T * T)
    return sm, dsm, ddsm


@jit
def crossed(f0: float, df0: float, ddf0: float, f1: float, df1: float, ddf1: float,
            s: float, ds: float, dds: float) -> tuple[float, float, float]:
    """(1 − σ) f_old + σ f_new and its first two derivatives (product rule) for the weight
    σ = s with rates ds, dds: a signal crossing over from (f0, ḟ0, f̈0) to (f1, ḟ1, f̈1)
    without a jump in it or its two derivatives (a live reference change, the hand-over at
    contact)."""
    d, dd = f1 - f0, df1 - df0
    return (f0 + s * d, df0 + s * dd + ds * d,
            ddf0 + s * (ddf1 - ddf0) + 2.0 * ds * dd + dds * d)


@jit
def _between(a0: float, a1: float, b0: float, b1: float, s: tuple[float, float, float]):
    """From (a0, a1) to (b0, b1) by the smoothstep s = (σ, σ̇, σ̈)."""
    d0, d1 = b0 - a0, b1 - a1
    return ((a0 + s[0] * d0, a1 + s[0] * d1), (s[1] * d0, s[1] * d1),
            (s[2] * d0, s[2] * d1))


@jit
def _piecewise(C, tau: float, axis: int) -> tuple[float, float, float]:
    """One axis of the piecewise profile at τ (s after start)."""
    n = int(C[C_RWP_N])
    f = C_RWP_F + MAX_WAYPOINTS * axis
    m = C_RWP_M + MAX_WAYPOINTS * axis
    if tau <= C[C_RWP_T]:
        return C[f], 0.0, 0.0
    if tau >= C[C_RWP_T + n - 1]:
        return C[f + n - 1], 0.0, 0.0
    i = 0
    while C[C_RWP_T + i + 1] <= tau:
        i += 1
    h = C[C_RWP_T + i + 1] - C[C_RWP_T + i]
    s = (tau - C[C_RWP_T + i]) / h
    p0, p1, m0, m1 = C[f + i], C[f + i + 1], C[m + i] * h, C[m + i + 1] * h
    s2, s3 = s * s, s * s * s
    # quintic Hermite with zero second derivatives at both knots
    v = (p0 + (p1 - p0) * s3 * (10.0 - 15.0 * s + 6.0 * s2)
         + m0 * (s - 6.0 * s3 + 8.0 * s2 * s2 - 3.0 * s3 * s2)
         + m1 * (-4.0 * s3 + 7.0 * s2 * s2 - 3.0 * s3 * s2))
    dv = ((p1 - p0) * 30.0 * s2 * (1.0 - s) ** 2
          + m0 * (1.0 - 18.0 * s2 + 32.0 * s3 - 15.0 * s2 * s2)
          + m1 * (-12.0 * s2 + 28.0 * s3 - 15.0 * s2 * s2)) / h
    ddv = ((p1 - p0) * 60.0 * s * (1.0 - s) * (1.0 - 2.0 * s)
           + m0 * (-36.0 * s + 96.0 * s2 - 60.0 * s3)
           + m1 * (-24.0 * s + 84.0 * s2 - 60.0 * s3)) / (h * h)
    return v, dv, ddv


@jit
def reference(C, t: float):
    """(F_d, Ḟ_d, F̈_d) at model time t (s), each a 2-tuple."""
    z = (0.0, 0.0)
    kind = int(C[C_RKIND])
    if t < C[C_RSTART] and kind != REF_PIECEWISE:
        return (C[C_RINIT], C[C_RINIT + 1]), z, z
    v = (C[C_RVAL], C[C_RVAL + 1])
    tau = t - C[C_RSTART]
    if kind == REF_CONSTANT or kind == REF_STEP:
        return v, z, z
    i0, i1 = C[C_RINIT], C[C_RINIT + 1]
    if kind == REF_RAMP:
        T = C[C_RRAMP]
        if tau >= T:
            return v, z, z
        return _between(i0, i1, v[0], v[1], smoothstep(tau / T, T))
    if kind == REF_TRAPEZOID:
        up, hold, down = C[C_RRAMP], C[C_RHOLD], C[C_RREL]
        if tau < up:
            return _between(i0, i1, v[0], v[1], smoothstep(tau / up, up))
        tau -= up + hold
        if tau < 0.0:
            return v, z, z
        if tau < down:
            return _between(v[0], v[1], i0, i1, smoothstep(tau / down, down))
        return (i0, i1), z, z
    if kind == REF_PIECEWISE:
        x, y = _piecewise(C, tau, 0), _piecewise(C, tau, 1)
        return (x[0], y[0]), (x[1], y[1]), (x[2], y[2])
    # sine and chirp: the phase φ, φ̇ = ω, φ̈
    if kind == REF_SINE:
        w, dw = 2.0 * math.pi * C[C_RFREQ], 0.0
        phase = w * tau
    else:  # chirp: f from f0 to f1 over the sweep, then f1
        f0, f1, Ts = C[C_RFREQ], C[C_RFREQ1], C[C_RSWEEP]
        if tau < Ts:
            rate = (f1 - f0) / Ts
            phase = 2.0 * math.pi * (f0 * tau + 0.5 * rate * tau * tau)
            w, dw = 2.0 * math.pi * (f0 + rate * tau), 2.0 * math.pi * rate
        else:
            phase = 2.0 * math.pi * (0.5 * (f0 + f1) * Ts + f1 * (tau - Ts))
            w, dw = 2.0 * math.pi * f1, 0.0
    sn, cs = math.sin(phase), math.cos(phase)
    T = C[C_RRAMP]
    s = smoothstep(tau / T, T) if tau < T else (1.0, 0.0, 0.0)
    x = _faded(i0, v[0], C[C_RAMP], sn, cs, w, dw, s)
    y = _faded(i1, v[1], C[C_RAMP + 1], sn, cs, w, dw, s)
    return (x[0], y[0]), (x[1], y[1]), (x[2], y[2])


@jit
def _faded(i: float, v: float, a: float, sn: float, cs: float, w: float, dw: float,
           s: tuple[float, float, float]) -> tuple[float, float, float]:
    """i + σ g with g = v − i + a sin φ (sin φ = sn, cos φ = cs, φ̇ = w, φ̈ = dw), and its
    first two derivatives."""
    g, dg, ddg = v - i + a * sn, a * w * cs, a * (cs * dw - sn * w * w)
    return i + s[0] * g, s[0] * dg + s[1] * g, s[0] * ddg + 2.0 * s[1] * dg + s[2] * g
