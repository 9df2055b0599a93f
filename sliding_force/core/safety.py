"""Fail-safe pieces of the controller, pure and testable (issue 5; docs/reliability.md).

- ``InputGuard``: a sample with a non-finite or physically impossible value is dropped.
- ``Watchdog``: an input not refreshed for ``timeout_periods`` periods is stale.
- ``SafeEffort``: what is sent while stale: zero at once, or the last good effort held for
  ``hold_time`` and then decayed to zero with time constant ``decay_time``.
- ``EffortLimiter``: per-joint saturation (N·m) and rate limit (N·m per ms), applied last.
- ``GainBlender``: a live gain change is blended linearly over ``blend_time``.
"""

from __future__ import annotations

import math
from dataclasses import fields, replace
from typing import Any

import numpy as np

from .kernel import law as klaw
from .kernel import layout
from .mat2 import Vec2
from .pack import pack_safety
from .params import SAFE_MODES, SafetyParams

__all__ = ["SAFE_MODES", "EffortLimiter", "GainBlender", "SafeController", "SafeEffort",
           "SafetyParams", "Watchdog", "input_problem"]



def input_problem(values: tuple[float, ...], limit: float, what: str) -> str:
    """'' if every value is finite and within ±limit, else why not."""
    for v in values:
        if not math.isfinite(v):
            return f"non-finite {what}"
        if abs(v) > limit:
            return f"{what} {v:.4g} beyond ±{limit:g}"
    return ""


class Watchdog:
    """Counts the periods since an input was last refreshed."""

    def __init__(self, timeout_periods: int) -> None:
        self.timeout = timeout_periods
        self.age = 0
        self.ever = False

    def fresh(self) -> None:
        self.age = 0
        self.ever = True

    def tick(self) -> None:
        self.age += 1

    @property
    def stale(self) -> bool:
        return self.ever and self.age >= self.timeout


class SafeEffort:
    """The effort while stale, as a function of the time since going safe (s)."""

    def __init__(self, params: SafetyParams) -> None:
        self.params = params

    def __call__(self, last: Vec2, since: float) -> Vec2:
        p = self.params
        if p.safe_mode == "zero":
            return (0.0, 0.0)
        if since <= p.hold_time:
            return last
        if p.decay_time == 0.0:
            return (0.0, 0.0)
        k = math.exp(-(since - p.hold_time) / p.decay_time)
        return (last[0] * k, last[1] * k)


class EffortLimiter:
    """Saturation then rate limit, per joint; ``period`` in s (kernel/law.py's
    ``limit_effort``, the stage every controller ends with)."""

    def __init__(self, params: SafetyParams, period: float) -> None:
        self._C = np.zeros(layout.C_SIZE)
        self._S = np.zeros(layout.S_SIZE)
        self._C[layout.PERIOD] = period
        self.params = params

    @property
    def params(self) -> SafetyParams:
        return self._params

    @params.setter
    def params(self, p: SafetyParams) -> None:
        self._params = p
        pack_safety(self._C, p)

    @property
    def last(self) -> Vec2:
        return (float(self._S[layout.S_LAST_TAU]), float(self._S[layout.S_LAST_TAU + 1]))

    @last.setter
    def last(self, tau: Vec2) -> None:
        self._S[layout.S_LAST_TAU:layout.S_LAST_TAU + 2] = tau

    def __call__(self, tau: Vec2) -> Vec2:
        return klaw.limit_effort(self._C, self._S, tau[0], tau[1])


def _blend(a: Any, b: Any, w: float) -> Any:
    if isinstance(a, bool) or isinstance(a, str) or a == b:
        return b
    if isinstance(a, float | int):
        return a + w * (b - a)
    if isinstance(a, tuple) and all(isinstance(x, float | int) for x in a):
        return tuple(x + w * (y - x) for x, y in zip(a, b, strict=True))
    return b


class GainBlender:
    """Blends numeric fields of a frozen dataclass from ``old`` to ``new`` over ``duration``
    s; non-numeric fields (modes, nested estimator settings) switch at once."""

    def __init__(self, current: Any) -> None:
        self.old = self.new = current
        self.left = 0.0
        self.duration = 0.0

    def start(self, new: Any, duration: float) -> None:
        self.old = self.value(0.0)
        self.new = new
        self.duration = self.left = max(0.0, duration)

    def value(self, dt: float) -> Any:
        """The blended parameters after advancing ``dt`` s."""
        self.left = max(0.0, self.left - dt)
        if self.left == 0.0 or self.duration == 0.0:
            return self.new
        w = 1.0 - self.left / self.duration
        changes = {f.name: _blend(getattr(self.old, f.name), getattr(self.new, f.name), w)
                   for f in fields(self.new)}
        return replace(self.new, **changes)

    @property
    def active(self) -> bool:
        return self.left > 0.0


class SafeController:
    """A force law behind the safety pipeline: its live gain changes are blended over
    ``blend_time``; its effort passes the saturation and rate limit last (inside the law's
    compiled step). Everything else (``law``, ``estimator``, ...) is the wrapped law's."""

    def __init__(self, law: Any, params: SafetyParams, period: float) -> None:
        self.inner = law
        self.period = period
        self.blender = GainBlender(law.params)
        self.set_safety(params)

    def __getattr__(self, name: str) -> Any:
        return getattr(self.inner, name)

    def set_params(self, params: Any) -> None:
        """New law parameters, reached gradually (``safety.blend_time``)."""
        if type(params) is not type(self.inner.params):
            self.inner.set_params(params)
            self.blender = GainBlender(params)
            return
        self.blender.start(params, self.safety.blend_time)
        self.inner.set_params(self.blender.value(0.0))

    def set_safety(self, params: SafetyParams) -> None:
        self.safety = params
        self.inner.set_safety(params)

    def update(self, t: float, sample: Any, ref: Any) -> Any:
        if self.blender.active:
            self.inner.set_params(self.blender.value(self.period))
        return self.inner.update(t, sample, ref)

    def hold(self, tau: Vec2) -> None:
        """Tell the limiter what was sent outside ``update`` (a safe effort)."""
        self.inner.hold(tau)
