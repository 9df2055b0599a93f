"""The sliding-mode force law (section 3.1, eqs. 4–9 and 14–18), sampled at a fixed period.

The law per sample (eqs. 6, 4, 5, 7, 14–18, 9 and 3 with ERRATA 1–3) is written out, with
every equation, in the docstring of kernel/law.py, where it is compiled. Ḟ_s is a causal
derivative of the measured force, never the plant's. This module holds the parameters and
the object layer. Every departure from the printed law is an option here and is explained in
docs/paper_notes.md.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from .arm import CartesianModel
from .controller import SampledController
from .estimator import EstimatorParams
from .kernel import law as klaw
from .kernel import layout
from .mat2 import Mat2, Vec2
from .signals import ControlOutput, Reference, Sample

__all__ = ["ControlOutput", "ObserverParams", "Reference", "Sample", "SlidingForceController",
           "SlidingParams", "environment_state"]

SWITCHING = ("sign", "saturation")
BOUNDS = ("elementwise", "paper")
ABSORPTION = ("squared", "paper", "off")


@dataclass(frozen=True)
class ObserverParams:
    """The real-sensor front end (kernel/observer.py): force_noise N, force_drift N²/s,
    accel_noise m²/s³, delay_periods (prediction horizon), damping N·s/m (injected)."""

    enabled: bool = False
    force_noise: float = 0.05
    force_drift: float = 1.0e-4
    accel_noise: float = 0.0
    delay_periods: int = 0
    damping: float = 0.0

    def __post_init__(self) -> None:
        if self.force_noise <= 0.0 or min(self.force_drift, self.accel_noise,
                                          self.damping) < 0.0:
            raise ValueError("observer: force_noise must be > 0; drift, noise, damping >= 0")
        if not 0 <= self.delay_periods < layout.UH_ROWS:
            raise ValueError(f"observer.delay_periods must be in [0, {layout.UH_ROWS - 1}]")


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
    phi_rate: 1/s; > 0 widens φ to K_s p / phi_rate (the robust term's slope cap).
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
    phi_rate: float = 0.0
    estimator: EstimatorParams = field(default_factory=EstimatorParams)
    observer: ObserverParams = field(default_factory=ObserverParams)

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
        if self.force_rate_cutoff_hz < 0.0 or self.phi_rate < 0.0:
            raise ValueError("force_rate_cutoff_hz and phi_rate must be >= 0")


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

    def pack(self, C: Any, params: SlidingParams) -> None:
        layout.pack_sliding(C, params, C[layout.PERIOD])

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
                                (C[layout.C_PHI], C[layout.C_PHI + 1]))

    def _uncertainty_bound(self, cx: Vec2, kx: Vec2, D_k: Mat2) -> Vec2:
        """p of eq. 16 (m/s²)."""
        return klaw.uncertainty_bound(self.C, cx, kx, D_k)
