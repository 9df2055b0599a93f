"""Fault injection on the plant's sensor output and environment (issue 5, docs/reliability.md).

Pure: no rclpy. :class:`FaultInjector` decides, per sample k (model time t = k·T), what the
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

import math
import random
from collections import deque
from dataclasses import dataclass, fields
from typing import Any

from .environment import Environment, LinearStiffness, SaturatingStiffness
from .mat2 import Vec2

NAN2: Vec2 = (math.nan, math.nan)


@dataclass(frozen=True)
class FaultParams:
    """Times and durations in s of model time (start < 0: that fault off), noise_std in N,
    delay_periods and nan_spacing in control periods, stiffness_step_factor dimensionless."""

    dropout_start: float = -1.0
    dropout_duration: float = 0.1
    noise_start: float = -1.0
    noise_duration: float = 0.1
    noise_std: float = 1.0
    noise_seed: int = 1
    delay_start: float = -1.0
    delay_duration: float = 1.0
    delay_periods: int = 10
    nan_time: float = -1.0
    nan_count: int = 1
    nan_spacing: int = 1
    stiffness_step_time: float = -1.0
    stiffness_step_factor: float = 10.0

    def __post_init__(self) -> None:
        if min(self.dropout_duration, self.noise_duration, self.delay_duration,
               self.noise_std) < 0.0:
            raise ValueError("fault durations and noise_std must be >= 0")
        if self.delay_periods < 0 or self.nan_count < 1 or self.nan_spacing < 1:
            raise ValueError("delay_periods must be >= 0, nan_count and nan_spacing >= 1")
        if not self.stiffness_step_factor > 0.0:
            raise ValueError("stiffness_step_factor must be > 0")

    @classmethod
    def from_values(cls, values: dict[str, Any]) -> FaultParams:
        """From dotted schema values (``fault.<field>``); missing keys keep the default."""
        return cls(**{f.name: values[f"fault.{f.name}"] for f in fields(cls)
                      if f"fault.{f.name}" in values})


def scale_environment(env: Environment, factor: float) -> Environment:
    """``env`` with K_e scaled by ``factor`` (> 0): the matrix of a linear stiffness; slope,
    plateau and coupling of the saturating one (the knee stays). Raises NotPassiveError
    (a ValueError) if the result is not passive."""
    if not factor > 0.0:
        raise ValueError(f"stiffness factor must be > 0, got {factor}")
    s = env.stiffness
    if isinstance(s, LinearStiffness):
        m = s.matrix
        new: LinearStiffness | SaturatingStiffness = LinearStiffness(
            (factor * m[0], factor * m[1], factor * m[2], factor * m[3]))
    else:
        new = SaturatingStiffness(factor * s.slope, s.knee, factor * s.plateau,
                                  factor * s.coupling)
    return Environment(env.inertia, env.damping, new)


def first_sample(t: float, rate: float) -> int:
    """Index of the first sample k with k / rate ≥ t (up to 1e-6 period of rounding)."""
    return math.ceil(t * rate - 1e-6)


@dataclass(frozen=True)
class SensorOutput:
    """What the plant publishes at one sample: the data of sample ``k`` (joint payload as
    given to :meth:`FaultInjector.apply`, wrench in N)."""

    k: int
    joint: Any
    wrench: Vec2


class FaultInjector:
    """Per-sample decisions; keeps the delay FIFO, the burst noise generator and counters.

    Call :meth:`apply` once per sample, in order. ``events`` of each call name the faults
    that started or ended at that sample (for the plant's log).
    """

    NAMES = ("dropout", "noise", "delay", "nan", "stiffness")

    def __init__(self, params: FaultParams, rate: float) -> None:
        self.rate = rate
        self.params = params
        self._rng = random.Random(params.noise_seed)
        self._fifo: deque[SensorOutput] = deque()
        self._active = dict.fromkeys(self.NAMES, False)
        self.counts = {"suppressed": 0, "dropped": 0, "noisy": 0, "nan": 0, "delayed": 0,
                       "discarded": 0}

    def set_params(self, params: FaultParams) -> None:
        """New settings from the next sample on; the FIFO is kept (trimmed at the next
        sample if the delay shrank); the noise generator restarts only if its seed changed."""
        if params.noise_seed != self.params.noise_seed:
            self._rng = random.Random(params.noise_seed)
        self.params = params

    # -- schedule ----------------------------------------------------------------------
    def _in(self, k: int, start: float, duration: float) -> bool:
        if start < 0.0:
            return False
        return first_sample(start, self.rate) <= k < first_sample(start + duration, self.rate)

    def dropout(self, k: int) -> bool:
        p = self.params
        return self._in(k, p.dropout_start, p.dropout_duration)

    def noise(self, k: int) -> bool:
        p = self.params
        return p.noise_std > 0.0 and self._in(k, p.noise_start, p.noise_duration)

    def delay(self, k: int) -> int:
        """Delay (periods) of the sensor output at sample k."""
        p = self.params
        return p.delay_periods if self._in(k, p.delay_start, p.delay_duration) else 0

    def nan(self, k: int) -> bool:
        p = self.params
        if p.nan_time < 0.0:
            return False
        i = k - first_sample(p.nan_time, self.rate)
        return 0 <= i < p.nan_count * p.nan_spacing and i % p.nan_spacing == 0

    def _nan_window(self, k: int) -> bool:
        p = self.params
        if p.nan_time < 0.0:
            return False
        i = k - first_sample(p.nan_time, self.rate)
        return 0 <= i <= (p.nan_count - 1) * p.nan_spacing

    def stiffness_factor(self, k: int) -> float:
        """Factor on K_e over the period [t_k, t_k+1] (1.0 before the step or when off)."""
        p = self.params
        if p.stiffness_step_time < 0.0 or k < first_sample(p.stiffness_step_time, self.rate):
            return 1.0
        return p.stiffness_step_factor

    # -- one sample --------------------------------------------------------------------
    def apply(self, k: int, joint: Any, wrench: Vec2) -> tuple[SensorOutput | None, list[str]]:
        """(what to publish at sample k or None, log lines of faults starting/ending)."""
        noisy, nan_now = self.noise(k), self.nan(k)
        if noisy:
            s = self.params.noise_std
            wrench = (wrench[0] + self._rng.gauss(0.0, s), wrench[1] + self._rng.gauss(0.0, s))
            self.counts["noisy"] += 1
        if nan_now:
            wrench = NAN2
            self.counts["nan"] += 1
        d = self.delay(k)
        self._fifo.append(SensorOutput(k, joint, wrench))
        while len(self._fifo) > d + 1:
            self._fifo.popleft()
            self.counts["discarded"] += 1
        out = self._fifo.popleft() if len(self._fifo) == d + 1 else None
        if out is not None and out.k != k:
            self.counts["delayed"] += 1
        dropped = self.dropout(k)
        if dropped:
            out = None
            self.counts["dropped"] += 1
        if out is None:
            self.counts["suppressed"] += 1
        now = {"dropout": dropped, "noise": noisy, "delay": d > 0,
               "nan": self._nan_window(k), "stiffness": self.stiffness_factor(k) != 1.0}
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
