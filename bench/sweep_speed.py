"""Sweep throughput: simulated seconds per wall second on 1 .. all cores, and its efficiency
against the compiled loop alone (issues 6, 10 and 27; docs/benchmarks.md, "Sweeps").

    .venv/bin/python bench/sweep_speed.py [--points 1536] [--duration 2] [--workers 1 2]

The sweep: example1.yaml's loop with the three controllers (sliding with its estimator, PI,
admittance) over environment stiffness 1e2–1e5 N/m (log) × damping 0–100 N·s/m, each point
``--duration`` s at 1 kHz. Every configuration runs the same points into a fresh folder
(no resume), maps off; the progress bar is off. ``run_sweep`` is timed as a library call in
this process, which has imported the package (a command-line sweep adds the ≈ 1 s start of
a Python process that imports numba, once).

One worker's loop rate is the 1-worker run's simulated seconds over the sum of its points'
loop times (each point's ``wall_time_s``: the compiled loop alone, not the packing, the
metrics, or the scheduling); efficiency = sweep throughput ÷ (workers × that rate), so 1
means every core does nothing but the loop. The last lines are
``sim_seconds_per_wall_second=``, ``loop_rate=`` and ``efficiency=`` for the largest worker
count.
"""

from __future__ import annotations

import argparse
import math
import os
import platform
import tempfile
import time
from pathlib import Path

import numpy as np

from sliding_force.sweep import load_spec, run_sweep

ROOT = Path(__file__).resolve().parents[1]


def make_spec(folder: Path, points: int, duration: float) -> Path:
    per = max(1, points // 3)
    nd = max(1, int(round(math.sqrt(per / 2))))
    nk = max(1, per // nd)
    damp = [float(f"{v:.3g}") for v in np.linspace(0.0, 100.0, nd)]
    text = (f"name: bench\nbase: {ROOT / 'config/scenarios/example1.yaml'}\n"
            f"duration: {duration}\n"
            "controllers:\n  sliding: {controller.type: sliding}\n"
            "  pi: {controller.type: pi}\n  admittance: {controller.type: admittance}\n"
            f"grid:\n  environment.stiffness: {{log: [1.0e2, 1.0e5], n: {nk}}}\n"
            f"  environment.damping: {damp}\n")
    path = folder / "bench.yaml"
    path.write_text(text)
    return path


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--points", type=int, default=1536, help="about this many points")
    ap.add_argument("--duration", type=float, default=2.0, help="model time per point (s)")
    ap.add_argument("--workers", type=int, nargs="*", default=None,
                    help="worker counts to try (default 1 .. os.cpu_count())")
    args = ap.parse_args()
    workers = args.workers or list(range(1, (os.cpu_count() or 1) + 1))
    print(f"machine: {platform.processor() or platform.machine()}, {os.cpu_count()} cores, "
          f"Python {platform.python_version()}, numpy {np.__version__}")
    with tempfile.TemporaryDirectory() as tmp:
        spec = load_spec(make_spec(Path(tmp), args.points, args.duration))
        n = len(spec.points)
        print(f"sweep: {n} points x {spec.duration:g} s = {n * spec.duration:g} simulated s\n")
        print("| workers | wall s | simulated s per wall s | speed-up over 1 worker | "
              "efficiency |")
        print("|---|---|---|---|---|")
        base = tp = rate = eff = None
        for w in workers:
            out = Path(tmp) / f"w{w}"
            t0 = time.perf_counter()
            res = run_sweep(spec, out, workers=w, progress=False, maps=False)
            wall = time.perf_counter() - t0
            tp = res.simulated_s / wall
            if rate is None:  # one worker's loop rate, from its points' own loop times
                rate = res.simulated_s / sum(r["wall_time_s"] for r in res.rows)
            base = base or tp
            eff = tp / (w * rate)
            print(f"| {w} | {wall:.2f} | {tp:.0f} | {tp / base:.2f} | {eff:.2f} |", flush=True)
        print(f"sim_seconds_per_wall_second={tp:.0f}")
        print(f"loop_rate={rate:.0f}")
        print(f"efficiency={eff:.2f}")


if __name__ == "__main__":
    main()
