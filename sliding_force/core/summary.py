"""The metrics object of a run (what ``simulate --json`` and ``run --json`` print) and the
run's series; no kernel here, so a process that only watches a run (``run``'s monitor)
computes it without numba.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from .kernel.layout import COLUMNS, R_CONTACT, R_F, R_FD, R_KHAT, R_T, R_TASK, R_TAU
from .metrics import (
    AxisMetrics,
    ContactStream,
    SetpointStream,
    TrackingStream,
    fundamental_lag,
    loop_metrics,
)
from .scenario import Scenario


@dataclass
class SimResult:
    """Time series (one row per control period, see COLUMNS) and the run's outcome."""

    scenario: Scenario
    data: np.ndarray
    diverged: bool = False
    diverged_at: float | None = None
    divergence_reason: str = ""
    wall_time: float = 0.0
    extra: dict[str, Any] = field(default_factory=dict)

    def col(self, name: str) -> np.ndarray:
        return self.data[:, COLUMNS.index(name)]


def claims_window(scenario: Scenario) -> float:
    """The window (s) over which a scenario's claims are measured: ``claims.window_s``, else
    the last second."""
    return float(scenario.claims.get("window_s", 1.0))


def summary(result: SimResult, window: float | None = None, spectral: bool = True
            ) -> dict[str, Any]:
    """The metrics object printed by ``simulate --json`` and ``run --json``; ``window`` (s,
    default the scenario's claims window) is the end of the run the window metrics cover;
    without ``spectral`` no oscillation frequency (core/metrics.loop_metrics)."""
    return SummaryStream(result.scenario, window, spectral).add(result.data).summary(result)


class SummaryStream:
    """:func:`summary` of rows (COLUMNS order) fed in pieces, in time order, as a run produces
    them: per-axis set-point and tracking streams (core/metrics.py) and the rows of the last
    ``window`` s, not the series. The desired force is the rows' ``Fd`` (what the controller
    was asked); rows without one (a sample it did not answer) are left out, and a run with
    none at all (a bag recorded without the controller's state topics) is judged against
    the profile's final value."""

    def __init__(self, scenario: Scenario, window: float | None = None,
                 spectral: bool = True) -> None:
        self.scenario, self.spectral = scenario, spectral
        self.window = claims_window(scenario) if window is None else window
        self.tail = np.empty((0, len(COLUMNS)))
        ref = scenario.reference
        self.scale = ref.scale()
        self.setpoints = [SetpointStream(ref.start) for _ in range(2)]
        self.profile_setpoints = [SetpointStream(ref.start) for _ in range(2)]  # no Fd at all
        self.tracking = [TrackingStream(self.scale[i], ref.start) for i in range(2)]
        self.final = ref.final_value()
        self.fd_seen = False
        v = ref.value
        norm = math.hypot(v[0], v[1]) or 1.0
        self.press = (abs(v[0] * v[0] + v[1] * v[1]) ** 0.5, (v[0] / norm, v[1] / norm))
        self.contact = (ContactStream(self.press[1])
                        if scenario.environment.contact == "unilateral" else None)
        self.finite = True
        self.last: np.ndarray | None = None
        self.t_end = 0.0
        self.rows = 0

    def add(self, rows: np.ndarray) -> SummaryStream:
        """Append rows (shape (n, len(COLUMNS))); returns self."""
        if not len(rows):
            return self
        t = rows[:, R_T]
        for i in range(2):
            F, fd = rows[:, R_F + i], rows[:, R_FD + i]
            self.finite = self.finite and bool(np.all(np.isfinite(F)))
            has = np.isfinite(fd)
            if has.all():
                self.setpoints[i].add(t, F, fd)
            elif has.any():
                self.setpoints[i].add(t[has], F[has], fd[has])
            self.fd_seen = self.fd_seen or bool(has.any())
            if not self.fd_seen:
                self.profile_setpoints[i].add(t, F, np.full(len(t), self.final[i]))
            self.tracking[i].add(t, F - fd)
        if self.contact is not None:
            self.contact.add(t, rows[:, R_F:R_F + 2], rows[:, R_FD:R_FD + 2],
                             rows[:, R_CONTACT:R_CONTACT + 2],
                             rows[:, R_TASK], rows[:, R_TAU:R_TAU + 2])
        # the final estimates: the newest row that has them (an unanswered sample has none)
        has = np.flatnonzero(np.isfinite(rows[:, R_KHAT]))
        if len(has):
            self.last = np.array(rows[has[-1]])
        elif self.last is None:
            self.last = np.array(rows[-1])
        self.t_end = float(t[-1])
        self.rows += len(rows)
        tail = np.concatenate((self.tail, rows)) if len(self.tail) else rows
        cut = np.searchsorted(tail[:, R_T], tail[-1, R_T] - self.window + 1e-12)
        self.tail = tail[cut:].copy() if tail is rows else tail[cut:]
        return self

    def axis(self, i: int, diverged: bool) -> AxisMetrics:
        """The metrics of axis i (0: x, 1: y)."""
        if self.rows < 2 or not self.finite:
            return AxisMetrics(None, None, None, None)
        tail = self.tail
        t, F, fd = tail[:, R_T], tail[:, R_F + i], tail[:, R_FD + i]
        stream = self.setpoints[i] if self.fd_seen else self.profile_setpoints[i]
        settle, over, target = stream.result()
        held = fd[np.isfinite(fd)] if self.fd_seen else np.full(1, target)
        sse = None
        if (len(held) and np.all(held == target) and target != 0.0 and math.isfinite(target)
                and not diverged):
            sse = 100.0 * abs(float(np.mean(F)) - target) / abs(target)
        chat = float(np.max(F) - np.min(F))
        scale = self.scale[i]
        m: dict[str, Any] = {"scale_N": scale}
        if self.fd_seen:
            e = (F - fd)[np.isfinite(fd)]
            if len(e):
                m["tracking_rms_N"] = float(np.sqrt(np.mean(e * e)))
                m["tracking_max_N"] = float(np.max(np.abs(e)))
            since, rms, peak = self.tracking[i].result()
            m["tracking_from_s"] = since
            if scale > 0.0:
                pct = {"tracking_rms_pct": m.get("tracking_rms_N"),
                       "tracking_max_pct": m.get("tracking_max_N"),
                       "tracking_rms_after_pct": rms, "tracking_max_after_pct": peak}
                m.update({k: None if v is None else 100.0 * v / scale for k, v in pct.items()})
            ref = self.scenario.reference
            if ref.periodic:
                m["lag_s"] = fundamental_lag(t, F, fd, ref.frequency_hz)
        return AxisMetrics(sse, None if diverged else settle, over, chat,
                           None if not math.isfinite(target) else target, **m)

    def _contact(self) -> dict[str, Any]:
        """The impact metrics (core/metrics.ContactStream): the settling of the worse axis
        from the first contact, in % of |reference.value|."""
        streams = self.setpoints if self.fd_seen else self.profile_setpoints
        at = [s.settled_at() for s in streams]
        return self.contact.result(self.press[0], None if None in at else max(at))

    def summary(self, result: SimResult) -> dict[str, Any]:
        """The metrics object; ``result`` gives the outcome (divergence, wall time, extra)."""
        sc = self.scenario
        axes = [{"axis": ax, **{k: (None if v is None else float(v))
                                for k, v in self.axis(i, result.diverged).as_dict().items()}}
                for i, ax in enumerate("xy")]
        last = self.last

        def mat(prefix: str) -> list[list[float]] | None:
            if last is None:
                return None
            v = [float(last[COLUMNS.index(f"{prefix}_{ij}")]) for ij in ("11", "12", "21", "22")]
            return [v[:2], v[2:]]

        sliding = sc.controller_type == "sliding"
        cols = np.ascontiguousarray(self.tail.T)  # column by column, each contiguous
        K_hat, D_k = (mat("Khat"), mat("Dk")) if sliding else (None, None)
        K_true, rel = None, None
        Kt = (sc.environment.stiffness.matrix_at((0.0, 0.0))
              if sc.environment.stiffness.constant else None)  # row-major, N/m
        if Kt is not None:
            # the truth at the last sample: its K_* (after a fault's stiffness step), or the
            # scenario's where the row has none (a ROS run that does not assemble K_*)
            now = mat("K")
            K_true = (now if now is not None and np.isfinite(now).all()
                      else [[Kt[0], Kt[1]], [Kt[2], Kt[3]]])
            if K_hat is not None:
                rel = 100.0 * float(np.linalg.norm(np.array(K_hat) - np.array(K_true))
                                    / np.linalg.norm(np.array(K_true)))
        return {
            "scenario": sc.name,
            **({} if sliding else {"controller_type": sc.controller_type}),
            "duration_s": self.t_end,
            "control_rate_hz": sc.control_rate,
            "window_s": self.window,
            "diverged": result.diverged,
            "diverged_at_s": result.diverged_at,
            "divergence_reason": result.divergence_reason or None,
            "axes": axes,
            "stiffness_estimate": K_hat,
            "stiffness_true": K_true,
            "stiffness_error_pct": rel,
            "uncertainty_bound": D_k,
            **({} if self.contact is None else {"contact": self._contact()}),
            "estimator_enabled": sliding and sc.controller.estimator.enabled,
            **loop_metrics(cols[R_T], lambda c: cols[COLUMNS.index(c)], self.window,
                           sliding and Kt is not None, Kt, self.spectral),
            "wall_time_s": result.wall_time,
            **result.extra,
        }
