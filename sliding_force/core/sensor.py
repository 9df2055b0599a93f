"""Wrist force sensor: F_s = K_s (x_r − x_e), K_s = Rᵀ K_so R (eq. 1, Appendix I).

Optional imperfections, all off by default: seeded white noise (N, standard deviation),
a constant bias (N) and quantisation (N per count). They act on the measurement only,
never on the force the plant feels.
"""

from __future__ import annotations

import random
from dataclasses import dataclass

from .mat2 import Mat2, Vec2, inv, mm, mv, rotation, transpose


@dataclass(frozen=True)
class SensorParams:
    """k_so: diagonal stiffness in the sensor frame (N/m); angle: sensor frame rotation (rad)."""

    k_so: Vec2 = (1.0e4, 1.0e4)
    angle: float = 0.0
    noise_std: float = 0.0
    bias: Vec2 = (0.0, 0.0)
    quantum: float = 0.0
    seed: int = 0

    def __post_init__(self) -> None:
        if min(self.k_so) <= 0.0:
            raise ValueError(f"sensor stiffness must be positive, got {self.k_so}")
        if self.noise_std < 0.0 or self.quantum < 0.0:
            raise ValueError("sensor noise_std and quantum must be >= 0")


class Sensor:
    """The sensor's stiffness (used by the plant) and its measurement model."""

    def __init__(self, params: SensorParams) -> None:
        self.params = params
        R = rotation(params.angle)
        K_so = (params.k_so[0], 0.0, 0.0, params.k_so[1])
        self.K_s: Mat2 = mm(transpose(R), mm(K_so, R))
        self.K_s_inv: Mat2 = inv(self.K_s)
        self._rng = random.Random(params.seed)
        self._ideal = params.noise_std == 0.0 and params.quantum == 0.0 and params.bias == (0, 0)

    def force(self, x_r: Vec2, x_e: Vec2) -> Vec2:
        """The true transmitted force K_s (x_r − x_e), N."""
        return mv(self.K_s, (x_r[0] - x_e[0], x_r[1] - x_e[1]))

    def measure(self, true_force: Vec2) -> Vec2:
        """What the sensor reports for a true force, N."""
        if self._ideal:
            return true_force
        p = self.params
        f = [true_force[i] + p.bias[i] for i in range(2)]
        if p.noise_std > 0.0:
            f = [fi + self._rng.gauss(0.0, p.noise_std) for fi in f]
        if p.quantum > 0.0:
            f = [p.quantum * round(fi / p.quantum) for fi in f]
        return (f[0], f[1])
