"""Core speed: example1.yaml for 10 s of model time, headless.

    .venv/bin/python bench/core_speed.py [SCENARIO] [--duration S]

Prints control periods per second and the factor faster than real time, the median of
``--repeat`` warm runs (the compiled loop loaded from numba's cache, or compiled, by a first
run that is not counted); the last line is ``realtime_factor=<number>``. Goal (issue 10):
>= 500 on the 2-core reference machine.
"""

from __future__ import annotations

import argparse
import platform
import statistics
import time
from pathlib import Path

from sliding_force.core.scenario import load_scenario
from sliding_force.core.simulation import simulate

DEFAULT = Path(__file__).resolve().parents[1] / "config" / "scenarios" / "example1.yaml"


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("scenario", nargs="?", default=str(DEFAULT))
    ap.add_argument("--duration", type=float, default=10.0)
    ap.add_argument("--repeat", type=int, default=7)
    args = ap.parse_args()
    sc = load_scenario(args.scenario)
    simulate(sc, duration=0.01)  # load (or compile) the kernel; not timed
    times = []
    for _ in range(args.repeat):
        t0 = time.perf_counter()
        r = simulate(sc, duration=args.duration)
        times.append(time.perf_counter() - t0)
    best = statistics.median(times)
    periods = len(r.data)
    print(f"machine: {platform.processor() or platform.machine()}, python "
          f"{platform.python_version()}")
    print(f"scenario: {sc.name}, {args.duration:g} s at {sc.control_rate:g} Hz, RK4 step "
          f"{sc.integration_step:g} s, median of {args.repeat} warm runs")
    print(f"wall_s={best:.3f}")
    print(f"periods_per_s={periods / best:.0f}")
    print(f"us_per_period={1e6 * best / periods:.1f}")
    print(f"realtime_factor={args.duration / best:.1f}")


if __name__ == "__main__":
    main()
