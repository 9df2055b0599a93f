"""Headless closed loop: the plant integrated between samples, the law sampled at the
control rate with its effort held (zero-order hold), exactly as the ROS nodes run it in
lockstep. The loop itself is kernel/loop.py (compiled); this module packs a scenario into its
arrays, names the columns of its rows and computes the metrics.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np

from .arm import Arm
from .baselines import AdmittanceController, PIForceController
from .faults import FaultParams
from .kernel import arm as karm
from .kernel import layout
from .kernel import loop as kloop
from .kernel import plant as kplant
from .law import SlidingForceController
from .metrics import AxisStream, loop_metrics, tail_mask
from .plant import Plant, State
from .safety import SafeController
from .scenario import Scenario
from .sensor import Sensor

# Columns recorded once per control period.
COLUMNS = (
    "t", "F_x", "F_y", "Fm_x", "Fm_y", "Fd_x", "Fd_y", "xe_x", "xe_y", "dxe_x", "dxe_y",
    "s_x", "s_y", "tau_1", "tau_2", "q_1", "q_2", "dq_1", "dq_2",
    "Khat_11", "Khat_12", "Khat_21", "Khat_22", "Dk_11", "Dk_12", "Dk_21", "Dk_22",
    "e_x", "e_y", "K_11", "K_12", "K_21", "K_22",
)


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


Controller = SlidingForceController | PIForceController | AdmittanceController
CONTROLLERS = {"sliding": SlidingForceController, "pi": PIForceController,
               "admittance": AdmittanceController}


def build_controller_for(scenario: Scenario) -> Controller:
    """The controller ``controller.type`` selects: sliding (core/law.py), pi or admittance
    (core/baselines.py), over the same packed parameters as the headless loop."""
    cls = CONTROLLERS[scenario.controller_type]
    return cls(Arm(scenario.arm), None, scenario.law_params, scenario.period,
               C=layout.pack_controller(scenario))


def build_loop(scenario: Scenario) -> tuple[Plant, SafeController]:
    """The plant and the selected controller (``SlidingForceController`` by default) behind
    the safety pipeline (gain blending, effort saturation and rate limit: core/safety.py)."""
    plant = Plant(Arm(scenario.arm), Sensor(scenario.sensor), scenario.environment,
                  scenario.limits)
    return plant, SafeController(build_controller_for(scenario), scenario.safety,
                                 scenario.period)


BOUND_TEXT = {
    kplant.NON_FINITE: "non-finite state",
    kplant.JOINT_SPEED: "joint speed",
    kplant.DISPLACEMENT: "displacement",
    kplant.FORCE: "force",
}


def bounds_reason(P: np.ndarray, x, F: tuple[float, float], scenario: Scenario) -> str:
    """'' if the state is physical, else the reason it is not (kernel/plant.check_bounds)."""
    xa = np.asarray(x, dtype=float)
    code = kplant.check_bounds(P, xa, F[0], F[1])
    lim = scenario.limits
    if code == kplant.OK:
        return ""
    if code == kplant.JOINT_SPEED:
        v = max(abs(xa[2]), abs(xa[3]))
        return f"joint speed {v:.3g} rad/s > {lim.max_joint_speed:g}"
    if code == kplant.DISPLACEMENT:
        xr = karm.displacement(P, xa[0], xa[1])
        d = max(math.hypot(*xr), math.hypot(xa[4], xa[5]))
        return f"displacement {d:.3g} m > {lim.max_displacement:g}"
    if code == kplant.FORCE:
        return f"force {math.hypot(*F):.3g} N > {lim.max_force:g}"
    return BOUND_TEXT[code]


def check_bounds(x: State, F: tuple[float, float], scenario: Scenario, plant: Plant) -> str:
    """'' if the state is physical, else the reason it is not."""
    return bounds_reason(plant.P, x, F, scenario)


@dataclass
class LoopArrays:
    """Everything the compiled loop reads and updates, packed from one scenario."""

    P: np.ndarray
    C: np.ndarray
    S: np.ndarray
    x: np.ndarray
    FS: np.ndarray
    fifo: np.ndarray

    @classmethod
    def of(cls, scenario: Scenario) -> LoopArrays:
        P = layout.pack_plant(scenario)
        C = layout.pack_controller(scenario)
        q0 = scenario.arm.q0
        return cls(P, C, layout.controller_state(C),
                   np.array([q0[0], q0[1], 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]),
                   np.zeros(layout.FS_SIZE),
                   np.zeros((layout.fifo_capacity(P), layout.FIFO_COLS)))


def simulate(scenario: Scenario, duration: float | None = None,
             control_rate: float | None = None) -> SimResult:
    """Run the sampled closed loop for ``duration`` s (default: the scenario's), faults and
    sensor model included: the compiled loop of kernel/loop.py."""
    if control_rate is not None:
        scenario = replace(scenario, control_rate=float(control_rate))
    duration = scenario.duration if duration is None else float(duration)
    T = scenario.period
    n = int(round(duration / T))
    a = LoopArrays.of(scenario)
    rows = np.empty((n + 1, len(COLUMNS)))
    t0 = time.perf_counter()
    m, code = kloop.run_loop(a.P, a.C, a.S, a.x, a.FS, a.fifo, n, rows)
    wall = time.perf_counter() - t0
    reason, diverged_at = "", None
    if code:
        diverged_at = m * T
        F = kplant.contact_force(a.P, a.x[0], a.x[1], a.x[4], a.x[5])
        reason = bounds_reason(a.P, a.x, F, scenario)
    extra: dict[str, Any] = {}
    if scenario.faults != FaultParams() or scenario.sensor.delay_periods:
        extra["faults"] = {name: int(a.FS[i]) for i, name in
                           enumerate(layout.FAULT_COUNTERS, start=layout.FS_SUPPRESSED)}
    if a.S[layout.S_DROPPED]:
        extra["dropped_samples"] = int(a.S[layout.S_DROPPED])
    return SimResult(scenario, rows[:m], bool(code), diverged_at, reason, wall, extra)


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
