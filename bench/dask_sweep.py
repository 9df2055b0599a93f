"""Sweeps on Dask against the plain local run (issue 14; results in docs/benchmarks.md,
"Sweeps on Dask").

    .venv/bin/python bench/dask_sweep.py [--points 1536] [--duration 2] [--skip-tcp]

1. The same sweep (bench/sweep_speed.py's: three controllers over stiffness × damping) on 2
   plain worker processes and on ``--dask local:2``: the rows must agree but for wall times;
   the throughput ratio (cluster start-up excluded, and included).
2. Per-task overhead on the LocalCluster: 1,000 empty tasks, and a 256-point sweep with 1
   point per task against the default batches.
3. A scheduler and 2 workers started as separate processes (``dask scheduler``,
   ``dask worker``) on 127.0.0.1, the sweep through
   ``sliding-force sweep --dask tcp://127.0.0.1:PORT``; its rows against the plain run's.
4. The projected wall time of a 100,000-point map on 10 and 100 workers from the measured
   per-point time and per-task overhead.
Everything listens on 127.0.0.1 only.
"""

from __future__ import annotations

import argparse
import csv
import os
import socket
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from sweep_speed import make_spec

from sliding_force.sweep import load_spec, run_sweep
from sliding_force.sweep.backends import DaskBackend
from sliding_force.sweep.runner import batches

BIN = Path(sys.executable).parent


def _rows(rows: list[dict]) -> list[dict]:
    return [{k: v for k, v in r.items() if k != "wall_time_s"} for r in rows]


def _csv_rows(path: Path) -> list[dict]:
    with path.open() as fh:
        return [{k: v for k, v in r.items() if k != "wall_time_s"} for r in csv.DictReader(fh)]


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _noop(x: int) -> int:
    return x


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--points", type=int, default=1536)
    ap.add_argument("--duration", type=float, default=2.0)
    ap.add_argument("--skip-tcp", action="store_true")
    args = ap.parse_args()
    print(f"{os.cpu_count()} cores, load average {os.getloadavg()[0]:.1f} at start")
    with tempfile.TemporaryDirectory() as tmp:
        tmp_p = Path(tmp)
        spec_path = make_spec(tmp_p, args.points, args.duration)
        spec = load_spec(spec_path)
        n = len(spec.points)
        print(f"sweep: {n} points x {spec.duration:g} s\n")
        plain = run_sweep(spec, tmp_p / "plain", workers=2, progress=False, maps=False)
        print(f"plain 2 workers: {plain.wall_s:.1f} s, {plain.throughput:.0f} sim s/s")
        t0 = time.perf_counter()
        with DaskBackend("local:2") as b:
            start = time.perf_counter() - t0
            res = run_sweep(spec, tmp_p / "dask", progress=False, maps=False, backend=b)
            same = _rows(res.rows) == _rows(plain.rows)
            print(f"dask local:2: start-up {start:.1f} s, sweep {res.wall_s:.1f} s, "
                  f"{res.throughput:.0f} sim s/s; same rows: {same}")
            print(f"throughput ratio dask/plain: {res.throughput / plain.throughput:.2f} "
                  f"(with start-up: {plain.wall_s / (res.wall_s + start):.2f})")
            t1 = time.perf_counter()
            b.client.gather(b.client.map(_noop, range(1000), pure=False))
            noop = (time.perf_counter() - t1) / 1000
            (tmp_p / "small").mkdir()
            small = load_spec(make_spec(tmp_p / "small", 256, args.duration))
            m = len(small.points)
            dflt = run_sweep(small, tmp_p / "small_auto", progress=False, maps=False,
                             backend=b)
            one = run_sweep(small, tmp_p / "small_b1", progress=False, maps=False, backend=b,
                            batch_size=1)
            n_default = len(batches(list(range(m)), 2, None))
            per_task = (one.wall_s - dflt.wall_s) / (m - n_default)
            print(f"per-task overhead: {1e3 * noop:.2f} ms per empty task (1,000 tasks); "
                  f"{1e3 * per_task:.2f} ms per extra task ({m} points: {dflt.wall_s:.1f} s in "
                  f"{n_default} tasks, {one.wall_s:.1f} s in {m})")
        per_point = res.wall_s * 2 / n        # worker-seconds per point
        print(f"per worker: {n / res.wall_s / 2:.1f} points/s, "
              f"{res.throughput / 2:.0f} sim s per wall s")
        if not args.skip_tcp:
            port = _free_port()
            env = dict(os.environ, PYTHONUNBUFFERED="1",
                       DASK_DISTRIBUTED__WORKER__PROFILE__ENABLED="False")
            # every listening port on loopback, the HTTP (dashboard) servers included
            procs = [subprocess.Popen([BIN / "dask", "scheduler", "--host", "127.0.0.1",
                                       "--port", str(port), "--no-dashboard",
                                       "--dashboard-address", "127.0.0.1:0"], env=env,
                                      stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)]
            time.sleep(2.0)
            for _ in range(2):
                procs.append(subprocess.Popen(
                    [BIN / "dask", "worker", f"tcp://127.0.0.1:{port}", "--host", "127.0.0.1",
                     "--nworkers", "1", "--nthreads", "1", "--no-dashboard",
                     "--dashboard-address", "127.0.0.1:0"], env=env,
                    stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL))
            try:
                t2 = time.perf_counter()
                out = tmp_p / "tcp"
                cp = subprocess.run([BIN / "sliding-force", "sweep", str(spec_path), "--dask",
                                     f"tcp://127.0.0.1:{port}", "--out", str(out), "--quiet",
                                     "--no-maps"], capture_output=True, text=True, env=env,
                                    timeout=1800)
                wall = time.perf_counter() - t2
                plain_csv = _csv_rows(tmp_p / "plain" / "results.csv")
                ok = cp.returncode == 0 and _csv_rows(out / "results.csv") == plain_csv
                print(f"tcp scheduler + 2 `dask worker` processes: exit {cp.returncode}, "
                      f"{wall:.1f} s (command, including connection and spec loading); "
                      f"same rows: {ok}\n  {cp.stdout.strip().splitlines()[0]}")
            finally:
                for p in procs[::-1]:
                    p.terminate()
                for p in procs:
                    p.wait(timeout=30)
        big, batch = 100_000, 64
        tasks = big / batch
        print("\nprojection, 100,000 points of this kind "
              f"({1e3 * per_point:.1f} worker-ms each), {batch} points per task:")
        for w in (10, 100):
            compute_s = big * per_point / w
            sched_s = tasks * noop            # the scheduler handles tasks one after another
            print(f"  {w} workers: {compute_s:.0f} s of compute per worker + "
                  f"{tasks * per_task / w:.1f} s of task overhead per worker; the scheduler "
                  f"needs {sched_s:.1f} s for {tasks:.0f} tasks -> about "
                  f"{max(compute_s + tasks * per_task / w, sched_s):.0f} s")


if __name__ == "__main__":
    main()
