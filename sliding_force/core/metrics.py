"""Performance metrics of a force response, per axis.

- steady-state error: |mean(F) − F_d| over the last ``window`` s, in % of |F_d|;
- settling time: time from the reference start until F last enters, and then stays in, the
  2 % band around the final desired force (None if it is outside the band at the end);
- overshoot: the largest excursion past the final value, in the direction of travel, in %;
- chattering: peak-to-peak force over the last ``window`` s, N.

Beside the force (``loop_metrics``), over the same last ``window`` s: the environment's
residual oscillation (peak-to-peak of ẋ_e and its dominant frequency), the effort's
peak-to-peak and the mean and max of K̂_e's relative error.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import asdict, dataclass
from typing import Any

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
    return AxisStream(target, start, window, band, initial).add(t, force).result()


class AxisStream:
    """:func:`axis_metrics` of a series fed in pieces in time order (a run's samples as they
    arrive): holds the last ``window`` s and a few running values, not the series."""

    def __init__(self, target: float, start: float = 0.0, window: float = 1.0,
                 band: float = 0.02, initial: float = 0.0) -> None:
        self.target, self.start, self.window = float(target), start, window
        self.scale = abs(self.target)
        self.limit = band * self.scale
        self.direction = np.sign(self.target - initial) or 1.0
        self.n = 0
        self.finite = True
        self.tail_t, self.tail_f = np.empty(0), np.empty(0)
        self.any_out = False  # a sample after start was outside the band
        self.out_last = False  # ... and it is the newest one
        self.settle_at: float | None = None  # t of the sample after the last one outside
        self.max_excess = -np.inf

    def add(self, t: np.ndarray, force: np.ndarray) -> AxisStream:
        """Append samples (``t`` increasing, s; ``force``, N); returns self."""
        t, force = np.asarray(t, dtype=float), np.asarray(force, dtype=float)
        if len(t) == 0:
            return self
        self.n += len(t)
        self.finite = self.finite and bool(np.all(np.isfinite(force)))
        after = t >= self.start
        if self.out_last:
            self.settle_at, self.out_last = float(t[0]), False
        idx = np.nonzero((np.abs(force - self.target) > self.limit) & after)[0]
        if len(idx):
            self.any_out = True
            if idx[-1] == len(t) - 1:
                self.out_last = True
            else:
                self.settle_at = float(t[idx[-1] + 1])
        excess = self.direction * (force[after] - self.target)
        if len(excess):
            self.max_excess = max(self.max_excess, float(np.max(excess)))
        tt, ff = np.concatenate((self.tail_t, t)), np.concatenate((self.tail_f, force))
        keep = tt >= tt[-1] - self.window + 1e-12
        self.tail_t, self.tail_f = tt[keep], ff[keep]
        return self

    def result(self) -> AxisMetrics:
        if self.n < 2 or not self.finite:
            return AxisMetrics(None, None, None, None)
        scale, tail = self.scale, self.tail_f
        sse = 100.0 * abs(float(np.mean(tail)) - self.target) / scale if scale > 0 else None
        chat = float(np.max(tail) - np.min(tail))
        if scale == 0 or self.out_last:
            settle = None
        elif not self.any_out:
            settle = 0.0
        else:
            settle = float(self.settle_at - self.start)
        over = 100.0 * max(0.0, self.max_excess) / scale if scale > 0 else None
        return AxisMetrics(sse, settle, over, chat)


def tail_mask(t: np.ndarray, window: float = 1.0) -> np.ndarray:
    """Samples of the last ``window`` s of ``t`` (s)."""
    return t >= t[-1] - window + 1e-12 if len(t) else np.zeros(0, dtype=bool)


def peak_to_peak(t: np.ndarray, x: np.ndarray, window: float = 1.0) -> float | None:
    """max − min of ``x`` over the last ``window`` s (unit of ``x``); None without two finite
    samples there."""
    if len(t) < 2:
        return None
    tail = x[tail_mask(t, window)]
    if len(tail) < 2 or not np.all(np.isfinite(tail)):
        return None
    return float(np.max(tail) - np.min(tail))


def dominant_frequency(t: np.ndarray, x: np.ndarray, window: float = 1.0) -> float | None:
    """Frequency (Hz) of the largest spectral peak of ``x`` over the last ``window`` s, mean
    removed, Hann-windowed, zero-padded 8× and refined by a parabola through the peak bin;
    None if the tail is constant, non-finite or has fewer than 8 samples. The samples must
    be uniform in time (one per control period)."""
    if len(t) < 8:
        return None
    m = tail_mask(t, window)
    tail, tt = x[m], t[m]
    if len(tail) < 8 or not np.all(np.isfinite(tail)) or np.ptp(tail) == 0.0:
        return None
    dt = float(np.median(np.diff(tt)))
    if not dt > 0:
        return None
    y = (tail - np.mean(tail)) * np.hanning(len(tail))
    n = 8 * len(y)
    mag = np.abs(np.fft.rfft(y, n))
    k = int(np.argmax(mag[1:])) + 1
    shift = 0.0
    if 1 <= k < len(mag) - 1:
        a, b, c = np.log(mag[k - 1:k + 2] + 1e-300)
        den = a - 2 * b + c
        shift = 0.5 * (a - c) / den if den != 0 else 0.0
    return float((k + shift) / (n * dt))


def relative_error_pct(t: np.ndarray, estimate: np.ndarray, truth: np.ndarray,
                       window: float = 1.0) -> tuple[float | None, float | None]:
    """(mean, max) over the last ``window`` s of 100·‖estimate − truth‖/‖truth‖ (Frobenius,
    row by row); ``estimate`` and ``truth`` are (n, k) arrays, e.g. K̂_e and K_e row-major.
    Rows without an estimate (NaN: a sample the controller never answered, such as a ROS
    run's last) are left out; (None, None) if none is left, or the truth there is
    non-finite or zero."""
    if len(t) == 0:
        return None, None
    m = tail_mask(t, window)
    est, tru = estimate[m], truth[m]
    has = ~np.isnan(est).any(axis=1)
    est, tru = est[has], tru[has]
    norm = np.linalg.norm(tru, axis=1)
    if not (len(est) and np.all(np.isfinite(est)) and np.all(np.isfinite(tru))
            and np.all(norm > 0)):
        return None, None
    err = 100.0 * np.linalg.norm(est - tru, axis=1) / norm
    return float(np.mean(err)), float(np.max(err))


def loop_metrics(t: np.ndarray, col: Callable[[str], np.ndarray], window: float = 1.0,
                 stiffness: bool = True, K_true: Sequence[float] | None = None
                 ) -> dict[str, Any]:
    """What a control engineer reads off the figure, over the last ``window`` s: the
    environment's residual oscillation per axis (peak-to-peak of ẋ_e, m/s, and its dominant
    frequency, Hz), the effort's peak-to-peak per joint (N·m) and, with ``stiffness`` (an
    estimate comparable to the true K_e), the mean and max of K̂_e's error (% of ‖K_e‖).
    ``col(name)`` returns a column of ``simulation.COLUMNS`` (dxe_x, dxe_y, tau_1, tau_2,
    Khat_*, K_*); ``K_true`` (K_e row-major, N/m), when given, is the truth of the rows whose
    K_* are NaN (a constant environment: a ROS run assembles K_* only when it records)."""
    env = [{"axis": ax, "velocity_pp_mps": peak_to_peak(t, col(f"dxe_{ax}"), window),
            "frequency_hz": dominant_frequency(t, col(f"dxe_{ax}"), window)} for ax in "xy"]
    mean = worst = None
    if stiffness:
        ij = ("11", "12", "21", "22")
        est = np.column_stack([col(f"Khat_{k}") for k in ij])
        tru = np.column_stack([col(f"K_{k}") for k in ij])
        if K_true is not None:
            tru = np.where(np.isnan(tru), np.asarray(K_true, dtype=float), tru)
        mean, worst = relative_error_pct(t, est, tru, window)
    return {"environment_oscillation": env,
            "effort_pp_Nm": [peak_to_peak(t, col(f"tau_{j}"), window) for j in (1, 2)],
            "stiffness_error_mean_pct": mean, "stiffness_error_max_pct": worst}
