"""Fault injection on the plant's sensor output and environment (issue 5, docs/reliability.md).

Pure: no rclpy; the decisions are compiled (kernel/faults.py) and the headless loop makes
the same ones. :class:`FaultInjector` decides, per sample k (model time t = k·T), what the
plant publishes on its sensor topics (joint states and wrench together):

- **dropout** over [start, start + duration): nothing is published (sensor silent);
- **noise burst** over [start, start + duration): extra seeded Gaussian noise, std σ (N),
  added to the measured wrench (after the sensor model);
- **delay** over [start, start + duration): the sample published at k is sample k − d
  (a FIFO of d samples, stamped with its own acquisition time); while the FIFO fills nothing
  is published; when the delay ends or shrinks, the queued older samples are discarded;
- **NaN samples**: the wrench of ``nan_count`` samples, ``nan_spacing`` periods apart from
  ``nan_time`` on, is replaced by (NaN, NaN);
- **stiffness step**: from ``stiffness_step_time`` on, the environment's stiffness is
  scaled by ``stiffness_step_factor`` (:func:`scale_environment`, passivity-checked).

Every fault is off while its start time is negative (the default, -1). An interval
[start, start + duration) holds the samples k with start ≤ k·T < start + duration
(comparisons on sample indices, so 0.1 s at 1 kHz is exactly 100 samples). Dropout acts on
what leaves the FIFO, so no sensor message is ever published inside a dropout window.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .environment import scale_environment
from .kernel import faults as kfaults
from .kernel import layout
from .mat2 import Vec2
from .pack import fifo as empty_fifo
from .pack import first_sample, pack_faults
from .params import FaultParams

__all__ = ["FaultInjector", "FaultParams", "SensorOutput", "first_sample", "scale_environment"]



@dataclass(frozen=True)
class SensorOutput:
    """What the plant publishes at one sample: the data of sample ``k`` (joint payload
    (q1, q2, q̇1, q̇2, τ1, τ2) as given to :meth:`FaultInjector.apply`, wrench in N)."""

    k: int
    joint: tuple[float, ...]
    wrench: Vec2


class FaultInjector:
    """Per-sample decisions over the compiled fault stage (kernel/faults.py): keeps the
    delay FIFO and the counters. ``sensor_delay`` (periods) is the sensor's own transport
    delay (sensor.delay_periods), applied through the same FIFO.

    Call :meth:`apply` once per sample, in order. ``events`` of each call name the faults
    that started or ended at that sample (for the plant's log).
    """

    NAMES = ("dropout", "noise", "delay", "nan", "stiffness")

    def __init__(self, params: FaultParams, rate: float, sensor_delay: int = 0) -> None:
        self.rate = rate
        self.P = np.zeros(layout.P_SIZE)
        self.P[layout.P_SDELAY] = sensor_delay
        self.FS = np.zeros(layout.FS_SIZE)
        self.fifo = np.zeros((0, layout.FIFO_COLS))
        self._sample = np.zeros(layout.FIFO_COLS)
        self._out = np.zeros(layout.FIFO_COLS)
        self._active = dict.fromkeys(self.NAMES, False)
        self.set_params(params)

    def set_params(self, params: FaultParams) -> None:
        """New settings from the next sample on; the FIFO is kept (trimmed at the next sample
        if the delay shrank, grown in order if it needs more room)."""
        self.params = params
        pack_faults(self.P, params, self.rate)
        grown = empty_fifo(self.P)
        if len(grown) > len(self.fifo):
            head, count = int(self.FS[layout.FS_HEAD]), int(self.FS[layout.FS_COUNT])
            rows = [self.fifo[(head + i) % len(self.fifo)] for i in range(count)]
            for i, r in enumerate(rows):
                grown[i] = r
            self.fifo = grown
            self.FS[layout.FS_HEAD] = 0

    @property
    def counts(self) -> dict[str, int]:
        return {name: int(self.FS[i]) for i, name in
                enumerate(layout.FAULT_COUNTERS, start=layout.FS_SUPPRESSED)}

    # -- schedule ----------------------------------------------------------------------
    def dropout(self, k: int) -> bool:
        return kfaults.dropout(self.P, k)

    def noise(self, k: int) -> bool:
        return kfaults.noise_burst(self.P, k)

    def delay(self, k: int) -> int:
        """Delay (periods) of the sensor output at sample k (sensor's own included)."""
        return kfaults.delay(self.P, k)

    def nan(self, k: int) -> bool:
        return kfaults.nan_sample(self.P, k)

    def stiffness_factor(self, k: int) -> float:
        """Factor on K_e over the period [t_k, t_k+1] (1.0 before the step or when off)."""
        return kfaults.stiffness_factor(self.P, k)

    # -- one sample --------------------------------------------------------------------
    def apply(self, k: int, joint: tuple[float, ...], wrench: Vec2
              ) -> tuple[SensorOutput | None, list[str]]:
        """(what to publish at sample k or None, log lines of faults starting/ending)."""
        row = self._sample
        row[layout.FIFO_JOINT:layout.FIFO_F] = joint
        row[layout.FIFO_F], row[layout.FIFO_F + 1] = wrench
        got = kfaults.apply(self.P, self.FS, self.fifo, k, row, self._out)
        out = None
        if got:
            o = self._out.tolist()
            out = SensorOutput(int(o[layout.FIFO_K]), tuple(o[layout.FIFO_JOINT:layout.FIFO_F]),
                               (o[layout.FIFO_F], o[layout.FIFO_F + 1]))
        P = self.P
        now = {"dropout": self.dropout(k), "noise": self.noise(k),
               "delay": kfaults.within(k, P[layout.P_DL_K0], P[layout.P_DL_K1])
               and P[layout.P_DL_N] > 0,
               "nan": kfaults.nan_window(P, k), "stiffness": self.stiffness_factor(k) != 1.0}
        events = [self._event(name, on, k) for name, on in now.items()
                  if on != self._active[name]]
        self._active = now
        return out, events

    def _event(self, name: str, on: bool, k: int) -> str:
        p, t = self.params, k / self.rate
        if not on:
            return f"fault {name} ended at t={t:.4f} s"
        end = first_sample(p.dropout_start + p.dropout_duration, self.rate) / self.rate
        detail = {
            "dropout": f"no joint state / wrench published until t={end:.4f} s",
            "noise": f"extra wrench noise σ={p.noise_std:g} N",
            "delay": f"sensor topics {p.delay_periods} periods late",
            "nan": f"{p.nan_count} NaN wrench sample(s), every {p.nan_spacing} period(s)",
            "stiffness": f"environment stiffness ×{p.stiffness_step_factor:g}",
        }[name]
        return f"fault {name} started at t={t:.4f} s: {detail}"

    @property
    def active(self) -> dict[str, bool]:
        """Which faults were active at the last sample."""
        return dict(self._active)
