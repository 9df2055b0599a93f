"""Causal derivative of a sampled 2-vector: backward difference, optionally low-passed.

Used for Ḟ_s (the law needs the force rate, and only the measured force is available) and
for ẍ_e in the estimator. With ``cutoff_hz = 0`` the raw backward difference
(y_k − y_{k−1}) / (t_k − t_{k−1}) is returned; otherwise it passes a first-order low-pass
y_f ← y_f + α (raw − y_f), α = 1 − exp(−2π f_c T). The times are the samples' model times
(their stamps), so a lost sample gives the right slope over two periods instead of twice
the slope; without times, one period T is assumed.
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
        self._last_t: float | None = None
        self._rate: Vec2 = (0.0, 0.0)

    def reset(self) -> None:
        self._last = None
        self._last_t = None
        self._rate = (0.0, 0.0)

    def update(self, y: Vec2, t: float | None = None) -> Vec2:
        """Feed the next sample (taken at model time ``t`` s, if given); return dy/dt."""
        if self._last is not None:
            a = self.alpha
            T = self.period
            if t is not None and self._last_t is not None:
                gap = t - self._last_t
                if gap > 1.5 * T:  # samples were lost: the slope over the whole gap
                    T = gap
            raw = ((y[0] - self._last[0]) / T, (y[1] - self._last[1]) / T)
            r = self._rate
            self._rate = (r[0] + a * (raw[0] - r[0]), r[1] + a * (raw[1] - r[1]))
        self._last = y
        self._last_t = t
        return self._rate
