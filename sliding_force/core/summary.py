"""The metrics object of a run (what ``simulate --json`` and ``run --json`` print) and the
run's series; no kernel here, so a process that only watches a run (``run``'s monitor)
computes it without numba.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np

from .kernel.layout import COLUMNS
from .metrics import AxisStream, loop_metrics, tail_mask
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


def summary(result: SimResult, window: float = 1.0) -> dict[str, Any]:
    """The metrics object printed by ``simulate --json`` and ``run --json``."""
    return SummaryStream(result.scenario, window).add(result.data).summary(result)


class SummaryStream:
    """:func:`summary` of rows (COLUMNS order) fed in pieces, in time order, as a run produces
    them: per-axis :class:`~.metrics.AxisStream` and the rows of the last ``window`` s (for
    ``loop_metrics``), not the series."""

    def __init__(self, scenario: Scenario, window: float = 1.0) -> None:
        self.scenario, self.window = scenario, window
        self.tail = np.empty((0, len(COLUMNS)))
        ref = scenario.reference
        self.axes = [AxisStream(ref.final_value()[i], ref.start, window,
                                initial=ref.initial[i]) for i in range(2)]
        self.cols = [COLUMNS.index(f"F_{ax}") for ax in "xy"]
        self.last: np.ndarray | None = None
        self.t_end = 0.0
        self.rows = 0

    def add(self, rows: np.ndarray) -> SummaryStream:
        """Append rows (shape (n, len(COLUMNS))); returns self."""
        if len(rows):
            for axis, c in zip(self.axes, self.cols, strict=True):
                axis.add(rows[:, 0], rows[:, c])
            # the final estimates: the newest row that has them (an unanswered sample has none)
            has = rows[np.isfinite(rows[:, COLUMNS.index("Khat_11")])]
            if len(has):
                self.last = np.array(has[-1])
            elif self.last is None:
                self.last = np.array(rows[-1])
            self.t_end = float(rows[-1, 0])
            self.rows += len(rows)
            tail = np.concatenate((self.tail, rows))
            self.tail = tail[tail_mask(tail[:, 0], self.window)]
        return self

    def summary(self, result: SimResult) -> dict[str, Any]:
        """The metrics object; ``result`` gives the outcome (divergence, wall time, extra)."""
        sc = self.scenario
        axes = []
        for i, (ax, stream) in enumerate(zip("xy", self.axes, strict=True)):
            m = stream.result()
            if result.diverged:
                m = replace(m, steady_state_error_pct=None, settling_time_s=None)
            axes.append({"axis": ax, "desired_N": float(sc.reference.final_value()[i]),
                         **{k: (None if v is None else float(v)) for k, v in m.as_dict().items()}})
        last = self.last

        def mat(prefix: str) -> list[list[float]] | None:
            if last is None:
                return None
            v = [float(last[COLUMNS.index(f"{prefix}_{ij}")]) for ij in ("11", "12", "21", "22")]
            return [v[:2], v[2:]]

        sliding = sc.controller_type == "sliding"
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
            "diverged": result.diverged,
            "diverged_at_s": result.diverged_at,
            "divergence_reason": result.divergence_reason or None,
            "axes": axes,
            "stiffness_estimate": K_hat,
            "stiffness_true": K_true,
            "stiffness_error_pct": rel,
            "uncertainty_bound": D_k,
            "estimator_enabled": sliding and sc.controller.estimator.enabled,
            **loop_metrics(self.tail[:, 0], lambda c: self.tail[:, COLUMNS.index(c)],
                           self.window, sliding and Kt is not None, Kt),
            "wall_time_s": result.wall_time,
            **result.extra,
        }
