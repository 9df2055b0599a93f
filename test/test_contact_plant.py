"""Unilateral contact in the plant (issue 25): a surface the tool can leave, only pushing,
the switch located inside the integrator (kernel/plant.py)."""

from __future__ import annotations

import numpy as np
import pytest

from helpers import SCENARIOS
from sliding_force.core.arm import Arm
from sliding_force.core.kernel import layout
from sliding_force.core.plant import Plant
from sliding_force.core.scenario import ScenarioError, load_scenario
from sliding_force.core.sensor import Sensor
from sliding_force.core.simulation import simulate

EX1 = SCENARIOS / "example1.yaml"


def free_plant(surface: float, damping: float = 0.0) -> tuple[Plant, tuple[float, ...]]:
    """Example 1's arm and tool, a unilateral surface ``surface`` m ahead on both axes, the
    arm moving toward it: (plant, initial state)."""
    sc = load_scenario(EX1, {"environment.contact": "unilateral",
                             "environment.surface": [surface, surface],
                             "environment.damping": [[damping, 0.0], [0.0, damping]]})
    p = Plant(Arm(sc.arm), Sensor(sc.sensor), sc.environment, sc.limits, sc.drive)
    x = list(p.initial_state())
    # q̇ with the end point moving at (0.1, 0.1) m/s: J q̇ = v (J = [[-1, -1], [1, 0]] at q0)
    x[layout.X_DQ], x[layout.X_DQ + 1] = 0.1, -0.2
    x[layout.X_DXE], x[layout.X_DXE + 1] = 0.1, 0.1
    return p, tuple(x)


def bounce(p: Plant, x: tuple[float, ...], step: float, t: float = 1.0
           ) -> tuple[list[float], list[tuple[float, float]]]:
    energy, modes = [p.energy(x)], []
    for _ in range(int(round(t / 1e-3))):
        x = p.advance(x, (0.0, 0.0), 1e-3, step)
        energy.append(p.energy(x))
        modes.append(tuple(x[layout.X_CONTACT:layout.X_CONTACT + 2]))
    return energy, modes


def test_a_free_bounce_keeps_its_energy_to_the_integrators_order() -> None:
    """No effort, no damping: the tool hits the surface 2 mm ahead, bounces off and comes
    back. The energy is constant to RK4's accuracy, and its error falls ~16x when the step
    halves: the switch is located inside the step, not smeared over it."""
    p, x = free_plant(2e-3)
    energy, modes = bounce(p, x, 5e-4)
    assert (1.0, 1.0) in modes and (0.0, 0.0) in modes[modes.index((1.0, 1.0)):]  # on, off
    e0 = energy[0]
    errs = []
    for h in (5e-4, 2.5e-4, 1.25e-4):
        en, _ = bounce(p, x, h)
        errs.append(max(abs(e - e0) for e in en) / e0)
    assert errs[0] < 1e-6
    assert errs[0] / errs[1] > 10 and errs[1] / errs[2] > 10, errs


def test_the_surface_only_pushes() -> None:
    """With damping, leaving the surface fast would make a spring-damper pull: the contact
    force is clipped at zero, so the tool leaves with less energy than it came, never more."""
    p, x = free_plant(2e-3, damping=50.0)
    energy, modes = bounce(p, x, 5e-4)
    assert all(b <= a + 1e-9 * energy[0] for a, b in zip(energy, energy[1:], strict=False))
    assert energy[-1] < energy[0]


def test_unilateral_at_the_tools_start_is_bilateral_while_it_pushes() -> None:
    base = simulate(load_scenario(EX1), duration=3.0).data
    uni = simulate(load_scenario(EX1, {"environment.contact": "unilateral"}),
                   duration=3.0).data
    touch = slice(layout.R_CONTACT, layout.R_CONTACT + 2)
    assert (uni[:, touch] == 1.0).all() and (base[:, touch] == 0.0).all()  # glued: no flag
    uni[:, touch] = 0.0
    assert np.array_equal(base, uni)


def test_unilateral_contact_refuses_coupled_axes() -> None:
    with pytest.raises(ScenarioError, match="diagonal"):
        load_scenario(SCENARIOS / "example2.yaml", {"environment.contact": "unilateral"})
