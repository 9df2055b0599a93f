"""Desired force signals: F_d(t), Ḟ_d and F̈_d (N, N/s, N/s²) of a ``ReferenceProfile``
(core/params.py describes the kinds); the maths is kernel/reference.py, the one the
headless loop runs.

A live change of the profile (``ReferenceSignal.change``, the controller node's
``reference.*`` parameters) crosses over from the old signal to the new one in the new
profile's ``blend_time`` by the quintic smoothstep σ(t):

    F = (1 − σ) F_old + σ F_new,  Ḟ = … + σ̇ (F_new − F_old),
    F̈ = … + 2 σ̇ (Ḟ_new − Ḟ_old) + σ̈ (F_new − F_old)

so F_d, Ḟ_d and F̈_d stay continuous (eqs. 4–5 use all three); a step kind switches at once.
"""

from __future__ import annotations

import numpy as np

from .kernel import layout
from .kernel import reference as kref
from .pack import pack_reference
from .params import ReferenceProfile
from .signals import Reference

__all__ = ["KINDS", "ReferenceProfile", "ReferenceSignal"]

KINDS = layout.REFERENCE_KINDS
PRUNE_MARGIN_S = 1.0


class ReferenceSignal:
    """A profile packed once and evaluated at any model time: ``ReferenceSignal(p)(t)``."""

    def __init__(self, profile: ReferenceProfile) -> None:
        self.profile = profile
        self.C = np.zeros(layout.C_SIZE)
        pack_reference(self.C, profile)
        self._old: ReferenceSignal | None = None  # the signal being left, while crossing
        self._t0, self._T = 0.0, 0.0

    def change(self, profile: ReferenceProfile, t: float) -> ReferenceSignal:
        """The signal of ``profile`` from model time t (s), crossed over from this one in
        ``profile.blend_time`` (a step kind: at once). Returns the new signal."""
        new = ReferenceSignal(profile)
        if profile.kind != "step" and profile.blend_time > 0.0:
            new._old, new._t0, new._T = self, t, profile.blend_time
        # a crossing that ended a while ago needs its old signal no more (the margin covers
        # evaluations a prediction lead ahead of, or behind, the sample)
        s = self
        while s._old is not None:
            if t > s._t0 + s._T + PRUNE_MARGIN_S:
                s._old = None
                break
            s = s._old
        return new

    @property
    def crossing(self) -> bool:
        return self._old is not None

    def __call__(self, t: float) -> Reference:
        """F_d, Ḟ_d and F̈_d at model time t (s)."""
        F, dF, ddF = kref.reference(self.C, t)
        old = self._old
        if old is None or t >= self._t0 + self._T:
            return Reference(F, dF, ddF)
        o = old(t)
        if t <= self._t0:
            return o
        s, ds, dds = kref.smoothstep((t - self._t0) / self._T, self._T)
        x, y = (kref.crossed(o.F_d[i], o.dF_d[i], o.ddF_d[i], F[i], dF[i], ddF[i], s, ds, dds)
                for i in range(2))
        return Reference((x[0], y[0]), (x[1], y[1]), (x[2], y[2]))
