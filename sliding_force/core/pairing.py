"""The controller's sample pairing, without ROS: joint state and wrench halves matched by stamp.

A sample is the joint state and the wrench with the same header stamp. The halves come on two
topics, so a joint state k+1 may arrive before wrench k: each half waits, keyed by its stamp,
for the other. Only the half that completes a sample takes it, so at most one sample is taken
per message, and only a sample newer than the last one taken (an old one completed late is
no use to the law's differences). Halves older than a taken sample can no longer be used and
are dropped; more than ``max_pending`` waiting halves (a topic that stopped) are pruned to
the newest ``keep``. A gap between the stamps of two samples taken (in ``period_ns``) counts
as skipped samples: they never arrived complete.
"""

from __future__ import annotations

from typing import Any, NamedTuple


class Paired(NamedTuple):
    """A complete sample: its stamp (ns), the two halves, and how many samples were skipped
    since the previous one taken (0: none)."""

    stamp: int
    joint: Any
    wrench: Any
    skipped: int


class Pairing:
    """Halves waiting for their other half, by stamp (integer ns, E + k·T for sample k)."""

    def __init__(self, period_ns: float, max_pending: int = 100, keep: int = 50) -> None:
        """``period_ns``: the sampling period in ns (1e9 / rate)."""
        if period_ns <= 0:
            raise ValueError(f"period must be positive, got {period_ns} ns")
        self.period_ns = period_ns
        self.max_pending = max_pending
        self.keep = keep
        self._joint: dict[int, Any] = {}
        self._wrench: dict[int, Any] = {}
        self.last: int | None = None  # stamp of the newest sample taken
        self.skipped = 0  # samples that never arrived complete (gaps between samples taken)

    def joint(self, stamp: int, value: Any) -> Paired | None:
        """A joint state stamped ``stamp`` (ns): the sample it completes, if one is to run."""
        other = self._wrench.pop(stamp, None)
        if other is None:
            self._hold(self._joint, stamp, value)
            return None
        return self._complete(stamp, value, other)

    def wrench(self, stamp: int, value: Any) -> Paired | None:
        """A wrench stamped ``stamp`` (ns): the sample it completes, if one is to run."""
        other = self._joint.pop(stamp, None)
        if other is None:
            self._hold(self._wrench, stamp, value)
            return None
        return self._complete(stamp, other, value)

    def pending(self) -> int:
        """Halves waiting for their other half."""
        return len(self._joint) + len(self._wrench)

    def _hold(self, halves: dict[int, Any], stamp: int, value: Any) -> None:
        halves[stamp] = value
        if self.pending() > self.max_pending:  # a half that never completes
            newest = max([*self._joint, *self._wrench])
            self._drop_upto(newest - self.keep * self.period_ns)

    def _complete(self, stamp: int, joint: Any, wrench: Any) -> Paired | None:
        if self._joint or self._wrench:
            self._drop_upto(stamp)
        last = self.last
        if last is not None and stamp <= last:
            return None
        gap = 0 if last is None else max(0, round((stamp - last) / self.period_ns) - 1)
        self.skipped += gap
        self.last = stamp
        return Paired(stamp, joint, wrench, gap)

    def _drop_upto(self, stamp: int) -> None:
        for halves in (self._joint, self._wrench):
            for old in [s for s in halves if s <= stamp]:
                del halves[old]
