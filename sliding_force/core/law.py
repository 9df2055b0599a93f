"""The sliding-mode force law (section 3.1, eqs. 4–9 and 14–18), sampled at a fixed period.

Per sample, from the measured joint state and wrist force:

    x_e = x_r − K_s⁻¹ F_s,  ẋ_e = ẋ_r − K_s⁻¹ Ḟ_s                        (eq. 6)
    s   = (Ḟ_s − Ḟ_d) + Λ (F_s − F_d)                                  (eq. 4)
    û   = F_s + C_r ẋ_r + g_r + H_r K_s⁻¹ [F̈_d − Λ(Ḟ_s − Ḟ_d)]
          + H_r H_e⁻¹ (F_s − Ĉ_e ẋ_e − K̂_e x_e)                         (eq. 5, ERRATA 1)
    Qσ  = H_r (N σ + m),  σ = s / (‖s‖ + δ),  m_i = p_i sgn(s_i)         (eqs. 7, 14, 15)
    p   = |H_e⁻¹| (D_c |Ĉ_e ẋ_e| + D_k |K̂_e x_e|)                        (eqs. 16–17, ERRATA 3)
    w   = H_r⁻¹ s + ẋ_r
    K_d ẋ_r = w ẋ_rᵀ[(û − Qσ − F_s − g_r) + G ẋ_r] / (‖w‖² + ε)          (eq. 18, ERRATA 2)
    u   = û − Qσ − K_d ẋ_r,  τ = Jᵀ u                                   (eqs. 9, 3)

Ḟ_s is a causal derivative of the measured force (``derivative.Differentiator``), never the
plant's. Every departure from the printed law is an option here and is explained in
docs/paper_notes.md; ``paper()`` builds the literal settings.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace

from .arm import Arm, CartesianModel
from .derivative import Differentiator
from .estimator import EstimatorParams, StiffnessEstimator
from .mat2 import Mat2, Vec2, inv, mabs, mv, solve

SWITCHING = ("sign", "saturation")
BOUNDS = ("elementwise", "paper")
ABSORPTION = ("squared", "paper", "off")


@dataclass(frozen=True)
class SlidingParams:
    """Gains and model knowledge of the sliding law.

    lam: Λ diagonal (1/s). N: N diagonal (m/s²). G: N·s/m. delta: δ (N/s).
    K_e_hat: initial K̂_e (N/m). C_e_hat: Ĉ_e (N·s/m). D_k, D_c: uncertainty bounds (–).
    H_e: the environment (tool) inertia, known (kg).
    switching: "sign" (eq. 15) or "saturation" (sgn replaced by sat(s_i / phi_i)).
    phi: saturation boundary-layer width per axis (N/s).
    bound: "elementwise" (a true bound, ERRATA 3) or "paper" (|a_1| + |a_2| as printed).
    absorption: "squared" (‖w‖², makes eq. 19 follow), "paper" (‖w‖ as printed) or "off".
    epsilon: regularisation of the absorption term's denominator (units of ‖w‖²).
    force_rate_cutoff_hz: low-pass on the Ḟ_s backward difference (0 = none).
    """

    lam: Vec2 = (1.5, 1.5)
    N: Vec2 = (50.0, 50.0)
    G: Mat2 = (35.0, 0.0, 0.0, 35.0)
    delta: float = 1.0e-3
    K_e_hat: Mat2 = (1.0e4, 0.0, 0.0, 1.0e4)
    C_e_hat: Mat2 = (0.0, 0.0, 0.0, 0.0)
    D_k: Mat2 = (3.0, 0.0, 0.0, 3.0)
    D_c: Mat2 = (0.0, 0.0, 0.0, 0.0)
    H_e: Mat2 = (1.0, 0.0, 0.0, 1.0)
    switching: str = "sign"
    phi: Vec2 = (1.0, 1.0)
    bound: str = "elementwise"
    absorption: str = "squared"
    epsilon: float = 1.0e-9
    force_rate_cutoff_hz: float = 0.0
    estimator: EstimatorParams = field(default_factory=EstimatorParams)

    def __post_init__(self) -> None:
        if min(self.lam) <= 0.0 or min(self.N) < 0.0:
            raise ValueError("Lambda must be > 0 and N >= 0 on both axes")
        if self.delta <= 0.0:
            raise ValueError(f"delta must be > 0, got {self.delta}")
        if self.switching not in SWITCHING:
            raise ValueError(f"switching must be one of {SWITCHING}, got {self.switching!r}")
        if self.bound not in BOUNDS:
            raise ValueError(f"bound must be one of {BOUNDS}, got {self.bound!r}")
        if self.absorption not in ABSORPTION:
            raise ValueError(f"absorption must be one of {ABSORPTION}, got {self.absorption!r}")
        if min(self.phi) <= 0.0 or self.epsilon < 0.0:
            raise ValueError("phi must be > 0 and epsilon >= 0")
        if min(self.D_k + self.D_c) < 0.0:
            raise ValueError("uncertainty bounds D_k and D_c must be >= 0")
        if self.force_rate_cutoff_hz < 0.0:
            raise ValueError("force_rate_cutoff_hz must be >= 0")

    def with_gains(self, **changes: object) -> SlidingParams:
        return replace(self, **changes)


@dataclass(frozen=True)
class Sample:
    """What the controller reads in one period: joint state (rad, rad/s) and force (N)."""

    q: Vec2
    dq: Vec2
    F_s: Vec2


@dataclass(frozen=True)
class Reference:
    """Desired force and its first two derivatives at one instant (N, N/s, N/s²)."""

    F_d: Vec2
    dF_d: Vec2 = (0.0, 0.0)
    ddF_d: Vec2 = (0.0, 0.0)


@dataclass(frozen=True)
class ControlOutput:
    """The effort (N·m) and the internal signals users plot."""

    tau: Vec2
    u: Vec2
    s: Vec2
    F_d: Vec2
    dF_s: Vec2
    x_e: Vec2
    dx_e: Vec2
    K_hat: Mat2
    D_k: Mat2
    estimator_error: Vec2


def environment_state(K_s_inv: Mat2, x_r: Vec2, dx_r: Vec2, F: Vec2, dF: Vec2) -> tuple[Vec2, Vec2]:
    """x_e and ẋ_e from the robot's motion and the sensor (eq. 6)."""
    kf, kdf = mv(K_s_inv, F), mv(K_s_inv, dF)
    return (x_r[0] - kf[0], x_r[1] - kf[1]), (dx_r[0] - kdf[0], dx_r[1] - kdf[1])


def _sgn(v: float) -> float:
    return 0.0 if v == 0.0 else math.copysign(1.0, v)


class SlidingForceController:
    """The sampled law; ``update`` is called once per period T (s) with the newest sample."""

    def __init__(self, arm: Arm, K_s: Mat2, params: SlidingParams, period: float) -> None:
        if period <= 0.0:
            raise ValueError(f"control period must be positive, got {period}")
        self.arm = arm
        self.K_s_inv = inv(K_s)
        self.period = period
        self.params = params
        self._H_e_inv = inv(params.H_e)
        self._abs_H_e_inv = mabs(self._H_e_inv)
        self.force_rate = Differentiator(period, params.force_rate_cutoff_hz)
        self.env_accel = Differentiator(period, params.force_rate_cutoff_hz)
        self.estimator = StiffnessEstimator(
            params.estimator, params.K_e_hat, params.D_k, params.H_e
        )

    def reset(self) -> None:
        self.force_rate.reset()
        self.env_accel.reset()
        self.estimator.reset()

    def set_params(self, params: SlidingParams) -> None:
        """Take new gains at the next sample; the estimator keeps its state."""
        self.params = params
        self._H_e_inv = inv(params.H_e)
        self._abs_H_e_inv = mabs(self._H_e_inv)
        self.estimator.params = params.estimator

    def update(self, t: float, sample: Sample, ref: Reference) -> ControlOutput:
        """One period: read the sample, update Ḟ_s, the estimator and the law; return τ."""
        arm = self.arm
        q, dq, F = sample.q, sample.dq, sample.F_s
        cart = arm.cartesian(q, dq)
        x_r = arm.displacement(q)
        dx_r = mv(cart.J, dq)
        dF = self.force_rate.update(F, t)
        x_e, dx_e = environment_state(self.K_s_inv, x_r, dx_r, F, dF)
        ddx_e = self.env_accel.update(dx_e, t)
        est = self.estimator
        est.update(t, self.period, x_e, ddx_e, F)
        u, s = self.law(cart, dx_r, F, dF, x_e, dx_e, ref, est.K_hat, est.D_k)
        return ControlOutput(
            tau=cart.joint_torque(u), u=u, s=s, F_d=ref.F_d, dF_s=dF, x_e=x_e, dx_e=dx_e,
            K_hat=est.K_hat, D_k=est.D_k, estimator_error=est.error,
        )

    def law(
        self, cart: CartesianModel, dx_r: Vec2, F: Vec2, dF: Vec2, x_e: Vec2, dx_e: Vec2,
        ref: Reference, K_hat: Mat2, D_k: Mat2,
    ) -> tuple[Vec2, Vec2]:
        """The Cartesian force u (N) of eq. 9 and the sliding variable s (N/s), as a pure
        function of the signals (continuous-time callers pass the exact Ḟ_s)."""
        p = self.params
        H_r, g_r = cart.H_r, cart.g_r
        Ksi = self.K_s_inv
        # eq. 4
        eF = (F[0] - ref.F_d[0], F[1] - ref.F_d[1])
        edF = (dF[0] - ref.dF_d[0], dF[1] - ref.dF_d[1])
        lam = p.lam
        s = (edF[0] + lam[0] * eF[0], edF[1] + lam[1] * eF[1])
        # eq. 5 (with F̈_d, ERRATA 1)
        Crdx = mv(cart.C_r, dx_r)
        acc = mv(Ksi, (ref.ddF_d[0] - lam[0] * edF[0], ref.ddF_d[1] - lam[1] * edF[1]))
        cx = mv(p.C_e_hat, dx_e)
        kx = mv(K_hat, x_e)
        env = mv(self._H_e_inv, (F[0] - cx[0] - kx[0], F[1] - cx[1] - kx[1]))
        Ha = mv(H_r, (acc[0] + env[0], acc[1] + env[1]))
        u_hat = (F[0] + Crdx[0] + g_r[0] + Ha[0], F[1] + Crdx[1] + g_r[1] + Ha[1])
        # eqs. 14-17: Qσ = H_r (N σ + m)
        ns = math.hypot(s[0], s[1])
        sig = (s[0] / (ns + p.delta), s[1] / (ns + p.delta))
        pb = self._uncertainty_bound(cx, kx, D_k)
        if p.switching == "sign":
            m = (pb[0] * _sgn(s[0]), pb[1] * _sgn(s[1]))
        else:
            m = (pb[0] * max(-1.0, min(1.0, s[0] / p.phi[0])),
                 pb[1] * max(-1.0, min(1.0, s[1] / p.phi[1])))
        Qs = mv(H_r, (p.N[0] * sig[0] + m[0], p.N[1] * sig[1] + m[1]))
        # eq. 18
        kd = self._absorption(H_r, s, dx_r, u_hat, Qs, F, g_r)
        return (u_hat[0] - Qs[0] - kd[0], u_hat[1] - Qs[1] - kd[1]), s

    def _uncertainty_bound(self, cx: Vec2, kx: Vec2, D_k: Mat2) -> Vec2:
        """p of eq. 16 (m/s²)."""
        p = self.params
        if p.bound == "elementwise":
            dc = mv(p.D_c, (abs(cx[0]), abs(cx[1])))
            dk = mv(D_k, (abs(kx[0]), abs(kx[1])))
            return mv(self._abs_H_e_inv, (dc[0] + dk[0], dc[1] + dk[1]))
        a1 = mv(self._H_e_inv, mv(p.D_c, cx))
        a2 = mv(self._H_e_inv, mv(D_k, kx))
        return (abs(a1[0]) + abs(a2[0]), abs(a1[1]) + abs(a2[1]))

    def _absorption(
        self, H_r: Mat2, s: Vec2, dx_r: Vec2, u_hat: Vec2, Qs: Vec2, F: Vec2, g_r: Vec2
    ) -> Vec2:
        """K_d ẋ_r of eq. 18 (N)."""
        p = self.params
        if p.absorption == "off":
            return (0.0, 0.0)
        Hs = solve(H_r, s)
        w = (Hs[0] + dx_r[0], Hs[1] + dx_r[1])
        Gx = mv(p.G, dx_r)
        b = (u_hat[0] - Qs[0] - F[0] - g_r[0] + Gx[0], u_hat[1] - Qs[1] - F[1] - g_r[1] + Gx[1])
        phi = dx_r[0] * b[0] + dx_r[1] * b[1]
        w2 = w[0] * w[0] + w[1] * w[1]
        den = w2 + p.epsilon if p.absorption == "squared" else math.sqrt(w2) + p.epsilon
        if den == 0.0:
            return (0.0, 0.0)
        return (w[0] * phi / den, w[1] * phi / den)
