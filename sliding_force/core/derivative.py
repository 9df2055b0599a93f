"""Causal derivative of a sampled 2-vector: backward difference, optionally low-passed.

Used for Ḟ_s (the law needs the force rate, and only the measured force is available) and
for ẍ_e in the estimator. With ``cutoff_hz = 0`` the raw backward difference
(y_k − y_{k−1}) / T is returned; otherwise it passes a first-order low-pass
y_f ← y_f + α (raw − y_f), α = 1 − exp(−2π f_c T).
"""

from __future__ import annotations

import math

from .mat2 import Vec2


class Differentiator:
    def __init__(self, period: float, cutoff_hz: float = 0.0) -> None:
        if period <= 0.0:
            raise ValueError(f"period must be positive, got {period}")
        if cutoff_hz < 0.0:
            raise ValueError(f"cutoff must be >= 0 Hz, got {cutoff_hz}")
        self.period = period
        wc_T = 2.0 * math.pi * cutoff_hz * period
        self.alpha = 1.0 if cutoff_hz == 0.0 else 1.0 - math.exp(-wc_T)
        self._last: Vec2 | None = None
        self._rate: Vec2 = (0.0, 0.0)

    def reset(self) -> None:
        self._last = None
        self._rate = (0.0, 0.0)

    def update(self, y: Vec2) -> Vec2:
        """Feed the sample taken one period after the previous one; return dy/dt."""
        if self._last is not None:
            T, a = self.period, self.alpha
            raw = ((y[0] - self._last[0]) / T, (y[1] - self._last[1]) / T)
            r = self._rate
            self._rate = (r[0] + a * (raw[0] - r[0]), r[1] + a * (raw[1] - r[1]))
        self._last = y
        return self._rate
