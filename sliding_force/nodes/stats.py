"""Small timing statistics for the nodes' shutdown summaries (no numpy import needed)."""

from __future__ import annotations

from collections.abc import Sequence


def percentiles(samples: Sequence[float], scale: float = 1.0) -> dict[str, float] | None:
    """p50 / p99 / max of ``samples`` times ``scale`` (nearest-rank), or None if empty."""
    if not samples:
        return None
    s = sorted(samples)
    n = len(s)

    def rank(p: float) -> float:
        return s[min(n - 1, max(0, int(round(p / 100.0 * n + 0.5)) - 1))] * scale

    return {"p50": rank(50.0), "p99": rank(99.0), "max": s[-1] * scale, "n": n}
