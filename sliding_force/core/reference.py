"""Desired force profiles F_d(t) with analytic Ḟ_d and F̈_d (N, N/s, N/s²); the maths is
kernel/reference.py, the one the headless loop runs.

Before ``start`` every profile holds ``initial``. After it:
- constant / step: ``value``;
- ramp: a quintic smoothstep from ``initial`` to ``value`` over ``ramp_time`` (F̈_d bounded);
- sine: ``value + amplitude·sin(2π f (t − start))``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .kernel import layout
from .kernel import reference as kref
from .mat2 import Vec2
from .signals import Reference

KINDS = layout.REFERENCE_CODES


@dataclass(frozen=True)
class ReferenceProfile:
    kind: str = "step"
    value: Vec2 = (10.0, 10.0)
    initial: Vec2 = (0.0, 0.0)
    start: float = 0.0
    ramp_time: float = 1.0
    amplitude: Vec2 = (0.0, 0.0)
    frequency_hz: float = 0.5

    def __post_init__(self) -> None:
        if self.kind not in KINDS:
            raise ValueError(f"reference kind must be one of {KINDS}, got {self.kind!r}")
        if self.start < 0.0 or self.ramp_time <= 0.0 or self.frequency_hz < 0.0:
            raise ValueError("reference needs start >= 0, ramp_time > 0 and frequency >= 0")
        packed = np.zeros(layout.C_SIZE)
        layout.pack_reference(packed, self)
        object.__setattr__(self, "_packed", packed)

    def final_value(self) -> Vec2:
        """The value the force should settle to (the mean for a sine)."""
        return self.value

    def __call__(self, t: float) -> Reference:
        """F_d, Ḟ_d and F̈_d at model time t (s) (kernel/reference.py)."""
        Fd, dFd, ddFd = kref.reference(self._packed, t)
        return Reference(Fd, dFd, ddFd)
