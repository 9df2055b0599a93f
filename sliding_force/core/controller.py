"""The object layer over the compiled controllers (kernel/law.py): what the nodes and tests hold.

A :class:`SampledController` owns the kernel's parameter array ``C`` and state array ``S``;
``update`` runs one ``controller_step`` (derivatives, estimator, the selected law and the
effort limits) and returns a :class:`~sliding_force.core.law.ControlOutput`. The sliding law
and the two baselines are subclasses that only say how their parameters are packed.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from .kernel import law as klaw
from .kernel import layout
from .mat2 import Mat2
from .pack import controller_state, pack_law, pack_safety, pack_shared
from .params import SafetyParams
from .signals import ControlOutput, Reference, Sample


def _pair(S: np.ndarray, i: int) -> tuple[float, float]:
    return (float(S[i]), float(S[i + 1]))


def _quad(S: np.ndarray, i: int) -> Mat2:
    return (float(S[i]), float(S[i + 1]), float(S[i + 2]), float(S[i + 3]))


class SampledController:
    """One controller of ``layout.CONTROLLER_TYPES``; ``update`` once per period T (s)."""

    kind = "sliding"

    def __init__(self, arm: Any, K_s: Mat2, params: Any, period: float,
                 C: np.ndarray | None = None) -> None:
        if period <= 0.0:
            raise ValueError(f"control period must be positive, got {period}")
        self.arm = arm
        self.period = period
        self.params = params
        if C is None:
            C = np.zeros(layout.C_SIZE)
            pack_shared(C, arm.params, K_s, period)
            C[layout.C_TYPE] = layout.CONTROLLER_TYPES.index(self.kind)
            pack_safety(C, SafetyParams())
            self.pack(C, params)
        self.C = C
        self.S = controller_state(C)

    def pack(self, C: np.ndarray, params: Any) -> None:
        """Write ``params`` into the law's slots of C (core/pack.py)."""
        pack_law(C, self.kind, params)

    @property
    def lead_time(self) -> float:
        """How far past its sample's time (s) the reference of a step is taken: the loop
        delay the law predicts across (observer.delay_periods), else 0."""
        return klaw.lead_periods(self.C) * self.period

    def reset(self) -> None:
        self.S = controller_state(self.C)

    def set_params(self, params: Any) -> None:
        """New gains from the next sample; the law's state (estimates, integrals) is kept."""
        if type(params) is not type(self.params):
            raise TypeError(f"{type(self).__name__}.set_params needs "
                            f"{type(self.params).__name__}, got {type(params).__name__} "
                            "(use Scenario.law_params)")
        self.params = params
        self.pack(self.C, params)

    def update(self, t: float, sample: Sample, ref: Reference) -> ControlOutput:
        """One period: the sample taken at model time t (s) in, the effort (N·m) out."""
        q, dq, F = sample.q, sample.dq, sample.F_s
        klaw.controller_step(self.C, self.S, t, q[0], q[1], dq[0], dq[1], F[0], F[1],
                             ref.F_d, ref.dF_d, ref.ddF_d)
        return self.output()

    def output(self) -> ControlOutput:
        """The signals of the last step."""
        S = self.S
        sliding = self.kind == "sliding"
        zero4: Mat2 = (0.0, 0.0, 0.0, 0.0)
        return ControlOutput(
            tau=_pair(S, layout.S_TAU), u=_pair(S, layout.S_U), s=_pair(S, layout.S_S),
            F_d=_pair(S, layout.S_FD), dF_s=_pair(S, layout.S_DF), x_e=_pair(S, layout.S_XE),
            dx_e=_pair(S, layout.S_DXE),
            K_hat=_quad(S, layout.S_KHAT) if sliding else zero4,
            D_k=_quad(S, layout.S_DK) if sliding else zero4,
            estimator_error=_pair(S, layout.S_ERR) if sliding else (0.0, 0.0),
            task=(float(S[layout.S_PHASE]), float(S[layout.S_LOSSES])),
        )

    @property
    def phase(self) -> str:
        """The task's phase (layout.PHASES: "force" without approach.enabled)."""
        return layout.PHASES[int(self.S[layout.S_PHASE])]

    @property
    def located_surface(self) -> tuple[float, float]:
        """Where the task located the surface at its last contact (m per axis from the
        tool's start; kernel/task.py, locate_surface)."""
        return _pair(self.S, layout.S_CONTACT_X)

    def release_refused(self) -> str | None:
        """Why :meth:`release` would do nothing (the task has no approach: the law runs
        from the first sample, in contact, as the paper's examples), or None."""
        if self.C[layout.C_AP_EN] == 0.0:
            return "approach.enabled is false: there is no task to release"
        return None

    def release(self) -> None:
        """Ask the task to let go (kernel/task.py): in contact, the next sample starts the
        retract; asked during the approach, the retract starts at the contact."""
        if self.release_refused() is None:
            self.S[layout.S_RELEASE] = 1.0

    def hold(self, tau: tuple[float, float]) -> None:
        """Tell the rate limit what was sent outside ``update`` (a safe effort)."""
        self.S[layout.S_LAST_TAU:layout.S_LAST_TAU + 2] = tau

    def set_safety(self, params: SafetyParams) -> None:
        pack_safety(self.C, params)
