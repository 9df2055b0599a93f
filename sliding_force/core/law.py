"""The sliding-mode force law (section 3.1, eqs. 4–9 and 14–18), sampled at a fixed period.

The law per sample (eqs. 6, 4, 5, 7, 14–18, 9 and 3 with ERRATA 1–3) is written out, with
every equation, in the docstring of kernel/law.py, where it is compiled. Ḟ_s is a causal
derivative of the measured force, never the plant's. This module holds the parameters and
the object layer. Every departure from the printed law is an option here and is explained in
docs/paper_notes.md.
"""

from __future__ import annotations

from .arm import CartesianModel
from .controller import SampledController
from .kernel import law as klaw
from .kernel import layout
from .mat2 import Mat2, Vec2
from .params import EstimatorParams, ObserverParams, SlidingParams
from .signals import ControlOutput, Reference, Sample

__all__ = ["ControlOutput", "EstimatorParams", "ObserverParams", "Reference", "Sample",
           "SlidingForceController", "SlidingParams", "environment_state"]

def environment_state(K_s_inv: Mat2, x_r: Vec2, dx_r: Vec2, F: Vec2, dF: Vec2) -> tuple[Vec2, Vec2]:
    """x_e and ẋ_e from the robot's motion and the sensor (eq. 6)."""
    return klaw.environment_state(K_s_inv, x_r[0], x_r[1], dx_r[0], dx_r[1], F[0], F[1],
                                  dF[0], dF[1])


class EstimatorView:
    """Read-only view of the estimator's state inside a controller's state array."""

    def __init__(self, ctrl: SampledController) -> None:
        self._ctrl = ctrl

    @property
    def params(self) -> EstimatorParams:
        return self._ctrl.params.estimator

    @property
    def K_hat(self) -> Mat2:
        return tuple(float(v) for v in self._ctrl.S[layout.S_KHAT:layout.S_KHAT + 4])

    @property
    def D_k(self) -> Mat2:
        return tuple(float(v) for v in self._ctrl.S[layout.S_DK:layout.S_DK + 4])

    @property
    def error(self) -> Vec2:
        return tuple(float(v) for v in self._ctrl.S[layout.S_ERR:layout.S_ERR + 2])


class SlidingForceController(SampledController):
    """The sampled law; ``update`` is called once per period T (s) with the newest sample."""

    kind = "sliding"


    @property
    def estimator(self) -> EstimatorView:
        return EstimatorView(self)

    def law(
        self, cart: CartesianModel, dx_r: Vec2, F: Vec2, dF: Vec2, x_e: Vec2, dx_e: Vec2,
        ref: Reference, K_hat: Mat2, D_k: Mat2,
    ) -> tuple[Vec2, Vec2]:
        """The Cartesian force u (N) of eq. 9 and the sliding variable s (N/s), as a pure
        function of the signals (continuous-time callers pass the exact Ḟ_s)."""
        C = self.C
        return klaw.sliding_law(C, cart.H_r, cart.C_r, cart.g_r, dx_r, F, dF, x_e, dx_e,
                                ref.F_d, ref.dF_d, ref.ddF_d, K_hat, D_k,
                                (C[layout.C_PHI], C[layout.C_PHI + 1]), klaw.model_hei(C))

    def _uncertainty_bound(self, cx: Vec2, kx: Vec2, D_k: Mat2) -> Vec2:
        """p of eq. 16 (m/s²)."""
        return klaw.uncertainty_bound(self.C, cx, kx, D_k, klaw.model_hei(self.C))
