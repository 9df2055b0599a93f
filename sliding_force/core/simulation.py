"""Headless closed loop: the plant integrated between samples, the law sampled at the
control rate with its effort held (zero-order hold), exactly as the ROS nodes run it in
lockstep. The loop itself is kernel/loop.py (compiled); this module packs a scenario into its
arrays, names the columns of its rows and computes the metrics.
"""

from __future__ import annotations

import math
import os
import time
from dataclasses import dataclass, replace
from typing import Any

import numpy as np

from .arm import Arm
from .baselines import AdmittanceController, PIForceController
from .kernel import arm as karm
from .kernel import layout
from .kernel import loop as kloop
from .kernel import plant as kplant
from .kernel.layout import COLUMNS
from .law import SlidingForceController
from .pack import controller_state, fifo, pack_controller, pack_plant, plant_state
from .params import FaultParams
from .plant import Plant, State
from .safety import SafeController
from .scenario import Scenario, ScenarioError
from .sensor import Sensor
from .summary import SimResult, SummaryStream, summary

__all__ = ["COLUMNS", "LoopArrays", "SimResult", "SummaryStream", "build_controller_for",
           "build_loop", "check_bounds", "simulate", "summary"]


Controller = SlidingForceController | PIForceController | AdmittanceController
CONTROLLERS = {"sliding": SlidingForceController, "pi": PIForceController,
               "admittance": AdmittanceController}


def build_controller_for(scenario: Scenario) -> Controller:
    """The controller ``controller.type`` selects: sliding (core/law.py), pi or admittance
    (core/baselines.py), over the same packed parameters as the headless loop."""
    cls = CONTROLLERS[scenario.controller_type]
    return cls(Arm(scenario.model_arm), None, scenario.law_params, scenario.period,
               C=pack_controller(scenario))


def build_loop(scenario: Scenario) -> tuple[Plant, SafeController]:
    """The plant and the selected controller (``SlidingForceController`` by default) behind
    the safety pipeline (gain blending, effort saturation and rate limit: core/safety.py)."""
    plant = Plant(Arm(scenario.arm), Sensor(scenario.sensor), scenario.environment,
                  scenario.limits, scenario.drive)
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
        P = pack_plant(scenario)
        C = pack_controller(scenario)
        return cls(P, C, controller_state(C), plant_state(P, scenario.arm.q0),
                   np.zeros(layout.FS_SIZE), fifo(P))


def check_row_memory(n_rows: int, duration: float, rate: float) -> None:
    """Refuse a run whose rows (n_rows x COLUMNS floats) would not fit in this machine's
    memory, with one line naming the duration and the rate (a ScenarioError)."""
    need = n_rows * len(COLUMNS) * 8
    try:
        have = os.sysconf("SC_PHYS_PAGES") * os.sysconf("SC_PAGE_SIZE")
    except (ValueError, OSError, AttributeError):  # not on this platform: let numpy say
        return
    if need > have:
        raise ScenarioError(f"duration {duration:g} s at {rate:g} Hz is {n_rows:,} samples: "
                            f"their rows need {need / 2**30:,.0f} GiB, more than this "
                            f"machine's {have / 2**30:.1f} GiB of memory")


def simulate(scenario: Scenario, duration: float | None = None,
             control_rate: float | None = None) -> SimResult:
    """Run the sampled closed loop for ``duration`` s (default: the scenario's), faults and
    sensor model included: the compiled loop of kernel/loop.py."""
    if control_rate is not None:
        scenario = replace(scenario, control_rate=float(control_rate))
    duration = scenario.duration if duration is None else float(duration)
    T = scenario.period
    n = int(round(duration / T))
    check_row_memory(n + 1, duration, scenario.control_rate)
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
