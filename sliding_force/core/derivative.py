"""Causal derivative of a sampled 2-vector: backward difference, optionally low-passed.

Used for Ḟ_s (the law needs the force rate, and only the measured force is available) and
for ẍ_e in the estimator; the maths is kernel/law.py's ``differentiate``. With
``cutoff_hz = 0`` the raw backward difference (y_k − y_{k−1}) / (t_k − t_{k−1}) is returned;
otherwise it passes a first-order low-pass y_f ← y_f + α (raw − y_f), α = 1 − exp(−2π f_c T).
The times are the samples' model times (their stamps), so a lost sample gives the right slope
over two periods instead of twice the slope; without times, one period T is assumed.
"""

from __future__ import annotations

import math

import numpy as np

from .kernel import law as klaw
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
        self.reset()

    def reset(self) -> None:
        self._s = np.zeros(6)

    def update(self, y: Vec2, t: float | None = None) -> Vec2:
        """Feed the next sample (taken at model time ``t`` s, if given); return dy/dt."""
        if t is None:
            t = self._s[2] + self.period
        return klaw.differentiate(self._s, 0, y[0], y[1], t, self.period, self.alpha)
