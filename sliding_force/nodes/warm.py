"""Load the compiled kernel before the first sample (the nodes; `run`'s monitor never does)."""

from __future__ import annotations

from typing import Any

from sliding_force.core import simulation
from sliding_force.core.law import Sample
from sliding_force.core.reference import ReferenceSignal


def warm_up(scenario: Any) -> None:
    """One throwaway period of the compiled loop (law and plant), so the first real sample
    does not pay for loading or compiling the kernel (~1 s on a loaded box: a realtime run's
    first periods, or a sensor's first samples, would be lost to it)."""
    plant, ctrl = simulation.build_loop(scenario)
    x = plant.initial_state()
    ref = ReferenceSignal(scenario.reference)(0.0)
    ctrl.update(0.0, Sample((x[0], x[1]), (x[2], x[3]), (0.0, 0.0)), ref)
    plant.advance(x, (0.0, 0.0), scenario.period, min(scenario.integration_step, scenario.period))
