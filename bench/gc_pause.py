"""Collector pauses of a node process, before and after ``nodes.heap.freeze``
(docs/benchmarks_earlier.md, "Collector pauses").

    .venv/bin/python bench/gc_pause.py [--repeats 5]

Builds what a composed node process holds (rclpy, both nodes' modules, the compiled kernel
with one closed-loop run of example1_real_sensor), then times full collections
(``gc.collect()``) and young ones (generation 0) before and after freezing; prints the
medians and the objects frozen. The last lines are ``<measure>=<value>``.
"""

from __future__ import annotations

import argparse
import gc
import os
import statistics
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))


def timed(generation: int, repeats: int) -> float:
    """Median duration (ms) of ``repeats`` collections of ``generation``."""
    out = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        gc.collect(generation)
        out.append((time.perf_counter() - t0) * 1e3)
    return statistics.median(out)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=5)
    a = ap.parse_args()
    import rclpy  # noqa: F401

    from sliding_force.core.scenario import load_scenario
    from sliding_force.core.simulation import simulate
    from sliding_force.nodes import controller_node, heap, plant_node  # noqa: F401

    simulate(load_scenario(ROOT / "config" / "scenarios" / "example1_real_sensor.yaml"),
             duration=0.1)
    n = len(gc.get_objects())
    full, young = timed(2, a.repeats), timed(0, a.repeats)
    frozen = heap.freeze()
    heap.PAUSES.stop()
    full_f, young_f = timed(2, a.repeats), timed(0, a.repeats)
    print(f"load {os.getloadavg()[0]:.2f}; {n} objects tracked, {frozen} frozen")
    print(f"full collection median {full:.2f} ms before, {full_f * 1e3:.1f} us after freezing")
    print(f"young collection median {young * 1e3:.1f} us before, {young_f * 1e3:.1f} us after")
    print(f"full_ms={full:.2f}\nfull_frozen_us={full_f * 1e3:.1f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
