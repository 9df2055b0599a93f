"""Small builders shared by the core tests."""

from pathlib import Path

import numpy as np

from sliding_force.core.scenario import Scenario, build_scenario, load_scenario, validate_values

ROOT = Path(__file__).resolve().parents[1]
SCENARIOS = ROOT / "config" / "scenarios"


def scenario(**overrides: object) -> Scenario:
    """Defaults overlaid with dotted overrides given as keyword args (dots as '__')."""
    flat = {k.replace("__", "."): v for k, v in overrides.items()}
    return build_scenario(validate_values(flat, "test"), "test")


def run_rows(path: Path, over: dict, duration: float) -> tuple[np.ndarray, np.ndarray]:
    """The compiled loop on scenario ``path`` with ``over`` for ``duration`` s: (its rows,
    the controller state S after it); the loop must not leave its bounds."""
    from sliding_force.core.kernel.loop import run_loop
    from sliding_force.core.simulation import COLUMNS, LoopArrays

    sc = load_scenario(path, over)
    a = LoopArrays.of(sc)
    n = int(round(duration * sc.control_rate))
    rows = np.empty((n + 1, len(COLUMNS)))
    m, code = run_loop(a.P, a.C, a.S, a.x, a.FS, a.fifo, n, rows)
    assert code == 0
    return rows[:m], a.S
