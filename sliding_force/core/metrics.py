"""Performance metrics of a force response, per axis, against the desired force F_d(t) of
the run (the ``Fd`` column: what the controller was asked at each sample, a live change
included), fed in pieces in time order (a run's samples as they arrive) or all at once.

Set-point metrics, against the force F_d ends held at (the target):
- steady-state error: |mean(F) − target| over the last ``window`` s, % of |target| (None
  while F_d moves in the window: see tracking);
- settling time: from the start of F_d's last motion (the profile's start, a live change)
  until F last enters, and then stays in, the 2 % band around the target (None if outside
  it at the end);
- overshoot: the largest excursion past the target in the direction of that motion, %;
- chattering: peak-to-peak force over the last ``window`` s, N.

Tracking metrics, of e = F − F_d, as N and as % of the reference's scale (the profile's
``scale()``: |F_d| of a set-point, the amplitude of a sine or chirp):
- RMS and max |e| over the last ``window`` s;
- RMS and max |e| over the run from the first time |e| was within 2 % of the scale;
- for a sine, the lag of the force behind F_d (s) from the phase of its fundamental.

Beside the force (``loop_metrics``), over the same last ``window`` s: the environment's
residual oscillation (peak-to-peak of ẋ_e and its dominant frequency), the effort's
peak-to-peak and its largest rate of change, and the mean and max of K̂_e's relative error.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, fields
from typing import Any

import numpy as np

from .kernel.layout import PH_RETRACT

BAND = 0.02             # the settling and tracking band, fraction of the target or scale
MAX_MOTION = 1 << 18    # samples of one motion of F_d kept to judge its settling (≈ 4 min)


@dataclass(frozen=True)
class AxisMetrics:
    steady_state_error_pct: float | None
    settling_time_s: float | None
    overshoot_pct: float | None
    chattering_pp_N: float | None
    desired_N: float | None = None          # the target: F_d at the end
    tracking_rms_N: float | None = None      # over the last window
    tracking_max_N: float | None = None
    tracking_rms_pct: float | None = None    # % of the scale
    tracking_max_pct: float | None = None
    tracking_from_s: float | None = None     # first time |e| ≤ 2 % of the scale
    tracking_rms_after_pct: float | None = None  # from then to the end
    tracking_max_after_pct: float | None = None
    scale_N: float | None = None
    lag_s: float | None = None

    def as_dict(self) -> dict:
        return {f: getattr(self, f) for f in FIELDS}


FIELDS = tuple(f.name for f in fields(AxisMetrics))


class SetpointStream:
    """The settling time and overshoot of one axis against the value F_d ends held at,
    from the start of F_d's last motion (``start``: no earlier than this, s). Holds the
    samples of a motion until it ends (at most MAX_MOTION), then a few running values."""

    def __init__(self, start: float = 0.0, band: float = BAND) -> None:
        self.start, self.band = start, band
        self.prev: tuple[float, float, float] | None = None  # the last sample: t, F, F_d
        self.moving = False           # the last sample's F_d differs from the one before
        self.buf_t: list[np.ndarray] = []
        self.buf_f: list[np.ndarray] = []
        self.buffered = 0
        self.overflow = False
        self.judged = False           # the motion has ended: running values below
        self.t0 = start               # when the last motion started
        self.fd0 = math.nan           # F_d then
        self.target = math.nan
        self.any_out = self.out_last = False
        self.settle_at: float | None = None
        self.max_excess = -math.inf

    def add(self, t: np.ndarray, f: np.ndarray, fd: np.ndarray) -> None:
        """Append samples: t (s, increasing), F and F_d (N, F_d finite)."""
        if not len(t):
            return
        prev_fd = fd[0] if self.prev is None else self.prev[2]
        changed = np.empty(len(t), dtype=bool)
        changed[0] = fd[0] != prev_fd
        changed[1:] = fd[1:] != fd[:-1]
        idx = np.flatnonzero(changed)
        if len(idx):
            last = int(idx[-1])
            # the first change of the run of changes that ends at ``last``
            run = np.flatnonzero(~changed[:last + 1])
            first = int(run[-1]) + 1 if len(run) else 0
            if first > 0 or not self.moving:  # a new motion, from the sample before it
                if first > 0:
                    t_before, f_before, fd_before = t[first - 1], f[first - 1], fd[first - 1]
                else:
                    t_before, f_before, fd_before = self.prev  # type: ignore[misc]
                self._restart(float(t_before), float(fd_before))
                self._keep(np.array([t_before]), np.array([f_before]))
                self._keep(t[first:], f[first:])
            else:  # the motion goes on from the last piece
                self._keep(t, f)
            self.moving = last == len(t) - 1
            if not self.moving:  # it ended within this piece: judge what was kept
                self._judge(fd[-1])
        elif self.judged:
            self._stream(t, f)
        elif self.prev is None or self.moving:  # the first piece, or a motion ended at its end
            if self.prev is None:
                self._restart(float(t[0]), float(fd[0]))
            self.moving = False
            self._keep(t, f)
            self._judge(fd[-1])
        self.prev = (float(t[-1]), float(f[-1]), float(fd[-1]))

    def _restart(self, t0: float, fd0: float) -> None:
        self.t0, self.fd0 = max(self.start, t0), fd0
        self.buf_t, self.buf_f, self.buffered, self.overflow = [], [], 0, False
        self.judged = False
        self.any_out = self.out_last = False
        self.settle_at, self.max_excess = None, -math.inf

    def _keep(self, t: np.ndarray, f: np.ndarray) -> None:
        if self.overflow:
            return
        self.buffered += len(t)
        if self.buffered > MAX_MOTION:  # a reference that never holds: no set-point
            self.buf_t, self.buf_f, self.overflow = [], [], True
            return
        self.buf_t.append(np.asarray(t, dtype=float))
        self.buf_f.append(np.asarray(f, dtype=float))

    def _judge(self, target: float) -> None:
        self.target, self.judged = float(target), True
        if not self.overflow and self.buf_t:
            self._stream(np.concatenate(self.buf_t), np.concatenate(self.buf_f))
        self.buf_t, self.buf_f = [], []

    def _stream(self, t: np.ndarray, f: np.ndarray) -> None:
        if self.overflow:
            return
        after = t >= self.t0
        limit = self.band * abs(self.target)
        if self.out_last:
            self.settle_at, self.out_last = float(t[0]), False
        out = np.flatnonzero((np.abs(f - self.target) > limit) & after)
        if len(out):
            self.any_out = True
            if out[-1] == len(t) - 1:
                self.out_last = True
            else:
                self.settle_at = float(t[out[-1] + 1])
        direction = math.copysign(1.0, self.target - self.fd0) if self.target != self.fd0 else 1.0
        excess = direction * (f[after] - self.target)
        if len(excess):
            self.max_excess = max(self.max_excess, float(np.max(excess)))

    def settled_at(self) -> float | None:
        """When (s) the force entered, and stayed in, the band of the value F_d ends at."""
        settle = self.result()[0]
        return None if settle is None else self.t0 + settle

    def result(self) -> tuple[float | None, float | None, float]:
        """(settling time s, overshoot %, target N); None where they do not apply."""
        if self.prev is None:
            return None, None, math.nan
        if not self.judged:  # still moving at the end: no set-point reached
            return None, None, self.prev[2]
        scale = abs(self.target)
        if self.overflow or scale == 0.0:
            return None, None, self.target
        if self.out_last:
            settle = None
        elif not self.any_out:
            settle = 0.0
        else:
            settle = float(self.settle_at - self.t0)
        over = 100.0 * max(0.0, self.max_excess) / scale
        return settle, over, self.target


IMPACT_WINDOW = 0.5   # s after the first contact over which the impact's effort is judged
RELEASE_SHARE = 0.5   # the release: the desired force below this part of its largest so far


class ContactStream:
    """The impact of a unilateral contact, from the plant's contact flags (either axis),
    the true force along the pressing direction n, the desired force along n, the task's
    phase and the effort: first contact (s), the peak force after it (N), the contact
    losses after it while the task presses (bounces: not in the release), the largest |τ|
    (N·m) and |τ̇| (N·m/s) over the IMPACT_WINDOW after it, and how far the force along n
    went below zero in the release (% of the scale). The release is the retract phase and
    every sample whose desired force along n is below RELEASE_SHARE of the largest one so
    far (a press's reference coming down, which the law tracks before it retracts)."""

    def __init__(self, n: tuple[float, float]) -> None:
        self.n = n
        self.first: float | None = None
        self.peak = -math.inf
        self.bounces = 0
        self.touching = False
        self.effort = 0.0
        self.rate = 0.0
        self.release_min: float | None = None
        self.fd_max = -math.inf
        self.prev: tuple[float, float, float] | None = None  # t, τ1, τ2 of the last sample

    def add(self, t: np.ndarray, F: np.ndarray, Fd: np.ndarray, contact: np.ndarray,
            phase: np.ndarray, tau: np.ndarray) -> None:
        """Samples: t (s), F, Fd and contact (n, 2), phase (n,), tau (n, 2); a NaN Fd (a
        sample the controller did not answer) does not move the release."""
        if not len(t):
            return
        touch = np.nan_to_num(contact).max(axis=1) > 0.5
        Fn = F[:, 0] * self.n[0] + F[:, 1] * self.n[1]
        Fdn = Fd[:, 0] * self.n[0] + Fd[:, 1] * self.n[1]
        peak_fd = np.fmax.accumulate(np.concatenate(([self.fd_max], Fdn)))[1:]
        self.fd_max = float(peak_fd[-1])
        rel = (phase == PH_RETRACT) | (Fdn < RELEASE_SHARE * peak_fd)
        if self.first is None:
            on = np.flatnonzero(touch)
            if len(on):
                self.first = float(t[on[0]])
        if self.first is not None:
            after = t >= self.first
            if after.any():
                self.peak = max(self.peak, float(np.nanmax(Fn[after])))
            pressing = after & ~rel
            was = np.concatenate(([self.touching], touch[:-1]))
            self.bounces += int(np.count_nonzero(was & ~touch & pressing))
            win = after & (t <= self.first + IMPACT_WINDOW)
            if win.any():
                self.effort = max(self.effort, float(np.nanmax(np.abs(tau[win]))))
                tt, uu = t, tau
                if self.prev is not None:
                    tt = np.concatenate(([self.prev[0]], t))
                    uu = np.vstack((np.array(self.prev[1:]), tau))
                    win = np.concatenate(([self.prev[0] >= self.first], win))
                rates = np.abs(np.diff(uu, axis=0)) / np.diff(tt)[:, None]
                both = win[1:] & win[:-1]
                if both.any():
                    self.rate = max(self.rate, float(np.nanmax(rates[both])))
            rel = rel & after
            if rel.any():
                low = float(np.nanmin(Fn[rel]))
                self.release_min = (low if self.release_min is None
                                    else min(self.release_min, low))
        self.touching = bool(touch[-1])
        self.prev = (float(t[-1]), float(tau[-1, 0]), float(tau[-1, 1]))

    def result(self, scale: float, settle_at: float | None) -> dict[str, Any]:
        """The impact metrics; ``scale`` (N) is F_d's, ``settle_at`` the absolute time the
        force entered, and stayed in, the 2 % band."""
        if self.first is None:
            return {"first_contact_s": None}
        def pct(v: float | None) -> float | None:
            return None if v is None or not scale else 100.0 * v / scale

        return {
            "first_contact_s": self.first,
            "peak_force_N": self.peak,
            "overshoot_pct": pct(max(0.0, self.peak - scale)),
            "bounces": self.bounces,
            "settling_s": None if settle_at is None else settle_at - self.first,
            "effort_max_Nm": self.effort,
            "effort_rate_max_Nm_per_s": self.rate,
            "release_undershoot_pct": (None if self.release_min is None
                                       else pct(max(0.0, -self.release_min))),
            "touching_at_end": self.touching,
        }


class TrackingStream:
    """RMS and max of e = F − F_d from the first sample with |e| ≤ band·scale (and t ≥
    ``start``) to the end: running sums, not the series."""

    def __init__(self, scale: float, start: float = 0.0, band: float = BAND) -> None:
        self.limit, self.start = band * scale, start
        self.since: float | None = None
        self.n, self.sumsq, self.peak = 0, 0.0, 0.0

    def add(self, t: np.ndarray, e: np.ndarray) -> None:
        """Append samples: t (s) and e (N); NaN errors (no F_d) are skipped."""
        ok = np.isfinite(e)
        if self.since is None:
            inside = np.flatnonzero(ok & (np.abs(e) <= self.limit) & (t >= self.start))
            if not len(inside):
                return
            self.since = float(t[inside[0]])
            t, e, ok = t[inside[0]:], e[inside[0]:], ok[inside[0]:]
        e = e[ok]
        if len(e):
            self.n += len(e)
            self.sumsq += float(np.dot(e, e))
            self.peak = max(self.peak, float(np.max(np.abs(e))))

    def result(self) -> tuple[float | None, float | None, float | None]:
        """(since s, RMS N, max N)."""
        if self.since is None or self.n == 0:
            return None, None, None
        return self.since, math.sqrt(self.sumsq / self.n), self.peak


def fundamental_lag(t: np.ndarray, f: np.ndarray, fd: np.ndarray, hz: float) -> float | None:
    """How far f lags fd (s) at frequency ``hz``: the phase difference of their Fourier
    coefficients over whole periods of the samples (None with less than one period)."""
    if not hz > 0.0 or len(t) < 8:
        return None
    periods = math.floor((t[-1] - t[0]) * hz + 1e-9)
    if periods < 1:
        return None
    keep = t > t[-1] - periods / hz + 1e-9  # whole periods of uniform samples
    tt, a, b = t[keep], f[keep], fd[keep]
    if not (np.all(np.isfinite(a)) and np.all(np.isfinite(b))):
        return None
    w = 2.0 * math.pi * hz
    ph = np.exp(-1j * w * tt)
    ca, cb = np.dot(a - np.mean(a), ph), np.dot(b - np.mean(b), ph)
    if abs(ca) == 0.0 or abs(cb) == 0.0:
        return None
    return float(-np.angle(ca / cb) / w)


def tail_mask(t: np.ndarray, window: float = 1.0) -> np.ndarray:
    """Samples of the last ``window`` s of ``t`` (s)."""
    return t >= t[-1] - window + 1e-12 if len(t) else np.zeros(0, dtype=bool)


def _tail(t: np.ndarray, window: float) -> slice:
    """The last ``window`` s of ``t`` (s, increasing) as a slice: :func:`tail_mask`'s
    samples without copying them."""
    return slice(int(np.searchsorted(t, t[-1] - window + 1e-12)) if len(t) else 0, None)


def peak_to_peak(t: np.ndarray, x: np.ndarray, window: float = 1.0) -> float | None:
    """max − min of ``x`` over the last ``window`` s (unit of ``x``); None without two finite
    samples there."""
    if len(t) < 2:
        return None
    tail = x[_tail(t, window)]
    if len(tail) < 2 or not np.isfinite(tail).all():
        return None
    return float(np.max(tail) - np.min(tail))


def max_rate(t: np.ndarray, x: np.ndarray, window: float = 1.0) -> float | None:
    """The largest |Δx/Δt| between consecutive samples over the last ``window`` s (unit of
    ``x`` per s); None without two finite samples there."""
    if len(t) < 2:
        return None
    m = _tail(t, window)
    tt, xx = t[m], x[m]
    if len(xx) < 2 or not np.isfinite(xx).all():
        return None
    return float(np.max(np.abs(np.diff(xx) / np.diff(tt))))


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
    m = _tail(t, window)
    est, tru = estimate[m], truth[m]
    if np.isnan(est).any():
        has = ~np.isnan(est).any(axis=1)
        est, tru = est[has], tru[has]
    norm = np.linalg.norm(tru, axis=1)
    if not (len(est) and np.isfinite(est).all() and np.isfinite(tru).all()
            and (norm > 0).all()):
        return None, None
    err = 100.0 * np.linalg.norm(est - tru, axis=1) / norm
    return float(np.mean(err)), float(np.max(err))


def loop_metrics(t: np.ndarray, col: Callable[[str], np.ndarray], window: float = 1.0,
                 stiffness: bool = True, K_true: Sequence[float] | None = None,
                 spectral: bool = True) -> dict[str, Any]:
    """What a control engineer reads off the figure, over the last ``window`` s: the
    environment's residual oscillation per axis (peak-to-peak of ẋ_e, m/s, and its dominant
    frequency, Hz), the effort's peak-to-peak (N·m) and largest rate of change (N·m/s) per
    joint and, with ``stiffness`` (an estimate comparable to the true K_e), the mean and
    max of K̂_e's error (% of ‖K_e‖). ``col(name)`` returns a column of ``COLUMNS`` (dxe_x,
    dxe_y, tau_1, tau_2, Khat_*, K_*); ``K_true`` (K_e row-major, N/m), when given, is the
    truth of the rows whose K_* are NaN (a constant environment: a ROS run assembles K_*
    only when it records). Without ``spectral`` the oscillation's frequency is left out
    (None; sweeps do not tabulate it)."""
    env = [{"axis": ax, "velocity_pp_mps": peak_to_peak(t, col(f"dxe_{ax}"), window),
            "frequency_hz": dominant_frequency(t, col(f"dxe_{ax}"), window) if spectral
            else None} for ax in "xy"]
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
            "effort_rate_max_Nm_per_s": [max_rate(t, col(f"tau_{j}"), window)
                                         for j in (1, 2)],
            "stiffness_error_mean_pct": mean, "stiffness_error_max_pct": worst}
