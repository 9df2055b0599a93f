"""The garbage collector of a node process: its pauses kept short and counted.

A node process holds ~130,000 long-lived Python objects once rclpy, numpy and the compiled
kernel are loaded; a full (generation-2) collection walks all of them and stops the spin
loop for 30–280 ms on this box (docs/benchmarks_earlier.md, "Collector pauses") — tens of periods of
a 1 kHz loop. :func:`freeze` moves everything alive after start-up into the collector's
permanent generation (``gc.freeze``), so later collections walk only what the run itself
allocates; :class:`Pauses` times every collection through ``gc.callbacks`` into a bounded
histogram for the nodes' summaries.
"""

from __future__ import annotations

import gc
import time

from sliding_force.nodes.stats import Histogram


class Pauses:
    """Duration (s) of every collection of this process from :meth:`start` on."""

    def __init__(self) -> None:
        self.hist = Histogram()
        self._t0 = 0.0
        self._on = False

    def _callback(self, phase: str, _info: dict) -> None:
        if phase == "start":
            self._t0 = time.perf_counter()
        else:
            self.hist.add(time.perf_counter() - self._t0)

    def start(self) -> None:
        if not self._on:
            gc.callbacks.append(self._callback)
            self._on = True

    def stop(self) -> None:
        if self._on:
            gc.callbacks.remove(self._callback)
            self._on = False


PAUSES = Pauses()  # one collector per process, so one record


def freeze() -> int:
    """Collect once, then exempt every surviving object from later collections; returns
    how many objects were frozen. Called after the nodes are built, before the loop runs."""
    gc.collect()
    gc.freeze()
    PAUSES.start()
    return gc.get_freeze_count()
