"""Both plants (core/plant.Plant and MuJoCo's, mujoco_plant.py) driven by one effort
sequence, sampled once per control period, and their differences.

An effort sequence is an (n, 2) array in N·m: row k is held over [t_k, t_k+1] (zero-order
hold). A run is the joint angles q (rad) and the true contact force F_s (N) at t_0 … t_n.
The cases (scenario, overrides, MuJoCo's sensor spring) are those of
test/test_mujoco_crosscheck.py and bench/engines.py.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from mujoco_plant import MujocoPlant
from sliding_force.core.arm import Arm
from sliding_force.core.plant import Plant
from sliding_force.core.scenario import Scenario, load_scenario
from sliding_force.core.sensor import Sensor
from sliding_force.core.simulation import SimResult, simulate

SCENARIOS = Path(__file__).resolve().parents[2] / "config" / "scenarios"
GRAVITY_ROD = {"arm.mass_model": "rod", "arm.gravity": [0.0, -9.81]}  # vertical plane
DAMPING = {"environment.damping": [[30.0, 0.0], [0.0, 30.0]]}  # C_e > 0, N·s/m
DAMPED = {**DAMPING, "environment.inertia": [[1.0, 0.0], [0.0, 1.5]]}  # and H_e not scalar
ROTATED_SENSOR = {"sensor.stiffness": [1.0e4, 2.0e4], "sensor.angle": 0.3}
# name: (scenario file, overrides, MuJoCo's sensor spring)
OPEN_LOOP_CASES = {
    "example1-tendon": ("example1", {}, "tendon"),
    "example1-callback": ("example1", {}, "callback"),
    "gravity-rod": ("example1", GRAVITY_ROD, "auto"),
    "damped": ("example1", DAMPED, "auto"),
    "rotated-sensor": ("example1", ROTATED_SENSOR, "callback"),
}
CLOSED_LOOP_CASES = {
    "example1": ("example1", {}, "auto"),
    "real-sensor": ("example1_real_sensor", {}, "auto"),
    "real-sensor-gravity-rod": ("example1_real_sensor", GRAVITY_ROD, "auto"),
    "real-sensor-damped": ("example1_real_sensor", DAMPING, "auto"),
}

ONE_PERCENT_OFF = {  # example1's values × 1.01, one at a time
    "link masses": {"arm.masses": [10.1, 10.1]},
    "link 2 length": {"arm.lengths": [1.0, 1.01]},
    "sensor stiffness": {"sensor.stiffness": [1.01e4, 1.01e4]},
    "tool inertia": {"environment.inertia": [[1.01, 0.0], [0.0, 1.01]]},
    "environment stiffness": {"environment.stiffness": [[1010.0, 0.0], [0.0, 1010.0]]},
}

@dataclass(frozen=True)
class Run:
    """Samples 0..n: q (n+1, 2) in rad, F (n+1, 2) in N."""

    q: np.ndarray
    F: np.ndarray


def max_differences(a: Run, b: Run) -> tuple[float, float]:
    """(max |Δq| in rad, max |ΔF_s| in N) over every sample and both axes."""
    return float(np.max(np.abs(a.q - b.q))), float(np.max(np.abs(a.F - b.F)))


def differences(sc: Scenario, efforts: np.ndarray, mj_sc: Scenario | None = None,
                **mujoco_plant: object) -> tuple[float, float]:
    """max_differences between our plant of ``sc`` and MuJoCo's of ``mj_sc`` (default
    ``sc``; ``mujoco_plant`` goes to MujocoPlant) over ``efforts``."""
    mj = MujocoPlant(sc if mj_sc is None else mj_sc, **mujoco_plant)
    return max_differences(run_ours(sc, efforts), run_mujoco(mj, efforts, sc.period))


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


def example(name: str, overrides: dict | None = None) -> Scenario:
    """config/scenarios/<name>.yaml with dotted ``overrides``."""
    return load_scenario(SCENARIOS / f"{name}.yaml", overrides or None)


def open_loop(sc: Scenario, duration: float) -> np.ndarray:
    """open_loop_efforts on top of the gravity torque at q0 (the arm stays near its pose)."""
    return open_loop_efforts(duration, sc.period, Arm(sc.arm).gravity_torque(sc.arm.q0))


def case_run(case: tuple[str, dict, str], closed_loop: bool, duration: float
             ) -> tuple[Scenario, np.ndarray, SimResult | None]:
    """A case's scenario, its effort sequence and, in closed loop, the run they come from."""
    sc = example(case[0], case[1])
    if not closed_loop:
        return sc, open_loop(sc, duration), None
    result = simulate(sc, duration=duration)
    return sc, applied_efforts(result), result


def convergence(sc: Scenario, efforts: np.ndarray, divisions: tuple[int, ...] = (1, 2, 4),
                reference_division: int = 32) -> list[tuple[float, tuple, tuple, tuple]]:
    """Per step h = integration_step / division: (h, ours' and MuJoCo's max differences from
    our plant at integration_step / reference_division, and their difference from each
    other)."""
    reference = run_ours(sc, efforts, step=sc.integration_step / reference_division)
    rows = []
    for s in divisions:
        h = sc.integration_step / s
        ours = run_ours(sc, efforts, step=h)
        mj = run_mujoco(MujocoPlant(sc, step=h), efforts, sc.period)
        rows.append((h, max_differences(ours, reference), max_differences(mj, reference),
                     max_differences(ours, mj)))
    return rows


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
