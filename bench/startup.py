"""Start-up cost of the compiled loop: the first run after a fresh install (numba compiles the
kernel and writes its cache) and a later run (loaded from the cache), each as a whole process.

    .venv/bin/python bench/startup.py [--repeat 3]

Each process imports the core and simulates 0.01 s of example1.yaml. The fresh-install case
points ``NUMBA_CACHE_DIR`` at an empty folder; the cached case reuses it. Prints the median
of ``--repeat`` processes each; the last lines are ``compile_s=`` and ``cached_s=``.
Goals (issue 10): <= 15 s and <= 1 s of start-up.
"""

from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
CODE = ("from sliding_force.core.scenario import load_scenario; "
        "from sliding_force.core.simulation import simulate; "
        f"simulate(load_scenario({str(ROOT / 'config/scenarios/example1.yaml')!r}), 0.01)")


def _run(cache: str) -> float:
    env = dict(os.environ, NUMBA_CACHE_DIR=cache)
    t0 = time.perf_counter()
    subprocess.run([sys.executable, "-c", CODE], env=env, check=True)
    return time.perf_counter() - t0


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=3)
    args = ap.parse_args()
    fresh, cached = [], []
    for _ in range(args.repeat):
        with tempfile.TemporaryDirectory() as cache:
            fresh.append(_run(cache))
            cached.append(_run(cache))
    base = _run_import_only()
    print(f"python -c 'import rclpy-free core' alone: {base:.2f} s")
    print(f"compile_s={statistics.median(fresh):.2f}")
    print(f"cached_s={statistics.median(cached):.2f}")


def _run_import_only() -> float:
    t0 = time.perf_counter()
    subprocess.run([sys.executable, "-c", "import numpy, yaml, scipy"], check=True)
    return time.perf_counter() - t0


if __name__ == "__main__":
    main()
