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

import numpy as np

from .kernel import law as klaw
from .kernel import layout
from .mat2 import Mat2, Vec2
from .pack import pack_estimator
from .params import EstimatorParams

__all__ = ["EstimatorParams", "StiffnessEstimator"]



class StiffnessEstimator:
    """Holds K̂_e (N/m) and D_k and updates them once per control period (kernel/law.py's
    ``estimator_update``, the same code the controllers run)."""

    def __init__(self, params: EstimatorParams, K_hat0: Mat2, D_k0: Mat2, H_e: Mat2) -> None:
        self.H_e = H_e
        self.K_hat0, self.D_k0 = K_hat0, D_k0
        self.C = np.zeros(layout.C_SIZE)
        self.params = params
        self.reset()

    @property
    def params(self) -> EstimatorParams:
        return self._params

    @params.setter
    def params(self, p: EstimatorParams) -> None:
        self._params = p
        self.C[layout.C_HE:layout.C_HE + 4] = self.H_e
        pack_estimator(self.C, p, self.C[layout.PERIOD])

    def reset(self) -> None:
        self.S = np.zeros(layout.S_SIZE)
        self.S[layout.S_KHAT:layout.S_KHAT + 4] = self.K_hat0
        self.S[layout.S_DK:layout.S_DK + 4] = self.D_k0

    def _get(self, i: int, n: int) -> tuple[float, ...]:
        return tuple(float(v) for v in self.S[i:i + n])

    @property
    def K_hat(self) -> Mat2:
        return self._get(layout.S_KHAT, 4)  # type: ignore[return-value]

    @property
    def D_k(self) -> Mat2:
        return self._get(layout.S_DK, 4)  # type: ignore[return-value]

    @property
    def Delta(self) -> Mat2:
        return self._get(layout.S_DELTA, 4)  # type: ignore[return-value]

    @property
    def error(self) -> Vec2:
        return self._get(layout.S_ERR, 2)  # type: ignore[return-value]

    def update(self, t: float, period: float, x_e: Vec2, ddx_e: Vec2, F_s: Vec2) -> None:
        """One sample: x_e (m), ẍ_e (m/s²), measured F_s (N), at model time t (s)."""
        self.C[layout.PERIOD] = period
        klaw.estimator_update(self.C, self.S, t, x_e, ddx_e, F_s)
