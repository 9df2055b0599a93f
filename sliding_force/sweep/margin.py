"""Margins to divergence: how far a value can be scaled before the loop diverges.

One bisection serves the sweep maps (a ``margin:`` section: per cell, the key scaled by
factors toward the bracket's ends) and the tuner (per tuned parameter, over the whole
scenario set). Each search runs on a factor f applied to the nominal value (f = 1 is the
nominal, known stable): first at the bracket end (stable there: the margin is at least the
end), then ``steps`` geometric bisections between the last stable and the first unstable
factor. The answer is the largest factor known to be stable, to a ratio of
end^(1/2^steps). It assumes stability changes once between 1 and the end.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any

import numpy as np

from sliding_force.core.schema import BY_NAME


def scaled(name: str, value: Any, factor: float) -> Any:
    """A float, vec2 or mat2 value times ``factor``, in the form the schema validates."""
    kind = BY_NAME[name].kind
    if kind not in ("float", "vec2", "mat2"):
        raise ValueError(f"{name}: a margin needs a numeric value, not {kind}")
    out = np.asarray(value, dtype=float) * factor
    return float(out) if kind == "float" else out.tolist()


def bisect_factors(ends: list[float], steps: int,
                   stable: Callable[[list[float]], list[bool]]) -> list[float]:
    """For each bracket end, the largest stable factor between 1 and it.

    ``stable(factors)`` answers for several factors at once (one per open search), so a
    caller can run them in parallel.
    """
    lo = [1.0] * len(ends)
    hi = list(ends)
    at_end = stable(list(ends))
    open_ = [i for i, ok in enumerate(at_end) if not ok]
    for i, ok in enumerate(at_end):
        if ok:
            lo[i] = ends[i]
    for _ in range(steps):
        if not open_:
            break
        mids = [math.sqrt(lo[i] * hi[i]) for i in open_]
        for i, m, ok in zip(open_, mids, stable(mids), strict=True):
            if ok:
                lo[i] = m
            else:
                hi[i] = m
    return lo


def bracket_ends(bracket: tuple[float, float]) -> tuple[list[float], list[str]]:
    """Searches of a bracket [lo, hi] around 1: down to lo and/or up to hi."""
    ends, names = [], []
    if bracket[0] < 1.0:
        ends.append(bracket[0])
        names.append("margin_down")
    if bracket[1] > 1.0:
        ends.append(bracket[1])
        names.append("margin_up")
    return ends, names
