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
    FIFO_DQ,
    FIFO_F,
    FIFO_K,
    FIFO_Q,
    FIFO_TAU,
    P_ADELAY,
    PERIOD,
    R_CONTACT,
    R_DK,
    R_DQ,
    R_DXE,
    R_E,
    R_F,
    R_FD,
    R_FM,
    R_K,
    R_KHAT,
    R_Q,
    R_S,
    R_T,
    R_TASK,
    R_TAU,
    R_XE,
    S_DK,
    S_DROPPED,
    S_ERR,
    S_KHAT,
    S_LOSSES,
    S_PHASE,
    S_S,
    S_TAU,
    SLIDING,
    X_CONTACT,
    X_DQ,
    X_DXE,
    X_Q,
    X_XE,
)
from .plant import advance, check_bounds, contact_force, stiffness_matrix
from .reference import reference
from .sensor import measure


@jit
def run_loop(P, C, S, x, FS, fifo, n: int, rows) -> tuple[int, int]:
    """Samples 0..n (rows[k] filled, layout.COLUMNS); returns (rows written, bounds code of
    the sample that diverged or 0). x, S, FS and fifo are updated in place."""
    T = P[PERIOD]
    sample = np.zeros(FIFO_COLS)  # sample k as it enters the fault stage
    out = np.zeros(FIFO_COLS)     # the sample that leaves it
    tau1, tau2 = 0.0, 0.0  # the effort held after the last controller step (commanded)
    ap1, ap2 = 0.0, 0.0    # the effort applied over the last period (joint states carry it)
    da = int(P[P_ADELAY])
    pending = np.zeros((da + 1, 2))  # efforts held after samples k-d .. k (ring)
    sliding = C[C_TYPE] == SLIDING
    lead = lead_periods(C) * T  # the reference is taken when the effort acts
    for k in range(n + 1):
        t = k * T
        F1, F2 = contact_force(P, x[X_Q], x[X_Q + 1], x[X_XE], x[X_XE + 1])
        code = check_bounds(P, x, F1, F2)
        if code != 0:
            return k, code
        Fm1, Fm2 = measure(P, k, F1, F2)
        sample[FIFO_Q], sample[FIFO_Q + 1] = x[X_Q], x[X_Q + 1]
        sample[FIFO_DQ], sample[FIFO_DQ + 1] = x[X_DQ], x[X_DQ + 1]
        sample[FIFO_TAU], sample[FIFO_TAU + 1] = ap1, ap2
        sample[FIFO_F], sample[FIFO_F + 1] = Fm1, Fm2
        if apply(P, FS, fifo, k, sample, out):
            q1, q2, dq1, dq2 = out[FIFO_Q], out[FIFO_Q + 1], out[FIFO_DQ], out[FIFO_DQ + 1]
            Fo1, Fo2 = out[FIFO_F], out[FIFO_F + 1]
            if input_ok(C, q1, q2, dq1, dq2, Fo1, Fo2):
                tk = out[FIFO_K] * T
                Fd, dFd, ddFd = reference(C, tk + lead)
                controller_step(C, S, tk, q1, q2, dq1, dq2, Fo1, Fo2, Fd, dFd, ddFd)
                tau1, tau2 = S[S_TAU], S[S_TAU + 1]
            else:
                S[S_DROPPED] += 1
        factor = stiffness_factor(P, k)
        r = rows[k]
        Fd, _, _ = reference(C, t)
        r[R_T] = t
        r[R_F], r[R_F + 1], r[R_FM], r[R_FM + 1] = F1, F2, Fm1, Fm2
        r[R_FD], r[R_FD + 1] = Fd[0], Fd[1]
        r[R_XE], r[R_XE + 1], r[R_DXE], r[R_DXE + 1] = (x[X_XE], x[X_XE + 1], x[X_DXE],
                                                        x[X_DXE + 1])
        r[R_S], r[R_S + 1], r[R_TAU], r[R_TAU + 1] = S[S_S], S[S_S + 1], tau1, tau2
        r[R_Q], r[R_Q + 1], r[R_DQ], r[R_DQ + 1] = x[X_Q], x[X_Q + 1], x[X_DQ], x[X_DQ + 1]
        for j in range(4):
            r[R_KHAT + j] = S[S_KHAT + j] if sliding else 0.0
            r[R_DK + j] = S[S_DK + j] if sliding else 0.0
        r[R_E], r[R_E + 1] = (S[S_ERR], S[S_ERR + 1]) if sliding else (0.0, 0.0)
        K = stiffness_matrix(P, x[X_XE], x[X_XE + 1], factor)
        r[R_K], r[R_K + 1], r[R_K + 2], r[R_K + 3] = K[0], K[1], K[2], K[3]
        r[R_CONTACT], r[R_CONTACT + 1] = x[X_CONTACT], x[X_CONTACT + 1]
        r[R_TASK], r[R_TASK + 1] = S[S_PHASE], S[S_LOSSES]
        if k < n:
            pending[k % (da + 1), 0], pending[k % (da + 1), 1] = tau1, tau2
            j = (k - da) % (da + 1)
            ap1, ap2 = (pending[j, 0], pending[j, 1]) if k >= da else (0.0, 0.0)
            advance(P, x, ap1, ap2, factor)
    return n + 1, 0
