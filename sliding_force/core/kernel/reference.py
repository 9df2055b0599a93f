"""Desired force profiles F_d(t) with analytic Ḟ_d and F̈_d (N, N/s, N/s²), compiled.

Before ``start`` every profile holds ``initial``. After it: constant / step hold ``value``;
ramp is a quintic smoothstep from ``initial`` to ``value`` over ``ramp_time`` (F̈_d bounded);
sine is ``value + amplitude·sin(2π f (t − start))``. The profile's slots are C's ``C_R*``.
"""

from __future__ import annotations

import math

from .jit import jit
from .layout import (
    C_RAMP,
    C_RFREQ,
    C_RINIT,
    C_RKIND,
    C_RRAMP,
    C_RSTART,
    C_RVAL,
    REF_CONSTANT,
    REF_RAMP,
    REF_STEP,
)


@jit
def reference(C, t: float):
    """(F_d, Ḟ_d, F̈_d) at model time t (s), each a 2-tuple."""
    z = (0.0, 0.0)
    if t < C[C_RSTART]:
        return (C[C_RINIT], C[C_RINIT + 1]), z, z
    kind = int(C[C_RKIND])
    v = (C[C_RVAL], C[C_RVAL + 1])
    tau = t - C[C_RSTART]
    if kind == REF_CONSTANT or kind == REF_STEP:
        return v, z, z
    if kind == REF_RAMP:
        T = C[C_RRAMP]
        if tau >= T:
            return v, z, z
        r = tau / T
        sm = r * r * r * (10.0 - 15.0 * r + 6.0 * r * r)
        dsm = 30.0 * r * r * (1.0 - r) ** 2 / T
        ddsm = 60.0 * r * (1.0 - r) * (1.0 - 2.0 * r) / (T * T)
        i0, i1 = C[C_RINIT], C[C_RINIT + 1]
        d0, d1 = v[0] - i0, v[1] - i1
        return (i0 + sm * d0, i1 + sm * d1), (dsm * d0, dsm * d1), (ddsm * d0, ddsm * d1)
    w = 2.0 * math.pi * C[C_RFREQ]
    sn, cs = math.sin(w * tau), math.cos(w * tau)
    a0, a1 = C[C_RAMP], C[C_RAMP + 1]
    return ((v[0] + a0 * sn, v[1] + a1 * sn), (a0 * w * cs, a1 * w * cs),
            (-a0 * w * w * sn, -a1 * w * w * sn))
