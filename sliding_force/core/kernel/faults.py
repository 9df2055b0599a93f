"""Fault injection and the sensor's transport delay on the plant's output, compiled.

Per sample k (model time k·T), in this order (docs/reliability.md):
- **noise burst** in [k0, k1): extra seeded Gaussian noise of std σ (N) on the measured wrench;
- **NaN samples**: ``nan_count`` wrench samples, ``nan_spacing`` periods apart, are (NaN, NaN);
- **delay**: the sample leaving at k is sample k − d, d = sensor.delay_periods + the delay
  fault's periods while it is on (a FIFO; while it fills nothing leaves; when d shrinks the
  older queued samples are discarded);
- **dropout** in [k0, k1): nothing leaves (it acts on what leaves the FIFO).
A fault is off while its start index is negative. A FIFO row is (k, q1, q2, q̇1, q̇2, τ1, τ2,
F1, F2): the joint state and the effort being applied travel with the wrench of the sample.
"""

from __future__ import annotations

import math

from .jit import jit
from .layout import (
    FIFO_COLS,
    FIFO_F,
    FIFO_K,
    FS_COUNT,
    FS_DELAYED,
    FS_DISCARDED,
    FS_DROPPED,
    FS_HEAD,
    FS_NAN,
    FS_NOISY,
    FS_SUPPRESSED,
    P_DL_K0,
    P_DL_K1,
    P_DL_N,
    P_DROP_K0,
    P_DROP_K1,
    P_NAN_COUNT,
    P_NAN_K0,
    P_NAN_SPACING,
    P_NB_K0,
    P_NB_K1,
    P_NB_SEED,
    P_NB_STD,
    P_SDELAY,
    P_STEP_FACTOR,
    P_STEP_K,
)
from .sensor import gauss


@jit
def within(k: int, k0: float, k1: float) -> bool:
    """k in the window [k0, k1); a negative k0 is a fault that is off."""
    return k0 >= 0 and k0 <= k < k1


@jit
def dropout(P, k: int) -> bool:
    return within(k, P[P_DROP_K0], P[P_DROP_K1])


@jit
def noise_burst(P, k: int) -> bool:
    return P[P_NB_STD] > 0.0 and within(k, P[P_NB_K0], P[P_NB_K1])


@jit
def delay(P, k: int) -> int:
    """Periods between a sample's acquisition and its publication at sample k."""
    d = int(P[P_SDELAY])
    if within(k, P[P_DL_K0], P[P_DL_K1]):
        d += int(P[P_DL_N])
    return d


@jit
def nan_sample(P, k: int) -> bool:
    k0 = P[P_NAN_K0]
    if k0 < 0:
        return False
    i = k - int(k0)
    sp = int(P[P_NAN_SPACING])
    return 0 <= i < int(P[P_NAN_COUNT]) * sp and i % sp == 0


@jit
def nan_window(P, k: int) -> bool:
    """From the first to the last NaN sample (for the fault's start/end log lines)."""
    k0 = P[P_NAN_K0]
    if k0 < 0:
        return False
    i = k - int(k0)
    return 0 <= i <= (int(P[P_NAN_COUNT]) - 1) * int(P[P_NAN_SPACING])


@jit
def stiffness_factor(P, k: int) -> float:
    """Factor on K_e over the period [t_k, t_k+1] (1 before the step or when off)."""
    ks = P[P_STEP_K]
    if ks < 0 or k < ks:
        return 1.0
    return P[P_STEP_FACTOR]


@jit
def apply(P, FS, fifo, k: int, sample, out) -> bool:
    """Sample k in (a FIFO row: joint state, effort, measured wrench; its index is set here);
    True and ``out`` (a FIFO row) filled if a sample leaves at k. Counters in FS."""
    w1, w2 = sample[FIFO_F], sample[FIFO_F + 1]
    if noise_burst(P, k):
        s, seed = P[P_NB_STD], int(P[P_NB_SEED])
        w1 += s * gauss(seed, k, 2)
        w2 += s * gauss(seed, k, 3)
        FS[FS_NOISY] += 1
    if nan_sample(P, k):
        w1, w2 = math.nan, math.nan
        FS[FS_NAN] += 1
    cap = fifo.shape[0]
    head, count = int(FS[FS_HEAD]), int(FS[FS_COUNT])
    row = (head + count) % cap
    for i in range(FIFO_COLS):
        fifo[row, i] = sample[i]
    fifo[row, FIFO_K] = k
    fifo[row, FIFO_F], fifo[row, FIFO_F + 1] = w1, w2
    count += 1
    d = delay(P, k)
    while count > d + 1:
        head = (head + 1) % cap
        count -= 1
        FS[FS_DISCARDED] += 1
    got = count == d + 1
    if got:
        for i in range(FIFO_COLS):
            out[i] = fifo[head, i]
        head = (head + 1) % cap
        count -= 1
        if out[FIFO_K] != k:
            FS[FS_DELAYED] += 1
    FS[FS_HEAD], FS[FS_COUNT] = head, count
    if dropout(P, k):
        got = False
        FS[FS_DROPPED] += 1
    if not got:
        FS[FS_SUPPRESSED] += 1
    return got
