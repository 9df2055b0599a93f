"""Compile the kernel into numba's cache once, at install time (`make setup` runs it), so
that no command, node or test process pays for the compilation (docs/benchmarks.md,
"Start-up"). Every entry point the library calls from Python runs once on a tiny input.

    python -m sliding_force.core.warmup
"""

from __future__ import annotations

import shutil
import time
from pathlib import Path

from .faults import FaultInjector, FaultParams
from .kernel.jit import stale_caches
from .law import Sample
from .reference import ReferenceSignal
from .scenario import load_scenario
from .simulation import build_loop, check_bounds, simulate

SCENARIOS = Path(__file__).resolve().parents[2] / "config" / "scenarios"


def warm_simulate() -> None:
    """The whole loop for two periods: loads (or compiles) what ``simulate`` calls."""
    simulate(load_scenario(SCENARIOS / "example1_real_sensor.yaml"), duration=0.002)


def main() -> None:
    for old in stale_caches():  # compiled from older sources: never loaded again
        shutil.rmtree(old, ignore_errors=True)
    t0 = time.perf_counter()
    warm_simulate()
    sc = load_scenario(SCENARIOS / "example1_real_sensor.yaml")
    plant, ctrl = build_loop(sc)                        # what the nodes call per sample
    x = plant.initial_state()
    F = plant.contact_force(x)
    check_bounds(x, F, sc, plant)
    Fm = plant.sensor.measure(F, 0)
    FaultInjector(FaultParams(), sc.control_rate, 1).apply(0, (*x[:4], 0.0, 0.0), Fm)
    ctrl.update(0.0, Sample(x[:2], x[2:4], Fm), ReferenceSignal(sc.reference)(ctrl.lead_time))
    plant.advance(x, (0.0, 0.0), sc.period, sc.integration_step)
    plant.stiffness_matrix(x)
    print(f"kernel compiled and cached in {time.perf_counter() - t0:.1f} s")


if __name__ == "__main__":
    main()
