"""The wrist sensor's measurement model and the seeded noise it uses, compiled.

measured = quantum · rint((true + bias + n) / quantum), n ~ N(0, noise_std²) per axis,
with no quantisation when quantum = 0. The noise of sample k is a pure function of
(seed, k, stream) (a counter-based generator: murmur3's 32-bit finaliser and Box–Muller),
so every path (headless, nodes, replays of a part of a run) draws the same numbers for the
same sample, whatever happened before it. Integer arithmetic stays below 2⁶³, so the
interpreted and the compiled code give the same bits.
"""

from __future__ import annotations

import math

import numpy as np

from .jit import jit
from .layout import P_BIAS, P_NOISE, P_QUANTUM, P_SEED

MASK32 = 0xFFFFFFFF


@jit
def _mul32(x: int, c: int) -> int:
    """(x · c) mod 2³² for x, c < 2³², without a 64-bit overflow."""
    return (x * (c & 0xFFFF) + (((x * (c >> 16)) & 0xFFFF) << 16)) & MASK32


@jit
def _fmix32(h: int) -> int:
    h ^= h >> 16
    h = _mul32(h, 0x85EBCA6B)
    h ^= h >> 13
    h = _mul32(h, 0xC2B2AE35)
    h ^= h >> 16
    return h


@jit
def hash32(seed: int, k: int, stream: int) -> int:
    """A well-mixed 32-bit value of (seed, sample index k ≥ 0, stream)."""
    h = _fmix32((seed & MASK32) ^ 0x243F6A88)
    h = _fmix32(h ^ (k & MASK32))
    h = _fmix32(h ^ ((k >> 32) & MASK32) ^ _mul32(stream & MASK32, 0x9E3779B1))
    return h


@jit
def gauss(seed: int, k: int, stream: int) -> float:
    """A standard normal draw for (seed, k, stream) (Box–Muller on two hashes)."""
    u1 = (hash32(seed, k, 2 * stream) + 1.0) / 4294967296.0   # (0, 1]
    u2 = hash32(seed, k, 2 * stream + 1) / 4294967296.0       # [0, 1)
    return math.sqrt(-2.0 * math.log(u1)) * math.cos(2.0 * math.pi * u2)


@jit
def measure(P, k: int, F1: float, F2: float) -> tuple[float, float]:
    """What the sensor reports at sample k for the true force (N)."""
    m1, m2 = F1 + P[P_BIAS], F2 + P[P_BIAS + 1]
    sd = P[P_NOISE]
    if sd > 0.0:
        seed = int(P[P_SEED])
        m1 += sd * gauss(seed, k, 0)
        m2 += sd * gauss(seed, k, 1)
    q = P[P_QUANTUM]
    if q > 0.0:
        m1 = q * np.rint(m1 / q)
        m2 = q * np.rint(m2 / q)
    return (m1, m2)
