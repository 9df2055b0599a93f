"""Desired force signals: F_d(t), Ḟ_d and F̈_d (N, N/s, N/s²) of a ``ReferenceProfile``
(core/params.py); the maths is kernel/reference.py, the one the headless loop runs.

Before ``start`` every profile holds ``initial``. After it:
- constant / step: ``value``;
- ramp: a quintic smoothstep from ``initial`` to ``value`` over ``ramp_time`` (F̈_d bounded);
- sine: ``value + amplitude·sin(2π f (t − start))``.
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


class ReferenceSignal:
    """A profile packed once and evaluated at any model time: ``ReferenceSignal(p)(t)``."""

    def __init__(self, profile: ReferenceProfile) -> None:
        self.profile = profile
        self.C = np.zeros(layout.C_SIZE)
        pack_reference(self.C, profile)

    def __call__(self, t: float) -> Reference:
        """F_d, Ḟ_d and F̈_d at model time t (s)."""
        Fd, dFd, ddFd = kref.reference(self.C, t)
        return Reference(Fd, dFd, ddFd)
