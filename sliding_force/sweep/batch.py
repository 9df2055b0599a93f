"""A numpy batch integrator: many scenarios of the same structure stepped together.

The scalar core (core/plant.py, law.py, baselines.py) pays Python's per-operation cost once
per scenario; here each operation is one numpy call over N scenarios, so its cost is shared.
Same maths, same operation order as the scalar code (RK4 of eq. 1 with the effort held over
the period, the sliding law of eqs. 4–18 with the diagonal estimator of eqs. 24–34, and the
two baselines), so results agree with ``simulation.simulate`` to rounding
(test/test_sweep.py). Metrics are accumulated on the fly (no time series is stored) with
the definitions of ``core.metrics.axis_metrics``.

Scenarios go in groups that share the control period, the number of samples, the RK4
sub-steps and the controller type. ``batchable`` says why a scenario cannot go (gravity,
the saturating environment, the symmetric estimator, a sine or other reference is fine);
the runner sends those to the scalar core, and recomputes diverged points there too so
that their (truncated-run) metrics are exactly the scalar ones.
"""

from __future__ import annotations

import math
import random
from collections import defaultdict
from typing import Any

import numpy as np

from sliding_force.core.arm import Arm
from sliding_force.core.environment import LinearStiffness
from sliding_force.core.mat2 import inv
from sliding_force.core.scenario import Scenario
from sliding_force.core.sensor import Sensor

A = np.ndarray


def batchable(sc: Scenario) -> str:
    """'' if the batch integrator implements this scenario, else the reason it does not."""
    if sc.arm.gravity != (0.0, 0.0):
        return "gravity"
    if not isinstance(sc.environment.stiffness, LinearStiffness):
        return "saturating environment"
    if sc.controller_type == "sliding" and sc.controller.estimator.structure != "diagonal":
        return "symmetric estimator"
    return ""


def _col(rows: list[tuple[float, ...]]) -> list[A]:
    """Per-entry arrays of a list of tuples (one tuple per scenario)."""
    return [np.array(c, dtype=float) for c in zip(*rows, strict=True)]


def _mv(M: list[A], v0: A, v1: A) -> tuple[A, A]:
    return M[0] * v0 + M[1] * v1, M[2] * v0 + M[3] * v1


def _mm(X: list[A], Y: list[A]) -> list[A]:
    return [X[0] * Y[0] + X[1] * Y[2], X[0] * Y[1] + X[1] * Y[3],
            X[2] * Y[0] + X[3] * Y[2], X[2] * Y[1] + X[3] * Y[3]]


class _Group:
    """One homogeneous group: state (8, N), parameters as arrays, the selected law."""

    def __init__(self, scs: list[Scenario], duration: float, window: float) -> None:
        self.scs = scs
        sc0 = scs[0]
        self.kind = sc0.controller_type
        self.T = sc0.period
        self.n = int(round(duration / self.T))
        step = min(sc0.integration_step, self.T)
        self.nsub = max(1, math.ceil(self.T / step - 1e-9))
        self.h = self.T / self.nsub
        N = len(scs)
        arms = [Arm(s.arm) for s in scs]
        sensors = [Sensor(s.sensor) for s in scs]
        self.l1 = np.array([a.l1 for a in arms])
        self.l2 = np.array([a.l2 for a in arms])
        self.a = np.array([a._a for a in arms])
        self.b = np.array([a._b for a in arms])
        self.c = np.array([a._c for a in arms])
        self.x00 = np.array([a.x0[0] for a in arms])
        self.x01 = np.array([a.x0[1] for a in arms])
        self.Ks = _col([s.K_s for s in sensors])
        self.Ksi = _col([s.K_s_inv for s in sensors])
        self.Mi = _col([inv(s.environment.inertia) for s in scs])
        self.Ce = _col([s.environment.damping for s in scs])
        self.Ke = _col([s.environment.stiffness.matrix_at((0.0, 0.0)) for s in scs])
        q0 = np.array([s.arm.q0 for s in scs])
        self.x = np.zeros((8, N))
        self.x[0], self.x[1] = q0[:, 0], q0[:, 1]
        # sensor imperfections
        self.bias = np.array([s.sensor.bias for s in scs]).T
        self.quantum = np.array([s.sensor.quantum for s in scs])
        self.noise: A | None = None
        if any(s.sensor.noise_std > 0.0 for s in scs):
            self.noise = np.zeros((self.n + 1, 2, N))
            for j, s in enumerate(scs):
                if s.sensor.noise_std > 0.0:
                    rng, sd = random.Random(s.sensor.seed), s.sensor.noise_std
                    self.noise[:, :, j] = [[rng.gauss(0.0, sd), rng.gauss(0.0, sd)]
                                           for _ in range(self.n + 1)]
        self.ideal = np.array([s.sensor.noise_std == 0.0 and s.sensor.quantum == 0.0
                               and s.sensor.bias == (0, 0) for s in scs])
        self._reference(scs)
        self._limits(scs)
        self._metrics_init(scs, window)
        getattr(self, f"_init_{self.kind}")(scs)

    # ---- reference: evaluated once per distinct profile -------------------------------
    def _reference(self, scs: list[Scenario]) -> None:
        N, n, T = len(scs), self.n, self.T
        self.ref = np.zeros((n + 1, 6, N))
        cache: dict[Any, A] = {}
        for j, s in enumerate(scs):
            r = s.reference
            if r not in cache:
                arr = np.empty((n + 1, 6))
                for k in range(n + 1):
                    o = r(k * T)
                    arr[k] = (*o.F_d, *o.dF_d, *o.ddF_d)
                cache[r] = arr
            self.ref[:, :, j] = cache[r]

    def _limits(self, scs: list[Scenario]) -> None:
        self.max_dq = np.array([s.limits.max_joint_speed for s in scs])
        self.max_d = np.array([s.limits.max_displacement for s in scs])
        self.max_f = np.array([s.limits.max_force for s in scs])
        self.alive = np.ones(len(scs), dtype=bool)
        self.diverged_at = np.full(len(scs), np.nan)

    # ---- on-line metrics (core/metrics.py's definitions) ------------------------------
    def _metrics_init(self, scs: list[Scenario], window: float) -> None:
        N = len(scs)
        self.target = np.array([s.reference.final_value() for s in scs]).T
        self.initial = np.array([s.reference.initial for s in scs]).T
        self.start = np.array([s.reference.start for s in scs])
        t_end = self.n * self.T
        self.tail_from = t_end - window + 1e-12
        self.m_sum = np.zeros((2, N))
        self.m_cnt = 0
        self.m_max = np.full((2, N), -np.inf)
        self.m_min = np.full((2, N), np.inf)
        self.m_last_out = np.full((2, N), -1)
        self.m_over = np.full((2, N), -np.inf)
        self.direction = np.sign(self.target - self.initial)
        self.direction[self.direction == 0] = 1.0

    def _metrics_update(self, k: int, t: float, F0: A, F1: A) -> None:
        for i, F in ((0, F0), (1, F1)):
            tgt = self.target[i]
            after = t >= self.start
            out = np.abs(F - tgt) > 0.02 * np.abs(tgt)
            self.m_last_out[i] = np.where(out & after, k, self.m_last_out[i])
            self.m_over[i] = np.where(after, np.maximum(self.m_over[i],
                                                        self.direction[i] * (F - tgt)),
                                      self.m_over[i])
            if t >= self.tail_from:
                self.m_sum[i] += F
                self.m_max[i] = np.maximum(self.m_max[i], F)
                self.m_min[i] = np.minimum(self.m_min[i], F)
        if t >= self.tail_from:
            self.m_cnt += 1

    # ---- plant: Plant.derivative over N scenarios --------------------------------------
    def _deriv(self, x: A, tau0: A, tau1: A) -> A:
        q1, q2, dq1, dq2, xe1, xe2, dxe1, dxe2 = x
        s1, c1 = np.sin(q1), np.cos(q1)
        q12 = q1 + q2
        s12, c12 = np.sin(q12), np.cos(q12)
        l1, l2 = self.l1, self.l2
        dx = l1 * c1 + l2 * c12 - self.x00 - xe1
        dy = l1 * s1 + l2 * s12 - self.x01 - xe2
        K = self.Ks
        F0 = K[0] * dx + K[1] * dy
        F1 = K[2] * dx + K[3] * dy
        j00, j01, j10, j11 = -l1 * s1 - l2 * s12, -l2 * s12, l1 * c1 + l2 * c12, l2 * c12
        b = self.b
        cq2 = b * np.cos(q2)
        h = b * np.sin(q2)
        r0 = tau0 - (j00 * F0 + j10 * F1) + h * dq2 * dq1 + h * (dq1 + dq2) * dq2
        r1 = tau1 - (j01 * F0 + j11 * F1) - h * dq1 * dq1
        H00, H01, H11 = self.a + 2.0 * cq2, self.c + cq2, self.c
        det = H00 * H11 - H01 * H01
        C, Ke = self.Ce, self.Ke
        fi0 = (C[0] * dxe1 + C[1] * dxe2) + (Ke[0] * xe1 + Ke[1] * xe2)
        fi1 = (C[2] * dxe1 + C[3] * dxe2) + (Ke[2] * xe1 + Ke[3] * xe2)
        e0, e1 = F0 - fi0, F1 - fi1
        M = self.Mi
        out = np.empty_like(x)
        out[0], out[1] = dq1, dq2
        out[2] = (H11 * r0 - H01 * r1) / det
        out[3] = (H00 * r1 - H01 * r0) / det
        out[4], out[5] = dxe1, dxe2
        out[6] = M[0] * e0 + M[1] * e1
        out[7] = M[2] * e0 + M[3] * e1
        return out

    def _advance(self, tau0: A, tau1: A) -> None:
        h = self.h
        h2, h6 = 0.5 * h, h / 6.0
        f = self._deriv
        x = self.x
        for _ in range(self.nsub):
            a = f(x, tau0, tau1)
            b = f(x + h2 * a, tau0, tau1)
            c = f(x + h2 * b, tau0, tau1)
            d = f(x + h * c, tau0, tau1)
            x = x + h6 * (a + 2.0 * (b + c) + d)
        self.x = x

    # ---- what every law reads (Arm.cartesian, eq. 6, the backward differences) ---------
    def _cartesian(self, q1: A, q2: A, dq1: A, dq2: A) -> dict[str, Any]:
        s1, c1 = np.sin(q1), np.cos(q1)
        q12 = q1 + q2
        s12, c12 = np.sin(q12), np.cos(q12)
        l1, l2 = self.l1, self.l2
        J = [-l1 * s1 - l2 * s12, -l2 * s12, l1 * c1 + l2 * c12, l2 * c12]
        d = J[0] * J[3] - J[1] * J[2]
        Ji = [J[3] / d, -J[1] / d, -J[2] / d, J[0] / d]
        JiT = [Ji[0], Ji[2], Ji[1], Ji[3]]
        bc = self.b * np.cos(q2)
        H = [self.a + 2.0 * bc, self.c + bc, self.c + bc, self.c]
        H_r = _mm(JiT, _mm(H, Ji))
        hh = self.b * np.sin(q2)
        Cs = [-hh * dq2, -hh * (dq1 + dq2), hh * dq1, np.zeros_like(q1)]
        w12 = dq1 + dq2
        Jd = [-l1 * c1 * dq1 - l2 * c12 * w12, -l2 * c12 * w12,
              -l1 * s1 * dq1 - l2 * s12 * w12, -l2 * s12 * w12]
        Ca = _mm(JiT, _mm(Cs, Ji))
        Cb = _mm(H_r, _mm(Jd, Ji))
        C_r = [Ca[i] - Cb[i] for i in range(4)]
        fk0 = l1 * np.cos(q1) + l2 * np.cos(q12)
        fk1 = l1 * np.sin(q1) + l2 * np.sin(q12)
        xr = (fk0 - self.x00, fk1 - self.x01)
        dxr = _mv(J, dq1, dq2)
        return {"J": J, "H_r": H_r, "C_r": C_r, "xr": xr, "dxr": dxr}

    def _diff(self, name: str, y0: A, y1: A, alpha: A) -> tuple[A, A]:
        """Differentiator.update over N scenarios (state kept as attributes)."""
        last = getattr(self, f"_{name}_last", None)
        if last is None:
            rate = (np.zeros_like(y0), np.zeros_like(y0))
        else:
            T = self.T
            r = getattr(self, f"_{name}_rate")
            raw0, raw1 = (y0 - last[0]) / T, (y1 - last[1]) / T
            rate = (r[0] + alpha * (raw0 - r[0]), r[1] + alpha * (raw1 - r[1]))
        setattr(self, f"_{name}_last", (y0, y1))
        setattr(self, f"_{name}_rate", rate)
        return rate

    def _common(self, F0: A, F1: A) -> dict[str, Any]:
        x = self.x
        cart = self._cartesian(x[0], x[1], x[2], x[3])
        dF = self._diff("dF", F0, F1, self.alpha)
        xr, dxr = cart["xr"], cart["dxr"]
        kf = _mv(self.Ksi, F0, F1)
        kdf = _mv(self.Ksi, dF[0], dF[1])
        cart["xe"] = (xr[0] - kf[0], xr[1] - kf[1])
        cart["dxe"] = (dxr[0] - kdf[0], dxr[1] - kdf[1])
        cart["dF"] = dF
        return cart

    @staticmethod
    def _torque(J: list[A], u0: A, u1: A) -> tuple[A, A]:
        return J[0] * u0 + J[2] * u1, J[1] * u0 + J[3] * u1

    # ---- PI (core/baselines.py) --------------------------------------------------------
    def _init_pi(self, scs: list[Scenario]) -> None:
        p = [s.pi for s in scs]
        self.alpha = np.ones(len(scs))
        self.Kp = np.array([x.K_p for x in p]).T
        self.Ki = np.array([x.K_i for x in p]).T
        self.Kv = np.array([x.K_v for x in p]).T
        lim = np.array([x.integral_limit for x in p])
        with np.errstate(divide="ignore", invalid="ignore"):
            self.Ilim = np.where(self.Ki == 0.0, 0.0, lim / self.Ki)
        self.I = np.zeros((2, len(scs)))

    def _law_pi(self, k: int, t: float, F0: A, F1: A) -> tuple[A, A]:
        c = self._common(F0, F1)
        Fd = self.ref[k, 0:2]
        e = (Fd[0] - F0, Fd[1] - F1)
        T = self.T
        for i in (0, 1):
            v = self.I[i] + T * e[i]
            self.I[i] = np.maximum(-self.Ilim[i], np.minimum(self.Ilim[i], v))
        dxr = c["dxr"]
        u = [Fd[i] + self.Kp[i] * e[i] + self.Ki[i] * self.I[i] - self.Kv[i] * dxr[i] + 0.0
             for i in (0, 1)]
        return self._torque(c["J"], u[0], u[1])

    # ---- admittance (core/baselines.py) ------------------------------------------------
    def _init_admittance(self, scs: list[Scenario]) -> None:
        p = [s.admittance for s in scs]
        self.alpha = np.ones(len(scs))
        self.Ma = np.array([x.mass for x in p]).T
        self.Da = np.array([x.damping for x in p]).T
        self.Ka = np.array([x.stiffness for x in p]).T
        self.Kpd = np.array([x.K_pd for x in p]).T
        self.Kdd = np.array([x.K_dd for x in p]).T
        self.xc = np.zeros((2, len(scs)))
        self.vc = np.zeros((2, len(scs)))

    def _law_admittance(self, k: int, t: float, F0: A, F1: A) -> tuple[A, A]:
        c = self._common(F0, F1)
        Fd = self.ref[k, 0:2]
        F = (F0, F1)
        T = self.T
        xc, vc = self.xc, self.vc
        a = [(Fd[i] - F[i] - self.Da[i] * vc[i] - self.Ka[i] * xc[i]) / self.Ma[i]
             for i in (0, 1)]
        vc = np.array([vc[0] + T * a[0], vc[1] + T * a[1]])
        xc = np.array([xc[0] + T * vc[0], xc[1] + T * vc[1]])
        self.xc, self.vc = xc, vc
        xr, dxr = c["xr"], c["dxr"]
        acc = [a[i] + self.Kpd[i] * (xc[i] - xr[i]) + self.Kdd[i] * (vc[i] - dxr[i])
               for i in (0, 1)]
        Ha = _mv(c["H_r"], acc[0], acc[1])
        Cx = _mv(c["C_r"], dxr[0], dxr[1])
        u0 = Ha[0] + Cx[0] + 0.0 + F0
        u1 = Ha[1] + Cx[1] + 0.0 + F1
        return self._torque(c["J"], u0, u1)

    # ---- the sliding law and the diagonal estimator (core/law.py, estimator.py) --------
    def _init_sliding(self, scs: list[Scenario]) -> None:
        p = [s.controller for s in scs]
        e = [x.estimator for x in p]
        N = len(scs)
        self.alpha = np.array([1.0 if x.force_rate_cutoff_hz == 0.0 else
                               1.0 - math.exp(-2.0 * math.pi * x.force_rate_cutoff_hz * self.T)
                               for x in p])
        self.lam = np.array([x.lam for x in p]).T
        self.Nn = np.array([x.N for x in p]).T
        self.G = _col([x.G for x in p])
        self.delta = np.array([x.delta for x in p])
        self.Kh = _col([x.K_e_hat for x in p])
        self.Dk = _col([x.D_k for x in p])
        self.Ceh = _col([x.C_e_hat for x in p])
        self.Dc = _col([x.D_c for x in p])
        self.He = _col([x.H_e for x in p])
        self.Hei = _col([inv(x.H_e) for x in p])
        self.aHei = [np.abs(m) for m in self.Hei]
        self.sat = np.array([x.switching == "saturation" for x in p])
        self.phi = np.array([x.phi for x in p]).T
        self.elementwise = np.array([x.bound == "elementwise" for x in p])
        self.absorb = np.array([x.absorption != "off" for x in p])
        self.squared = np.array([x.absorption == "squared" for x in p])
        self.eps = np.array([x.epsilon for x in p])
        self.e_on = np.array([x.enabled for x in e])
        self.gamma = np.array([x.gamma for x in e])
        self.norm = np.array([x.normalised for x in e])
        self.mu = np.array([x.mu for x in e])
        self.t_start = np.array([x.start_time for x in e])
        self.bupd = np.array([x.bound_update for x in e])
        self.xmin = np.array([x.min_deflection for x in e])
        self.Delta = [np.zeros(N) for _ in range(4)]

    def _estimator(self, t: float, xe: tuple[A, A], ddxe: tuple[A, A], F0: A,
                   F1: A) -> None:
        Kh = self.Kh
        a = _mv(self.He, ddxe[0], ddxe[1])
        kx = _mv(Kh, xe[0], xe[1])
        e0 = a[0] + kx[0] - F0
        e1 = a[1] + kx[1] - F1
        on = self.e_on & (t >= self.t_start)
        if not on.any():
            return
        x1, x2 = xe
        g = np.where(self.norm, self.gamma / (self.mu + x1 ** 2 + x2 ** 2), self.gamma)
        dK0, dK3 = -g * x1 * e0, -g * x2 * e1
        T = self.T
        upd = on & self.bupd
        if upd.any():
            for i, j, e, dK in ((0, 0, e0, dK0), (1, 3, e1, dK3)):
                xi = xe[i]
                ok = upd & ~(np.abs(xi) < self.xmin) & ~(Kh[j] == 0.0)
                with np.errstate(divide="ignore", invalid="ignore"):
                    dl = -e / (Kh[j] * xi)
                    ddl = -(1.0 + dl) * dK / Kh[j]
                    D = np.maximum(0.0, self.Dk[j] + T * np.copysign(1.0, dl) * ddl)
                self.Dk[j] = np.where(ok, D, self.Dk[j])
                self.Delta[j] = np.where(ok, dl, self.Delta[j])
        self.Kh = [np.where(on, Kh[0] + T * dK0, Kh[0]), np.where(on, Kh[1] + T * 0.0, Kh[1]),
                   np.where(on, Kh[2] + T * 0.0, Kh[2]), np.where(on, Kh[3] + T * dK3, Kh[3])]

    def _law_sliding(self, k: int, t: float, F0: A, F1: A) -> tuple[A, A]:
        c = self._common(F0, F1)
        xe, dxe, dF = c["xe"], c["dxe"], c["dF"]
        ddxe = self._diff("ddxe", dxe[0], dxe[1], self.alpha)
        self._estimator(t, xe, ddxe, F0, F1)
        r = self.ref[k]
        H_r, dxr = c["H_r"], c["dxr"]
        lam = self.lam
        eF = (F0 - r[0], F1 - r[1])
        edF = (dF[0] - r[2], dF[1] - r[3])
        s0 = edF[0] + lam[0] * eF[0]
        s1 = edF[1] + lam[1] * eF[1]
        Crdx = _mv(c["C_r"], dxr[0], dxr[1])
        acc = _mv(self.Ksi, r[4] - lam[0] * edF[0], r[5] - lam[1] * edF[1])
        cx = _mv(self.Ceh, dxe[0], dxe[1])
        kx = _mv(self.Kh, xe[0], xe[1])
        env = _mv(self.Hei, F0 - cx[0] - kx[0], F1 - cx[1] - kx[1])
        Ha = _mv(H_r, acc[0] + env[0], acc[1] + env[1])
        uh0 = F0 + Crdx[0] + 0.0 + Ha[0]
        uh1 = F1 + Crdx[1] + 0.0 + Ha[1]
        ns = np.hypot(s0, s1)
        sig0, sig1 = s0 / (ns + self.delta), s1 / (ns + self.delta)
        # eq. 16
        dc = _mv(self.Dc, np.abs(cx[0]), np.abs(cx[1]))
        dk = _mv(self.Dk, np.abs(kx[0]), np.abs(kx[1]))
        pe = _mv(self.aHei, dc[0] + dk[0], dc[1] + dk[1])
        a1 = _mv(self.Hei, *_mv(self.Dc, cx[0], cx[1]))
        a2 = _mv(self.Hei, *_mv(self.Dk, kx[0], kx[1]))
        pb0 = np.where(self.elementwise, pe[0], np.abs(a1[0]) + np.abs(a2[0]))
        pb1 = np.where(self.elementwise, pe[1], np.abs(a1[1]) + np.abs(a2[1]))
        m0 = pb0 * np.where(self.sat, np.clip(s0 / self.phi[0], -1.0, 1.0), np.sign(s0))
        m1 = pb1 * np.where(self.sat, np.clip(s1 / self.phi[1], -1.0, 1.0), np.sign(s1))
        Qs = _mv(H_r, self.Nn[0] * sig0 + m0, self.Nn[1] * sig1 + m1)
        # eq. 18
        d = H_r[0] * H_r[3] - H_r[1] * H_r[2]
        Hs0 = (H_r[3] * s0 - H_r[1] * s1) / d
        Hs1 = (H_r[0] * s1 - H_r[2] * s0) / d
        w0, w1 = Hs0 + dxr[0], Hs1 + dxr[1]
        Gx = _mv(self.G, dxr[0], dxr[1])
        b0 = uh0 - Qs[0] - F0 - 0.0 + Gx[0]
        b1 = uh1 - Qs[1] - F1 - 0.0 + Gx[1]
        ph = dxr[0] * b0 + dxr[1] * b1
        w2 = w0 * w0 + w1 * w1
        den = np.where(self.squared, w2 + self.eps, np.sqrt(w2) + self.eps)
        use = self.absorb & (den != 0.0)
        with np.errstate(divide="ignore", invalid="ignore"):
            kd0 = np.where(use, w0 * ph / den, 0.0)
            kd1 = np.where(use, w1 * ph / den, 0.0)
        return self._torque(c["J"], uh0 - Qs[0] - kd0, uh1 - Qs[1] - kd1)

    # ---- the loop (simulation.simulate over N scenarios) ------------------------------
    def _measure(self, k: int, F0: A, F1: A) -> tuple[A, A]:
        if self.ideal.all():
            return F0, F1
        f0, f1 = F0 + self.bias[0], F1 + self.bias[1]
        if self.noise is not None:
            f0, f1 = f0 + self.noise[k, 0], f1 + self.noise[k, 1]
        q = self.quantum
        with np.errstate(divide="ignore", invalid="ignore"):
            f0 = np.where(q > 0.0, q * np.round(f0 / q), f0)
            f1 = np.where(q > 0.0, q * np.round(f1 / q), f1)
        return np.where(self.ideal, F0, f0), np.where(self.ideal, F1, f1)

    def run(self) -> list[dict[str, Any]]:
        law = getattr(self, f"_law_{self.kind}")
        T, n = self.T, self.n
        with np.errstate(all="ignore"):
            for k in range(n + 1):
                t = k * T
                x = self.x
                q1, q12 = x[0], x[0] + x[1]
                xr0 = self.l1 * np.cos(q1) + self.l2 * np.cos(q12) - self.x00
                xr1 = self.l1 * np.sin(q1) + self.l2 * np.sin(q12) - self.x01
                K = self.Ks
                d0, d1 = xr0 - x[4], xr1 - x[5]
                F0, F1 = K[0] * d0 + K[1] * d1, K[2] * d0 + K[3] * d1
                bad = ~(np.isfinite(x).all(axis=0) & np.isfinite(F0) & np.isfinite(F1))
                bad |= np.maximum(np.abs(x[2]), np.abs(x[3])) > self.max_dq
                bad |= np.maximum(np.hypot(xr0, xr1), np.hypot(x[4], x[5])) > self.max_d
                bad |= np.hypot(F0, F1) > self.max_f
                new = bad & self.alive
                if new.any():
                    self.diverged_at[new] = t
                    self.alive &= ~new
                    if not self.alive.any():
                        break
                Fm0, Fm1 = self._measure(k, F0, F1)
                tau0, tau1 = law(k, t, Fm0, Fm1)
                self._metrics_update(k, t, F0, F1)
                if k < n:
                    self._advance(tau0, tau1)
        return self._results()

    def _results(self) -> list[dict[str, Any]]:
        out = []
        T, n = self.T, self.n
        for j, sc in enumerate(self.scs):
            if not self.alive[j]:
                out.append({"diverged": True, "diverged_at_s": float(self.diverged_at[j])})
                continue
            row: dict[str, Any] = {"diverged": False, "diverged_at_s": None}
            settled = True
            for i, ax in enumerate("xy"):
                tgt = float(self.target[i, j])
                scale = abs(tgt)
                mean = self.m_sum[i, j] / self.m_cnt
                last = int(self.m_last_out[i, j])
                if scale == 0:
                    sse = settle = over = None
                else:
                    sse = 100.0 * abs(float(mean) - tgt) / scale
                    settle = 0.0 if last < 0 else None if last == n else (
                        (last + 1) * T - float(self.start[j]))
                    over = 100.0 * max(0.0, float(self.m_over[i, j])) / scale
                settled &= settle is not None
                row[f"sse_{ax}_pct"] = sse
                row[f"settling_{ax}_s"] = settle
                row[f"overshoot_{ax}_pct"] = over
                row[f"chattering_{ax}_N"] = float(self.m_max[i, j] - self.m_min[i, j])
            row["stability"] = "settled" if settled else "oscillating"
            rel = None
            if self.kind == "sliding":
                Kt = np.array(sc.environment.stiffness.matrix_at((0.0, 0.0)))
                Kh = np.array([self.Kh[m][j] for m in range(4)])
                rel = 100.0 * float(np.linalg.norm(Kh - Kt) / np.linalg.norm(Kt))
            row["stiffness_error_pct"] = rel
            row["sim_time_s"] = n * T
            out.append(row)
        return out


def simulate_batch(scenarios: list[Scenario], duration: float, window: float = 1.0
                   ) -> list[dict[str, Any]]:
    """Metrics of every scenario (``runner.METRIC_COLUMNS`` but wall time), in order.

    Diverged scenarios get only ``diverged`` and ``diverged_at_s`` (the runner recomputes
    them with the scalar core). Scenarios must be ``batchable``.
    """
    groups: dict[tuple[Any, ...], list[int]] = defaultdict(list)
    for i, sc in enumerate(scenarios):
        why = batchable(sc)
        if why:
            raise ValueError(f"scenario {i} cannot be batched: {why}")
        groups[(sc.period, sc.integration_step, sc.controller_type)].append(i)
    results: list[dict[str, Any] | None] = [None] * len(scenarios)
    for idx in groups.values():
        g = _Group([scenarios[i] for i in idx], duration, window)
        for i, r in zip(idx, g.run(), strict=True):
            results[i] = r
    return [r for r in results if r is not None]
