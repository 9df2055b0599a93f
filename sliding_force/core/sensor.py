"""Wrist force sensor: F_s = K_s (x_r − x_e), K_s = Rᵀ K_so R (eq. 1, Appendix I).

Optional imperfections, all off by default: seeded white noise (N, standard deviation),
a constant bias (N), quantisation (N per count) and a transport delay of whole periods
(applied with the fault stage, kernel/faults.py). They act on the measurement only, never on
the force the plant feels.
"""

from __future__ import annotations

import numpy as np

from .kernel import layout
from .kernel import sensor as kernel_sensor
from .mat2 import Mat2, Vec2, inv, mv
from .pack import pack_sensor
from .params import SensorParams, sensor_stiffness

__all__ = ["Sensor", "SensorParams", "sensor_stiffness"]




class Sensor:
    """The sensor's stiffness (used by the plant) and its measurement model
    (kernel/sensor.py: the noise of sample k depends only on the seed and k)."""

    def __init__(self, params: SensorParams) -> None:
        self.params = params
        self.K_s: Mat2 = sensor_stiffness(params)
        self.K_s_inv: Mat2 = inv(self.K_s)
        self._P = np.zeros(layout.P_SIZE)
        pack_sensor(self._P, params)

    def force(self, x_r: Vec2, x_e: Vec2) -> Vec2:
        """The true transmitted force K_s (x_r − x_e), N."""
        return mv(self.K_s, (x_r[0] - x_e[0], x_r[1] - x_e[1]))

    def measure(self, true_force: Vec2, k: int) -> Vec2:
        """What the sensor reports at sample k for a true force, N."""
        return kernel_sensor.measure(self._P, k, true_force[0], true_force[1])
