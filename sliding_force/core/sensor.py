"""Wrist force sensor: F_s = K_s (x_r − x_e), K_s = Rᵀ K_so R (eq. 1, Appendix I).

Optional imperfections, all off by default: seeded white noise (N, standard deviation),
a constant bias (N), quantisation (N per count) and a transport delay of whole periods
(applied with the fault stage, kernel/faults.py). They act on the measurement only, never on
the force the plant feels.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .kernel import layout
from .kernel import sensor as kernel_sensor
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
    delay_periods: int = 0

    def __post_init__(self) -> None:
        if min(self.k_so) <= 0.0:
            raise ValueError(f"sensor stiffness must be positive, got {self.k_so}")
        if self.noise_std < 0.0 or self.quantum < 0.0:
            raise ValueError("sensor noise_std and quantum must be >= 0")
        if self.delay_periods < 0:
            raise ValueError("sensor delay_periods must be >= 0")


def sensor_stiffness(params: SensorParams) -> Mat2:
    """K_s = Rᵀ K_so R (N/m), Appendix I."""
    R = rotation(params.angle)
    K_so = (params.k_so[0], 0.0, 0.0, params.k_so[1])
    return mm(transpose(R), mm(K_so, R))


class Sensor:
    """The sensor's stiffness (used by the plant) and its measurement model
    (kernel/sensor.py: the noise of sample k depends only on the seed and k)."""

    def __init__(self, params: SensorParams) -> None:
        self.params = params
        self.K_s: Mat2 = sensor_stiffness(params)
        self.K_s_inv: Mat2 = inv(self.K_s)
        self._P = np.zeros(layout.P_SIZE)
        self._P[layout.P_NOISE], self._P[layout.P_QUANTUM] = params.noise_std, params.quantum
        self._P[layout.P_BIAS:layout.P_BIAS + 2] = params.bias
        self._P[layout.P_SEED] = params.seed

    def force(self, x_r: Vec2, x_e: Vec2) -> Vec2:
        """The true transmitted force K_s (x_r − x_e), N."""
        return mv(self.K_s, (x_r[0] - x_e[0], x_r[1] - x_e[1]))

    def measure(self, true_force: Vec2, k: int) -> Vec2:
        """What the sensor reports at sample k for a true force, N."""
        return kernel_sensor.measure(self._P, k, true_force[0], true_force[1])
