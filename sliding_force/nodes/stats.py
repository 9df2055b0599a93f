"""Bounded timing statistics for the nodes' shutdown summaries (no numpy import needed).

:class:`Histogram` keeps a fixed log-spaced histogram (bins 1 % wide from 1 ns to 10⁴ s,
values in s), the exact count and maximum: memory is constant however long the run, and
p50 / p99 are within 0.5 % of the exact nearest-rank value (the bin's geometric centre,
clamped to the exact max). :func:`percentiles` gives the summary dict from a histogram or,
as before, from a list of samples. :class:`Deadlines` tells which samples got their effort in
time; :class:`WallPeriods` how many model periods a realtime tick integrates.
"""

from __future__ import annotations

import math
from collections import deque
from collections.abc import Callable, Iterable, Sequence

LO = 1.0e-9  # s: smaller values (including 0) go to the first bin, reported as 0
HI = 1.0e4  # s: larger values go to the last bin (the max stays exact)
RATIO = 1.01  # bin width: a relative resolution of 1 %
_LOG_RATIO = math.log(RATIO)
NBINS = int(math.ceil(math.log(HI / LO) / _LOG_RATIO)) + 1  # 2778


class Histogram:
    """Count, max and a log-spaced histogram of non-negative durations (s)."""

    __slots__ = ("bins", "n", "max", "total")

    def __init__(self, values: Iterable[float] = ()) -> None:
        self.bins = [0] * NBINS
        self.n = 0
        self.max = -math.inf
        self.total = 0.0
        for v in values:
            self.add(v)

    def add(self, v: float) -> None:
        """Record one value (s); negative values count as 0, non-finite ones are ignored."""
        if not math.isfinite(v):
            return
        self.n += 1
        self.total += v
        if v > self.max:
            self.max = v
        if v <= LO:
            self.bins[0] += 1
        else:
            self.bins[min(NBINS - 1, 1 + int(math.log(v / LO) / _LOG_RATIO))] += 1

    def quantile(self, p: float) -> float:
        """Nearest-rank p-th percentile (s), p in [0, 100]; NaN if empty."""
        if not self.n:
            return math.nan
        rank = min(self.n, max(1, int(round(p / 100.0 * self.n + 0.5))))
        seen = 0
        for i, c in enumerate(self.bins):
            seen += c
            if seen >= rank:
                if i == 0:
                    return 0.0
                centre = LO * RATIO ** (i - 0.5)  # bin i covers LO·RATIO^(i-1) .. LO·RATIO^i
                return min(centre, self.max)
        return self.max

    def percentiles(self, scale: float = 1.0) -> dict[str, float] | None:
        """``{"p50", "p99", "max", "n"}`` times ``scale`` (n unscaled), or None if empty."""
        if not self.n:
            return None
        return {"p50": self.quantile(50.0) * scale, "p99": self.quantile(99.0) * scale,
                "max": self.max * scale, "n": self.n}

    def __len__(self) -> int:
        return self.n


def percentiles(samples: Histogram | Sequence[float], scale: float = 1.0
                ) -> dict[str, float] | None:
    """p50 / p99 / max times ``scale`` and the count ``n``, or None if empty.

    From a :class:`Histogram` (bounded, p50/p99 within 0.5 %) or from a sequence of samples
    (exact nearest-rank, kept for existing callers).
    """
    if isinstance(samples, Histogram):
        return samples.percentiles(scale)
    if not samples:
        return None
    s = sorted(samples)
    n = len(s)

    def rank(p: float) -> float:
        return s[min(n - 1, max(0, int(round(p / 100.0 * n + 0.5)) - 1))] * scale

    return {"p50": rank(50.0), "p99": rank(99.0), "max": s[-1] * scale, "n": n}


class Deadlines:
    """Realtime deadline accounting of the plant: sample k is on time if an effort answering
    it arrives before tick k + ``periods`` (tick j integrates [t_{j-1}, t_j]).

    Samples are the plant's steps k; each went out with a stamp (its model time, older than
    k by the sensor's delay). This package's controller names the stamp each effort answers
    (nodes/wire.py); an effort that does not (another controller) is taken, in arrival
    order, as the answer to the oldest pending sample (a controller answers in order, at
    most once each). A sample still pending at its deadline is a miss and leaves the queue.
    Unnamed answers are then mislabelled after a burst of late ones: the stalest takes a
    newer sample's place (a late answer and a lost sample look alike to a count). With
    ``periods`` = 1 on time is "an effort arrived within the period of the sample".
    """

    __slots__ = ("periods", "misses", "_pending", "answer_k", "_last_missed")

    def __init__(self, periods: int = 1) -> None:
        if periods < 1:
            raise ValueError(f"deadline periods must be >= 1, got {periods}")
        self.periods = periods
        self.misses = 0
        self._pending: deque[tuple[int, int, float]] = deque(maxlen=periods + 1)
        self.answer_k = -1  # the newest sample answered so far (declared actuation delay)
        self._last_missed = -1

    def published(self, k: int, t: float, stamp: int | None = None) -> None:
        """Sample ``k`` went out at wall time ``t`` (s), stamped with model sample ``stamp``
        (default ``k``), and expects an answer."""
        self._pending.append((k, k if stamp is None else stamp, t))

    def answered(self, t: float, stamp: int | None = None) -> float | None:
        """An effort answering the sample stamped ``stamp`` (None: not said) arrived at
        ``t`` (s): the latency of that sample (s), or None if it was not pending (a late
        answer of a sample already missed, or a safe effort naming one long answered).
        ``answer_k`` becomes the sample it answers (for a late one: at least the newest
        missed sample, so that it acts from the next tick on), never decreasing."""
        pending = self._pending
        if stamp is None:
            i = 0 if pending else -1
        else:
            i = next((n for n, p in enumerate(pending) if p[1] == stamp), -1)
        if i < 0:
            self.answer_k = max(self.answer_k, self._last_missed)
            return None
        k, _, t0 = pending[i]
        del pending[i]
        self.answer_k = max(self.answer_k, k)
        return t - t0

    def tick(self, k: int) -> int:
        """The tick that integrates [t_k, t_k+1] is due: samples j <= k + 1 - periods still
        pending are missed; returns how many."""
        n = 0
        while self._pending and self._pending[0][0] <= k + 1 - self.periods:
            self._last_missed = self._pending.popleft()[0]
            n += 1
        self.misses += n
        return n


class WallPeriods:
    """Realtime: the model periods a tick of the plant integrates, from an injected clock
    (s, monotonic). The world does not wait: a tick that comes m periods late (the plant's
    process stalled; the ROS timer then skips the ticks it missed) integrates those m
    periods too, with the effort held meanwhile. Period j of the run ends at
    t0 + (j + 1) T; a tick integrates every period that has ended and was not integrated
    yet (none if a catch-up already took it). A pause restarts the grid: paused time is
    not integrated."""

    __slots__ = ("period", "clock", "late_ticks", "caught_up", "_t0", "_done", "_paused")

    def __init__(self, period: float, clock: Callable[[], float]) -> None:
        self.period = period
        self.clock = clock
        self.late_ticks = 0  # ticks that integrated more than one period
        self.caught_up = 0  # periods integrated by those ticks beyond the first
        self._t0 = clock()
        self._done = 0
        self._paused = False

    def start(self, t0: float | None = None) -> None:
        """The tick timer starts now; period 0 began at ``t0`` (clock s; default now: its
        first tick is due one period later). A ``t0`` in the past makes the first tick
        integrate the whole periods that have passed since (rounded, so the periods keep the
        timer's phase: a grid offset from the ticks would make them integrate 0 and 2
        periods in turn)."""
        now = self.clock()
        self._t0 = now if t0 is None else now - round((now - t0) / self.period) * self.period
        self._done, self._paused = 0, False

    def pause(self) -> None:
        self._paused = True

    def due(self) -> int:
        """A tick fired: the number of periods to integrate now."""
        now = self.clock()
        if self._paused:  # resumed: this tick is on time
            self._t0 = now - (self._done + 1) * self.period
            self._paused = False
        n = max(0, int((now - self._t0) / self.period + 1e-6) - self._done)  # 1e-6: rounding
        self._done += n
        if n > 1:
            self.late_ticks += 1
            self.caught_up += n - 1
        return n
