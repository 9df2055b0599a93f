"""The coupled plant of eq. 1: cross-checks, energy, and step-halving convergence."""

import random
from dataclasses import replace

import numpy as np
import pytest

from helpers import SCENARIOS, scenario
from sliding_force.core.scenario import load_scenario
from sliding_force.core.simulation import build_loop, simulate


def test_fast_derivative_matches_the_model_objects() -> None:
    sc = scenario(arm__gravity=(0.0, -9.81), arm__mass_model="rod",
                  environment__stiffness_model="saturating",
                  environment__damping=[[3, -1], [-1, 3]], environment__inertia=[[1.5, 0.2],
                                                                                 [0.2, 1.0]])
    plant, _ = build_loop(sc)
    rng = random.Random(0)
    for _ in range(500):
        x = tuple(rng.uniform(-1, 1) for _ in range(8))
        tau = (rng.uniform(-9, 9), rng.uniform(-9, 9))
        assert plant.derivative(x, tau) == pytest.approx(plant.derivative_reference(x, tau),
                                                         rel=1e-10, abs=1e-10)


def test_total_energy_conserved_without_effort_damping_or_gravity() -> None:
    plant, _ = build_loop(scenario())
    x = plant.initial_state()
    x = (x[0] + 0.01, x[1] - 0.02, 0.3, -0.2, 0.004, -0.003, 0.1, 0.05, *x[8:])
    e0 = plant.energy(x)
    x1 = plant.advance(x, (0.0, 0.0), 2.0, 2.5e-4)
    assert plant.energy(x1) == pytest.approx(e0, rel=1e-6)
    assert x1 != x


def test_energy_decreases_with_environment_damping() -> None:
    plant, _ = build_loop(scenario(environment__damping=[[3, -1], [-1, 3]]))
    x = plant.initial_state()
    x = (x[0], x[1], 0.3, -0.2, 0.004, -0.003, 0.1, 0.05, *x[8:])
    energies = [plant.energy(x)]
    for _ in range(20):
        x = plant.advance(x, (0.0, 0.0), 0.05, 2.5e-4)
        energies.append(plant.energy(x))
    assert all(b <= a + 1e-12 for a, b in zip(energies, energies[1:], strict=False))
    assert energies[-1] < 0.9 * energies[0]


def test_rk4_error_shrinks_at_fourth_order_when_the_step_is_halved() -> None:
    plant, _ = build_loop(scenario())
    x0 = plant.initial_state()
    x0 = (x0[0], x0[1], 0.3, -0.2, 0.004, -0.003, 0.1, 0.05, *x0[8:])
    ref = plant.advance(x0, (5.0, -3.0), 0.5, 1.25e-5)
    errs = []
    for h in (1e-3, 5e-4, 2.5e-4):
        x = plant.advance(x0, (5.0, -3.0), 0.5, h)
        errs.append(max(abs(a - b) for a, b in zip(x, ref, strict=True)))
    assert errs[0] / errs[1] > 10 and errs[1] / errs[2] > 10
    assert errs[1] < 1e-5  # at the default 0.5 ms step, over 0.5 s of free motion


def test_closed_loop_unchanged_when_the_step_is_halved() -> None:
    """Stated tolerance: 0.01 N on the force trajectory (0.1 % of F_d) for example 1."""
    sc = load_scenario(SCENARIOS / "example1.yaml")
    a = simulate(sc, duration=4.0)
    b = simulate(replace(sc, integration_step=sc.integration_step / 2), duration=4.0)
    for col in ("F_x", "F_y"):
        assert np.max(np.abs(a.col(col) - b.col(col))) < 0.01
