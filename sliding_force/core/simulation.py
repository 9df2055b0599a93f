"""Headless closed loop: the plant integrated between samples, the law sampled at the
control rate with its effort held (zero-order hold), exactly as the ROS nodes run it.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np

from .arm import Arm
from .baselines import AdmittanceController, PIForceController
from .law import Sample, SlidingForceController
from .metrics import axis_metrics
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


def build_controller_for(scenario: Scenario, K_s: tuple[float, float, float, float]
                         ) -> Controller:
    """The controller ``controller.type`` selects: sliding (core/law.py), pi or admittance
    (core/baselines.py), with its own Arm model."""
    arm, T, kind = Arm(scenario.arm), scenario.period, scenario.controller_type
    if kind == "pi":
        return PIForceController(arm, K_s, scenario.pi, T)
    if kind == "admittance":
        return AdmittanceController(arm, K_s, scenario.admittance, T)
    return SlidingForceController(arm, K_s, scenario.controller, T)


def build_loop(scenario: Scenario) -> tuple[Plant, Controller]:
    """The plant and the selected controller (``SlidingForceController`` by default) behind
    the safety pipeline (gain blending, effort saturation and rate limit: core/safety.py)."""
    arm = Arm(scenario.arm)
    sensor = Sensor(scenario.sensor)
    plant = Plant(arm, sensor, scenario.environment)
    law = build_controller_for(scenario, sensor.K_s)
    return plant, SafeController(law, scenario.safety, scenario.period)


def check_bounds(x: State, F: tuple[float, float], scenario: Scenario, plant: Plant) -> str:
    """'' if the state is physical, else the reason it is not."""
    lim = scenario.limits
    if not all(math.isfinite(v) for v in x) or not all(math.isfinite(v) for v in F):
        return "non-finite state"
    if max(abs(x[2]), abs(x[3])) > lim.max_joint_speed:
        return f"joint speed {max(abs(x[2]), abs(x[3])):.3g} rad/s > {lim.max_joint_speed:g}"
    xr = plant.arm.displacement((x[0], x[1]))
    d = max(math.hypot(*xr), math.hypot(x[4], x[5]))
    if d > lim.max_displacement:
        return f"displacement {d:.3g} m > {lim.max_displacement:g}"
    if math.hypot(*F) > lim.max_force:
        return f"force {math.hypot(*F):.3g} N > {lim.max_force:g}"
    return ""


def simulate(scenario: Scenario, duration: float | None = None,
             control_rate: float | None = None) -> SimResult:
    """Run the sampled closed loop for ``duration`` s (default: the scenario's)."""
    if control_rate is not None:
        scenario = replace(scenario, control_rate=float(control_rate))
    duration = scenario.duration if duration is None else float(duration)
    plant, ctrl = build_loop(scenario)
    T = scenario.period
    n = int(round(duration / T))
    step = min(scenario.integration_step, T)
    ref = scenario.reference
    env = scenario.environment
    sensor = plant.sensor
    x = plant.initial_state()
    rows: list[tuple[float, ...]] = []
    diverged_at, reason = None, ""
    t0 = time.perf_counter()
    for k in range(n + 1):
        t = k * T
        F = plant.contact_force(x)
        reason = check_bounds(x, F, scenario, plant)
        if reason:
            diverged_at = t
            break
        Fm = sensor.measure(F)
        out = ctrl.update(t, Sample((x[0], x[1]), (x[2], x[3]), Fm), ref(t))
        Kt = env.stiffness.matrix_at((x[4], x[5]))
        rows.append((t, F[0], F[1], Fm[0], Fm[1], out.F_d[0], out.F_d[1], x[4], x[5], x[6], x[7],
                     out.s[0], out.s[1], out.tau[0], out.tau[1], x[0], x[1], x[2], x[3],
                     *out.K_hat, *out.D_k, *out.estimator_error, *Kt))
        if k < n:
            x = plant.advance(x, out.tau, T, step)
    wall = time.perf_counter() - t0
    data = np.array(rows, dtype=float).reshape(-1, len(COLUMNS))
    return SimResult(scenario, data, diverged_at is not None, diverged_at, reason, wall)


def summary(result: SimResult, window: float = 1.0) -> dict[str, Any]:
    """The metrics object printed by ``simulate --json`` and ``run --json``."""
    sc = result.scenario
    ref = sc.reference
    t = result.col("t")
    axes = []
    for i, ax in enumerate("xy"):
        target = ref.final_value()[i]
        m = axis_metrics(t, result.col(f"F_{ax}"), target, ref.start, window,
                         initial=ref.initial[i])
        if result.diverged:
            m = replace(m, steady_state_error_pct=None, settling_time_s=None)
        axes.append({"axis": ax, "desired_N": float(target),
                     **{k: (None if v is None else float(v)) for k, v in m.as_dict().items()}})
    last = result.data[-1] if len(result.data) else None

    def mat(prefix: str) -> list[list[float]] | None:
        if last is None:
            return None
        v = [float(last[COLUMNS.index(f"{prefix}_{ij}")]) for ij in ("11", "12", "21", "22")]
        return [v[:2], v[2:]]

    sliding = sc.controller_type == "sliding"
    K_hat, D_k = (mat("Khat"), mat("Dk")) if sliding else (None, None)
    K_true, rel = None, None
    if sc.environment.stiffness.constant:
        Kt = sc.environment.stiffness.matrix_at((0.0, 0.0))
        K_true = [[Kt[0], Kt[1]], [Kt[2], Kt[3]]]
        if K_hat is not None:
            rel = 100.0 * float(np.linalg.norm(np.array(K_hat) - np.array(K_true))
                                / np.linalg.norm(np.array(K_true)))
    return {
        "scenario": sc.name,
        **({} if sliding else {"controller_type": sc.controller_type}),
        "duration_s": float(t[-1]) if len(t) else 0.0,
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
        "wall_time_s": result.wall_time,
        **result.extra,
    }
