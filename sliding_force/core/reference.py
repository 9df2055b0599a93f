"""Desired force profiles F_d(t) with analytic Ḟ_d and F̈_d (N, N/s, N/s²).

Before ``start`` every profile holds ``initial``. After it:
- constant / step: ``value``;
- ramp: a quintic smoothstep from ``initial`` to ``value`` over ``ramp_time`` (F̈_d bounded);
- sine: ``value + amplitude·sin(2π f (t − start))``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from .law import Reference
from .mat2 import Vec2

KINDS = ("constant", "step", "ramp", "sine")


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

    def final_value(self) -> Vec2:
        """The value the force should settle to (the mean for a sine)."""
        return self.value

    def __call__(self, t: float) -> Reference:
        if t < self.start:
            return Reference(self.initial)
        tau = t - self.start
        if self.kind in ("constant", "step"):
            return Reference(self.value)
        if self.kind == "ramp":
            T = self.ramp_time
            if tau >= T:
                return Reference(self.value)
            r = tau / T
            sm = r * r * r * (10.0 - 15.0 * r + 6.0 * r * r)
            dsm = 30.0 * r * r * (1.0 - r) ** 2 / T
            ddsm = 60.0 * r * (1.0 - r) * (1.0 - 2.0 * r) / (T * T)
            d = (self.value[0] - self.initial[0], self.value[1] - self.initial[1])
            return Reference(
                (self.initial[0] + sm * d[0], self.initial[1] + sm * d[1]),
                (dsm * d[0], dsm * d[1]),
                (ddsm * d[0], ddsm * d[1]),
            )
        w = 2.0 * math.pi * self.frequency_hz
        sn, cs = math.sin(w * tau), math.cos(w * tau)
        a = self.amplitude
        return Reference(
            (self.value[0] + a[0] * sn, self.value[1] + a[1] * sn),
            (a[0] * w * cs, a[1] * w * cs),
            (-a[0] * w * w * sn, -a[1] * w * w * sn),
        )
