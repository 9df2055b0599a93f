"""Performance metrics of a force response, per axis.

- steady-state error: |mean(F) − F_d| over the last ``window`` s, in % of |F_d|;
- settling time: time from the reference start until F last enters, and then stays in, the
  2 % band around the final desired force (None if it is outside the band at the end);
- overshoot: the largest excursion past the final value, in the direction of travel, in %;
- chattering: peak-to-peak force over the last ``window`` s, N.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass

import numpy as np


@dataclass(frozen=True)
class AxisMetrics:
    steady_state_error_pct: float | None
    settling_time_s: float | None
    overshoot_pct: float | None
    chattering_pp_N: float | None

    def as_dict(self) -> dict:
        return asdict(self)


def axis_metrics(
    t: np.ndarray, force: np.ndarray, target: float, start: float = 0.0,
    window: float = 1.0, band: float = 0.02, initial: float = 0.0,
) -> AxisMetrics:
    """Metrics of one axis: ``t`` (s) and ``force`` (N) sampled together, final target (N)."""
    if len(t) < 2 or not np.all(np.isfinite(force)):
        return AxisMetrics(None, None, None, None)
    last = t >= t[-1] - window + 1e-12
    tail = force[last]
    scale = abs(target)
    sse = 100.0 * abs(float(np.mean(tail)) - target) / scale if scale > 0 else None
    chat = float(np.max(tail) - np.min(tail))
    after = t >= start
    out = np.abs(force - target) > band * scale
    idx = np.nonzero(out & after)[0]
    if scale == 0:
        settle = None
    elif len(idx) == 0:
        settle = 0.0
    elif idx[-1] == len(t) - 1:
        settle = None
    else:
        settle = float(t[idx[-1] + 1] - start)
    direction = np.sign(target - initial) or 1.0
    excess = direction * (force[after] - target)
    over = 100.0 * max(0.0, float(np.max(excess))) / scale if scale > 0 else None
    return AxisMetrics(sse, settle, over, chat)
