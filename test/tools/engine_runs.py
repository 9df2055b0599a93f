"""Both plants (core/plant.Plant and MuJoCo's, mujoco_plant.py) driven by one effort
sequence, sampled once per control period, and their differences.

An effort sequence is an (n, 2) array in N·m: row k is held over [t_k, t_k+1] (zero-order
hold). A run is the joint angles q (rad) and the true contact force F_s (N) at t_0 … t_n.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from mujoco_plant import MujocoPlant
from sliding_force.core.arm import Arm
from sliding_force.core.plant import Plant
from sliding_force.core.scenario import Scenario
from sliding_force.core.sensor import Sensor
from sliding_force.core.simulation import SimResult


@dataclass(frozen=True)
class Run:
    """Samples 0..n: q (n+1, 2) in rad, F (n+1, 2) in N."""

    q: np.ndarray
    F: np.ndarray


def max_differences(a: Run, b: Run) -> tuple[float, float]:
    """(max |Δq| in rad, max |ΔF_s| in N) over every sample and both axes."""
    return float(np.max(np.abs(a.q - b.q))), float(np.max(np.abs(a.F - b.F)))


def open_loop_efforts(duration: float, period: float,
                      offset: tuple[float, float] = (0.0, 0.0)) -> np.ndarray:
    """Steps and sines on both joints (N·m), sampled at the period's starts, plus a
    constant ``offset`` (e.g. the gravity torque at q0, so the arm stays near its pose)."""
    n = round(duration / period)
    u = np.empty((n, 2))
    for k in range(n):
        t = k * period
        u[k, 0] = offset[0] + 20.0 * math.sin(2 * math.pi * 3.0 * t) + (5.0 if t >= 0.2 else 0.0)
        u[k, 1] = offset[1] - 10.0 * math.cos(2 * math.pi * 5.0 * t) - (8.0 if t >= 0.5 else 0.0)
    return u


def applied_efforts(result: SimResult) -> np.ndarray:
    """The efforts the plant applied over each period of a closed-loop run: the row's
    ``tau`` is held after sample k and, with a declared actuation delay of d periods, acts
    over [t_(k+d), t_(k+d+1)] (zero before), as kernel/loop.py applies it."""
    tau = np.column_stack((result.col("tau_1"), result.col("tau_2")))[:-1]
    d = result.scenario.actuation_delay
    applied = np.zeros_like(tau)
    applied[d:] = tau[:len(tau) - d]
    return applied


def recorded(result: SimResult) -> Run:
    """The closed loop's own samples of q and the true F_s."""
    return Run(np.column_stack((result.col("q_1"), result.col("q_2"))),
               np.column_stack((result.col("F_x"), result.col("F_y"))))


def run_ours(sc: Scenario, efforts: np.ndarray, step: float | None = None) -> Run:
    """core/plant.Plant (RK4 at ``step`` s, default the scenario's) over ``efforts``."""
    plant = Plant(Arm(sc.arm), Sensor(sc.sensor), sc.environment, sc.limits)
    T, h = sc.period, sc.integration_step if step is None else step
    x = plant.initial_state()
    q, F = np.empty((len(efforts) + 1, 2)), np.empty((len(efforts) + 1, 2))
    q[0], F[0] = x[:2], plant.contact_force(x)
    for k, tau in enumerate(efforts):
        x = plant.advance(x, (tau[0], tau[1]), T, h)
        q[k + 1], F[k + 1] = x[:2], plant.contact_force(x)
    return Run(q, F)


def run_mujoco(plant: MujocoPlant, efforts: np.ndarray, period: float) -> Run:
    """A MujocoPlant from its initial state over ``efforts`` held for ``period`` s each."""
    plant.reset()
    q, F = np.empty((len(efforts) + 1, 2)), np.empty((len(efforts) + 1, 2))
    q[0], F[0] = plant.state()[:2], plant.contact_force()
    for k, tau in enumerate(efforts):
        plant.advance((tau[0], tau[1]), period)
        q[k + 1], F[k + 1] = plant.state()[:2], plant.contact_force()
    return Run(q, F)
