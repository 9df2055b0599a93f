"""Load the compiled kernel before the first sample (the nodes; `run`'s monitor never does)."""

from __future__ import annotations

from typing import Any

from sliding_force.core import simulation
from sliding_force.core.faults import FaultInjector
from sliding_force.core.law import Sample
from sliding_force.core.reference import ReferenceSignal


def warm_up(scenario: Any) -> None:
    """One throwaway sample through every compiled function a node calls per sample (law,
    plant, contact force, bounds, sensor, faults, the true stiffness), so the first real
    sample does not pay for loading them from numba's cache: each loads on its first call,
    and together they held sample 0 back ~40 ms (measured: the plant's ``first_answer_us``),
    which in realtime every later stamp then trailed the clock by (~1 s to compile on a
    loaded box without a cache)."""
    plant, ctrl = simulation.build_loop(scenario)
    x = plant.initial_state()
    F = plant.contact_force(x)
    simulation.check_bounds(x, F, scenario, plant)
    Fm = plant.sensor.measure(F, 0)
    FaultInjector(scenario.faults, scenario.control_rate,
                  scenario.sensor.delay_periods).apply(0, (*x[:4], 0.0, 0.0), Fm)
    ref = ReferenceSignal(scenario.reference)(0.0)
    ctrl.update(0.0, Sample((x[0], x[1]), (x[2], x[3]), (Fm[0], Fm[1])), ref)
    plant.advance(x, (0.0, 0.0), scenario.period, min(scenario.integration_step, scenario.period))
    plant.stiffness_matrix(x)
