"""The headless closed loop, compiled: what the two nodes do in lockstep, sample by sample.

Per sample k (t = k·T): the true contact force and the bounds check; the sensor's
measurement; the fault stage (noise burst, NaN, delay FIFO, dropout); if a sample leaves it,
the controller's input guard and one controller step at that sample's own time (the effort
is then held); the row of ``COLUMNS``; the plant over [t_k, t_k+1] with the held effort and
the stiffness-step factor. With a declared actuation delay of d periods the effort held
after sample k is applied from t_(k+d) on (zero before). The ROS nodes call the same
functions in the same order.
"""

from __future__ import annotations

import numpy as np

from .faults import apply, stiffness_factor
from .jit import jit
from .law import controller_step, input_ok, lead_periods
from .layout import (
    C_TYPE,
    FIFO_COLS,
    P_ADELAY,
    PERIOD,
    S_DK,
    S_DROPPED,
    S_ERR,
    S_KHAT,
    S_S,
    S_TAU,
)
from .plant import advance, check_bounds, contact_force, stiffness_matrix
from .reference import reference
from .sensor import measure

# the columns of a row (core/simulation.COLUMNS names them)
N_COLUMNS = 33


@jit
def run_loop(P, C, S, x, FS, fifo, n: int, rows) -> tuple[int, int]:
    """Samples 0..n (rows[k] filled); returns (rows written, bounds code of the sample that
    diverged or 0). x, S, FS and fifo are updated in place."""
    T = P[PERIOD]
    payload = np.zeros(8)
    out = np.zeros(FIFO_COLS)
    tau1, tau2 = 0.0, 0.0  # the effort held after the last controller step (commanded)
    ap1, ap2 = 0.0, 0.0    # the effort applied over the last period (joint states carry it)
    da = int(P[P_ADELAY])
    pending = np.zeros((da + 1, 2))  # efforts held after samples k-d .. k (ring)
    sliding = C[C_TYPE] == 0
    lead = lead_periods(C) * T  # the reference is taken when the effort acts
    for k in range(n + 1):
        t = k * T
        F1, F2 = contact_force(P, x[0], x[1], x[4], x[5])
        code = check_bounds(P, x, F1, F2)
        if code != 0:
            return k, code
        Fm1, Fm2 = measure(P, k, F1, F2)
        payload[0], payload[1], payload[2], payload[3] = x[0], x[1], x[2], x[3]
        payload[4], payload[5], payload[6], payload[7] = ap1, ap2, Fm1, Fm2
        if apply(P, FS, fifo, k, payload, out):
            if input_ok(C, out[1], out[2], out[3], out[4], out[7], out[8]):
                tk = out[0] * T
                Fd, dFd, ddFd = reference(C, tk + lead)
                controller_step(C, S, tk, out[1], out[2], out[3], out[4], out[7], out[8],
                                Fd, dFd, ddFd)
                tau1, tau2 = S[S_TAU], S[S_TAU + 1]
            else:
                S[S_DROPPED] += 1
        factor = stiffness_factor(P, k)
        r = rows[k]
        Fd, _, _ = reference(C, t)
        r[0], r[1], r[2], r[3], r[4], r[5], r[6] = t, F1, F2, Fm1, Fm2, Fd[0], Fd[1]
        r[7], r[8], r[9], r[10] = x[4], x[5], x[6], x[7]
        r[11], r[12], r[13], r[14] = S[S_S], S[S_S + 1], tau1, tau2
        r[15], r[16], r[17], r[18] = x[0], x[1], x[2], x[3]
        for j in range(4):
            r[19 + j] = S[S_KHAT + j] if sliding else 0.0
            r[23 + j] = S[S_DK + j] if sliding else 0.0
        r[27], r[28] = (S[S_ERR], S[S_ERR + 1]) if sliding else (0.0, 0.0)
        K = stiffness_matrix(P, x[4], x[5], factor)
        r[29], r[30], r[31], r[32] = K[0], K[1], K[2], K[3]
        if k < n:
            pending[k % (da + 1), 0], pending[k % (da + 1), 1] = tau1, tau2
            j = (k - da) % (da + 1)
            ap1, ap2 = (pending[j, 0], pending[j, 1]) if k >= da else (0.0, 0.0)
            advance(P, x, ap1, ap2, factor)
    return n + 1, 0
