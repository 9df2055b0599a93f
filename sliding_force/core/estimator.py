"""Adaptive stiffness estimator with its uncertainty-bound update (section 3.2, eqs. 21–34).

Valid where the environment has no damping and a constant stiffness. Per sample:

    F̂_s = H_e ẍ_e + K̂_e x_e                      (eq. 25, ẍ_2 read as ẍ_e)
    e   = F̂_s − F_s                               (eq. 24)
    ṗ̂   = −γ Yᵀ(x_e) e                             (eq. 26; K̂_e x_e = Y(x_e) p̂)
    Δ_k = −e x_eᵀ K̂_e⁻¹ / ‖x_e‖²                   (eq. 34, one solution of eq. 33)
    Δ̇_k = −(I + Δ_k) K̂̇_e K̂_e⁻¹                     (eq. 30)
    ḋ_kij = sign(δ_kij) δ̇_kij                      (eq. 32 with the missing dot)

Options (docs/paper_notes.md): ``normalised`` divides the gradient by μ + ‖x_e‖², so that γ
becomes a rate in 1/s instead of a gain in 1/(m² s) (ERRATA 8); ``structure`` chooses
p = (k11, k22) for a diagonal K̂_e or p = (k11, k12, k22) for a symmetric one
(Appendix II); ``start_time`` delays adaptation past the first transient.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from .mat2 import Mat2, Vec2, inv, mm, mv

STRUCTURES = ("diagonal", "symmetric")


@dataclass(frozen=True)
class EstimatorParams:
    """gamma: 1/(m²·s) (plain gradient) or 1/s (normalised); mu: m²; start_time: s."""

    enabled: bool = False
    gamma: float = 100.0
    normalised: bool = False
    mu: float = 1.0e-6
    structure: str = "diagonal"
    start_time: float = 0.0
    bound_update: bool = True
    min_deflection: float = 1.0e-5

    def __post_init__(self) -> None:
        if self.gamma < 0.0:
            raise ValueError(f"gamma must be >= 0, got {self.gamma}")
        if self.mu <= 0.0:
            raise ValueError(f"mu must be > 0, got {self.mu}")
        if self.structure not in STRUCTURES:
            raise ValueError(f"structure must be one of {STRUCTURES}, got {self.structure!r}")
        if self.min_deflection <= 0.0:
            raise ValueError("min_deflection must be > 0")


class StiffnessEstimator:
    """Holds K̂_e (N/m) and D_k and updates them once per control period."""

    def __init__(self, params: EstimatorParams, K_hat0: Mat2, D_k0: Mat2, H_e: Mat2) -> None:
        self.params = params
        self.H_e = H_e
        self.K_hat0, self.D_k0 = K_hat0, D_k0
        self.reset()

    def reset(self) -> None:
        self.K_hat: Mat2 = self.K_hat0
        self.D_k: Mat2 = self.D_k0
        self.error: Vec2 = (0.0, 0.0)
        self.Delta: Mat2 = (0.0, 0.0, 0.0, 0.0)

    def update(self, t: float, period: float, x_e: Vec2, ddx_e: Vec2, F_s: Vec2) -> None:
        """One sample: x_e (m), ẍ_e (m/s²), measured F_s (N), at model time t (s)."""
        p = self.params
        Kh = self.K_hat
        # eqs. 24-25
        a = mv(self.H_e, ddx_e)
        kx = mv(Kh, x_e)
        e = (a[0] + kx[0] - F_s[0], a[1] + kx[1] - F_s[1])
        self.error = e
        if not p.enabled or t < p.start_time:
            return
        g = p.gamma / (p.mu + x_e[0] ** 2 + x_e[1] ** 2) if p.normalised else p.gamma
        x1, x2 = x_e
        # eq. 26: ṗ = −γ Yᵀ e
        if p.structure == "diagonal":
            dK: Mat2 = (-g * x1 * e[0], 0.0, 0.0, -g * x2 * e[1])
        else:
            dk12 = -g * (x2 * e[0] + x1 * e[1])
            dK = (-g * x1 * e[0], dk12, dk12, -g * x2 * e[1])
        if p.bound_update:
            self._update_bounds(period, x_e, e, Kh, dK)
        self.K_hat = tuple(k + period * d for k, d in zip(Kh, dK, strict=True))  # type: ignore[assignment]

    def _update_bounds(self, T: float, x_e: Vec2, e: Vec2, Kh: Mat2, dK: Mat2) -> None:
        """Eqs. 30, 32 and 34. For a diagonal K̂_e the solution of eq. 33 is taken diagonal
        too, δ_ii = −e_i / (k̂_ii x_ei), per axis where |x_ei| is large enough."""
        xmin = self.params.min_deflection
        if self.params.structure == "diagonal":
            D = list(self.D_k)
            Delta = list(self.Delta)
            for i, j in ((0, 0), (1, 3)):
                if abs(x_e[i]) < xmin or Kh[j] == 0.0:
                    continue
                dl = -e[i] / (Kh[j] * x_e[i])
                ddl = -(1.0 + dl) * dK[j] / Kh[j]
                D[j] = max(0.0, D[j] + T * math.copysign(1.0, dl) * ddl)
                Delta[j] = dl
            self.D_k = tuple(D)  # type: ignore[assignment]
            self.Delta = tuple(Delta)  # type: ignore[assignment]
            return
        n2 = x_e[0] ** 2 + x_e[1] ** 2
        if n2 < xmin**2:
            return  # eq. 34 is singular at x_e = 0: hold the bounds
        Ki = inv(Kh)
        # eq. 34: Δ = −(e x_eᵀ / ‖x_e‖²) K̂⁻¹
        exT = (e[0] * x_e[0] / n2, e[0] * x_e[1] / n2, e[1] * x_e[0] / n2, e[1] * x_e[1] / n2)
        P = mm(exT, Ki)
        Delta = (-P[0], -P[1], -P[2], -P[3])
        # eq. 30: Δ̇ = −(I + Δ) K̂̇ K̂⁻¹
        M = mm((1.0 + Delta[0], Delta[1], Delta[2], 1.0 + Delta[3]), mm(dK, Ki))
        dDelta = (-M[0], -M[1], -M[2], -M[3])
        # eq. 32: ḋ = sign(δ) δ̇, bounds kept >= 0
        self.D_k = tuple(
            max(0.0, d + T * math.copysign(1.0, dl) * ddl) if dl != 0.0 else d
            for d, dl, ddl in zip(self.D_k, Delta, dDelta, strict=True)
        )  # type: ignore[assignment]
        self.Delta = Delta
