"""Sweeps on Dask against the plain local run (issue 14; results in docs/benchmarks_earlier.md,
"Sweeps on Dask").

    .venv/bin/python bench/dask_sweep.py [--repeats 5] [--skip-idle] [--skip-overhead]
                                         [--skip-tcp]

1. The goal: one 1,000-point sweep (the sliding and PI controllers of example1.yaml × 25
   stiffnesses 1e2-1e5 N/m × 20 dampings 0-100 N·s/m, 2 s each at 1 kHz) on 2 plain worker
   processes and on ``--dask local:2``. Every run is a fresh process (``--child``), as a
   user's command is; the two run in pairs, in alternating order. Per pair, the throughput
   ratio Dask / plain twice: the sweep alone (``run_sweep``; the plain pool starts inside it,
   the cluster is already up with warm workers) and the whole run (back-end start-up,
   sweep and shut-down). Median and range over the pairs; every run's rows must equal the
   first plain run's but for wall times.
2. Dask's housekeeping at idle: CPU seconds in 10 s of the client process (scheduler,
   nannies, client) and of each worker, with Dask's periods and with ``QUIET_HOUSEKEEPING``.
3. Per-task overhead on the LocalCluster: 1,000 empty tasks, and a 256-point sweep with 1
   point per task against the default batches; then the projection of a 100,000-point map
   on 10 and 100 workers from it and the per-point cost of part 1.
4. A scheduler and 2 workers started as separate processes (``dask scheduler``,
   ``dask worker``) on 127.0.0.1, the sweep through
   ``sliding-force sweep --dask tcp://127.0.0.1:PORT``; its rows against the plain run's.
Everything listens on 127.0.0.1 only.
"""

from __future__ import annotations

import argparse
import csv
import json
import os
import resource
import socket
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from sliding_force.sweep import load_spec, run_sweep
from sliding_force.sweep.backends import QUIET_HOUSEKEEPING, DaskBackend, LocalBackend
from sliding_force.sweep.runner import batches

BIN = Path(sys.executable).parent
ROOT = Path(__file__).resolve().parents[1]
DASK_DEFAULTS = {"distributed.worker.profile.enabled": False}   # Dask's periods, no profiler


def make_spec(folder: Path, duration: float = 2.0, nk: int = 25, nd: int = 20) -> Path:
    """2 controllers × nk stiffnesses × nd dampings (1,000 points by default)."""
    damp = [round(100.0 * i / (nd - 1), 3) for i in range(nd)]
    path = folder / "bench.yaml"
    path.write_text(f"name: bench\nbase: {ROOT / 'config/scenarios/example1.yaml'}\n"
                    f"duration: {duration}\ncontrollers:\n"
                    "  sliding: {controller.type: sliding}\n  pi: {controller.type: pi}\n"
                    f"grid:\n  environment.stiffness: {{log: [1.0e2, 1.0e5], n: {nk}}}\n"
                    f"  environment.damping: {damp}\n")
    return path


def _csv_rows(path: Path) -> list[dict]:
    with path.open() as fh:
        return [{k: v for k, v in r.items() if k != "wall_time_s"} for r in csv.DictReader(fh)]


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _noop(x: int) -> int:
    return x


def _cpu() -> float:
    r = resource.getrusage(resource.RUSAGE_SELF)
    return r.ru_utime + r.ru_stime


def _tree_cpu() -> float:
    """CPU seconds of this process and of its live descendants (workers, fork server)."""
    import psutil  # a dependency of distributed

    total = _cpu()
    for p in psutil.Process().children(recursive=True):
        try:
            total += sum(p.cpu_times()[:2])
        except psutil.NoSuchProcess:
            pass
    return total


def child(kind: str, spec_path: Path, out: Path) -> None:
    """One run: back-end start-up, sweep, shut-down; prints their wall and CPU as JSON."""
    spec = load_spec(spec_path)
    _tree_cpu()   # psutil imported before the clock starts
    t0, c0 = time.perf_counter(), _tree_cpu()
    backend = LocalBackend(2) if kind == "plain" else DaskBackend("local:2")
    t1, c1 = time.perf_counter(), _tree_cpu()
    res = run_sweep(spec, out, progress=False, maps=False, backend=backend)
    t2, c2 = time.perf_counter(), _tree_cpu()
    backend.close()
    t3 = time.perf_counter()
    print(json.dumps({"kind": kind, "points": len(spec.points), "start_s": t1 - t0,
                      "sweep_s": res.wall_s, "close_s": t3 - t2, "total_s": t3 - t0,
                      "start_cpu_s": c1 - c0, "sweep_cpu_s": c2 - c1,
                      "simulated_s": res.simulated_s}))


def _run_child(kind: str, spec_path: Path, out: Path) -> dict:
    cp = subprocess.run([sys.executable, __file__, "--child", kind, "--spec", str(spec_path),
                         "--out", str(out)], capture_output=True, text=True, timeout=1800,
                        check=True)
    return json.loads(cp.stdout.strip().splitlines()[-1])


def _stats(xs: list[float]) -> str:
    return f"median {statistics.median(xs):.2f} (min {min(xs):.2f}, max {max(xs):.2f})"


def goal(tmp: Path, repeats: int) -> float:
    """Part 1; returns worker-seconds per point of the median Dask sweep."""
    spec_path = make_spec(tmp)
    n = len(load_spec(spec_path).points)
    print(f"1. {n} points x 2 s, plain 2 workers against --dask local:2, {repeats} pairs "
          f"(load average {os.getloadavg()[0]:.1f} at start)")
    runs: dict[str, list[dict]] = {"plain": [], "dask": []}
    same = True
    ref = None
    for i in range(repeats):
        for kind in (("plain", "dask") if i % 2 == 0 else ("dask", "plain")):
            out = tmp / f"{kind}{i}"
            r = _run_child(kind, spec_path, out)
            rows = _csv_rows(out / "results.csv")
            ref = ref or rows
            same = same and rows == ref and len(rows) == n
            runs[kind].append(r)
            print(f"   {kind:5s} start-up {r['start_s']:5.2f} s ({r['start_cpu_s']:4.2f} s CPU), "
                  f"sweep {r['sweep_s']:5.2f} s ({r['sweep_cpu_s']:5.2f} s CPU), shut-down "
                  f"{r['close_s']:4.2f} s, whole {r['total_s']:5.2f} s", flush=True)
    sweep = [p["sweep_s"] / d["sweep_s"] for p, d in zip(runs["plain"], runs["dask"],
                                                         strict=True)]
    whole = [p["total_s"] / d["total_s"] for p, d in zip(runs["plain"], runs["dask"],
                                                         strict=True)]
    cpu = [d["sweep_cpu_s"] / p["sweep_cpu_s"] for p, d in zip(runs["plain"], runs["dask"],
                                                                strict=True)]
    for kind, rs in runs.items():
        print(f"   {kind}: start-up {_stats([r['start_s'] for r in rs])} s, sweep "
              f"{_stats([r['sweep_s'] for r in rs])} s, sweep CPU "
              f"{_stats([r['sweep_cpu_s'] for r in rs])} s, whole "
              f"{_stats([r['total_s'] for r in rs])} s")
    print(f"   CPU seconds of the sweep (all processes), dask/plain: {_stats(cpu)}")
    print(f"   throughput ratio dask/plain, sweep alone: {_stats(sweep)}")
    print(f"   throughput ratio dask/plain, whole run (start-up included): {_stats(whole)}")
    print(f"   same rows but wall times in every run: {same}; load average "
          f"{os.getloadavg()[0]:.1f} at the end")
    return 2 * statistics.median(r["sweep_s"] for r in runs["dask"]) / n


def _point_cpu(values: dict, n: int = 40) -> tuple[float, float]:
    """In a worker: user and system CPU ms per evaluation of one 2 s point."""
    from sliding_force.sweep.runner import evaluate

    evaluate(values, 2.0, 0.5)
    r0 = resource.getrusage(resource.RUSAGE_SELF)
    for _ in range(n):
        evaluate(values, 2.0, 0.5)
    r1 = resource.getrusage(resource.RUSAGE_SELF)
    return 1e3 * (r1.ru_utime - r0.ru_utime) / n, 1e3 * (r1.ru_stime - r0.ru_stime) / n


def idle(tmp: Path) -> None:
    print("2. housekeeping at idle, CPU seconds in 10 s (client process = scheduler + "
          "nannies + client); CPU ms per point in a worker (40 evaluations each)")
    values = load_spec(make_spec(tmp)).points[0].values
    for name, cfg in (("Dask's defaults (profiler off)", DASK_DEFAULTS),
                      ("QUIET_HOUSEKEEPING", None)):
        with DaskBackend("local:2", housekeeping=cfg) as b:
            time.sleep(2.0)
            w0, c0 = b.client.run(_cpu), _cpu()
            time.sleep(10.0)
            w1, c1 = b.client.run(_cpu), _cpu()
            pp = b.client.run(_point_cpu, values)
        ws = [w1[a] - w0[a] for a in w1]
        total = c1 - c0 + sum(ws)
        print(f"   {name}: idle: client process {c1 - c0:.3f} s, workers "
              f"{', '.join(f'{w:.3f}' for w in ws)} s: {10 * total:.1f} % of one core; "
              "per point: " + ", ".join(f"user {u:.2f} + system {s_:.2f} ms"
                                        for u, s_ in pp.values()))


def overhead(tmp: Path, per_point: float | None) -> None:
    with DaskBackend("local:2") as b:
        t1 = time.perf_counter()
        b.client.gather(b.client.map(_noop, range(1000), pure=False))
        noop = (time.perf_counter() - t1) / 1000
        (tmp / "small").mkdir()
        small = load_spec(make_spec(tmp / "small", nk=16, nd=8))
        m = len(small.points)
        dflt = run_sweep(small, tmp / "small_auto", progress=False, maps=False, backend=b)
        one = run_sweep(small, tmp / "small_b1", progress=False, maps=False, backend=b,
                        batch_size=1)
    n_default = len(batches(list(range(m)), 2, None))
    per_task = (one.wall_s - dflt.wall_s) / (m - n_default)
    print(f"3. per-task overhead: {1e3 * noop:.2f} ms per empty task (1,000 tasks); "
          f"{1e3 * per_task:.2f} ms per extra task ({m} points: {dflt.wall_s:.2f} s in "
          f"{n_default} tasks, {one.wall_s:.2f} s in {m})")
    if per_point is None:   # no part 1 (--repeats 0): no per-point cost to project from
        return
    print(f"   per worker: {1 / per_point:.0f} points/s, {2 / per_point:.0f} sim s per wall s")
    big, batch = 100_000, 64
    tasks = big / batch
    print(f"   projection, 100,000 points of this kind ({1e3 * per_point:.1f} worker-ms "
          f"each), {batch} points per task:")
    for w in (10, 100):
        compute_s = big * per_point / w
        sched_s = tasks * noop            # the scheduler handles tasks one after another
        print(f"   {w} workers: {compute_s:.0f} s of compute per worker + "
              f"{tasks * per_task / w:.1f} s of task overhead per worker; the scheduler "
              f"needs {sched_s:.1f} s for {tasks:.0f} tasks -> about "
              f"{max(compute_s + tasks * per_task / w, sched_s):.0f} s")


def worker_config_yaml() -> str:
    """QUIET_HOUSEKEEPING as a Dask configuration file (docs/sweeps.md, ``dask worker``)."""
    import yaml

    doc: dict = {}
    for key, value in QUIET_HOUSEKEEPING.items():
        *path, last = key.split(".")
        node = doc
        for part in path:
            node = node.setdefault(part, {})
        node[last] = value
    return yaml.safe_dump(doc, sort_keys=False)


def tcp(tmp: Path) -> None:
    spec_path = make_spec(tmp)
    plain_dir = tmp / "tcp_plain"
    run_sweep(load_spec(spec_path), plain_dir, workers=2, progress=False, maps=False)
    port = _free_port()
    conf = tmp / "dask_config"
    conf.mkdir()
    (conf / "dask-workers.yaml").write_text(worker_config_yaml())
    env = dict(os.environ, PYTHONUNBUFFERED="1", DASK_CONFIG=str(conf))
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
        out = tmp / "tcp"
        cp = subprocess.run([BIN / "sliding-force", "sweep", str(spec_path), "--dask",
                             f"tcp://127.0.0.1:{port}", "--out", str(out), "--quiet",
                             "--no-maps"], capture_output=True, text=True, env=env,
                            timeout=1800)
        wall = time.perf_counter() - t2
        ok = (cp.returncode == 0
              and _csv_rows(out / "results.csv") == _csv_rows(plain_dir / "results.csv"))
        print(f"4. tcp scheduler + 2 `dask worker` processes: exit {cp.returncode}, "
              f"{wall:.1f} s (command, including connection and spec loading); "
              f"same rows: {ok}\n   {(cp.stdout.strip().splitlines() or [''])[0]}")
    finally:
        for p in procs[::-1]:
            p.terminate()
        for p in procs:
            p.wait(timeout=30)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=5, help="pairs of runs in part 1")
    ap.add_argument("--skip-idle", action="store_true")
    ap.add_argument("--skip-overhead", action="store_true")
    ap.add_argument("--skip-tcp", action="store_true")
    ap.add_argument("--child", choices=("plain", "dask"), help=argparse.SUPPRESS)
    ap.add_argument("--spec", type=Path, help=argparse.SUPPRESS)
    ap.add_argument("--out", type=Path, help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.child:
        child(args.child, args.spec, args.out)
        return
    print(f"{os.cpu_count()} cores")
    with tempfile.TemporaryDirectory() as tmp:
        tmp_p = Path(tmp)
        per_point = goal(tmp_p, args.repeats) if args.repeats else None
        if not args.skip_idle:
            idle(tmp_p)
        if not args.skip_overhead:
            overhead(tmp_p, per_point)
        if not args.skip_tcp:
            tcp(tmp_p)


if __name__ == "__main__":
    main()
