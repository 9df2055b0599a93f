"""Run a sweep on all cores, resumably.

Each point is one ``simulation.simulate`` run of its scenario (the same code path as
``sliding-force simulate``), summarised by ``simulation.summary``. Points go to worker
processes in batches (fewer, larger tasks: less pickling and scheduling per point); every
finished point is appended at once to ``OUT/points.jsonl`` keyed by its hash
(``spec.point_key``), so an interrupted sweep restarted with the same ``--out`` computes only
the points that are missing. At the end ``OUT/results.csv`` holds every point of the spec in
spec order and ``OUT/maps/`` the PNG maps.
"""

from __future__ import annotations

import csv
import json
import multiprocessing as mp
import os
import sys
import time
from collections.abc import Callable, Iterable
from dataclasses import dataclass
from pathlib import Path
from typing import Any, TextIO

from sliding_force.core.scenario import build_scenario
from sliding_force.core.simulation import simulate, summary

from .spec import SweepSpec, display

POINTS_FILE = "points.jsonl"
RESULTS_FILE = "results.csv"
METRIC_COLUMNS = (
    "diverged", "diverged_at_s", "stability",
    "sse_x_pct", "sse_y_pct", "settling_x_s", "settling_y_s",
    "overshoot_x_pct", "overshoot_y_pct", "chattering_x_N", "chattering_y_N",
    "stiffness_error_pct", "sim_time_s", "wall_time_s",
)
STABILITY = ("diverged", "oscillating", "settled")


def evaluate(values: dict[str, Any], duration: float, window: float) -> dict[str, Any]:
    """Simulate one point and return its metrics (the METRIC_COLUMNS).

    stability: "diverged" (left the limits), "oscillating" (bounded but outside the 2 % band
    at the end on some axis) or "settled".
    """
    sc = build_scenario(values)
    t0 = time.perf_counter()
    res = simulate(sc, duration=duration)
    wall = time.perf_counter() - t0
    s = summary(res, window=window)
    ax = {a["axis"]: a for a in s["axes"]}
    if s["diverged"]:
        stab = "diverged"
    elif any(ax[i]["settling_time_s"] is None for i in "xy"):
        stab = "oscillating"
    else:
        stab = "settled"
    return {
        "diverged": bool(s["diverged"]), "diverged_at_s": s["diverged_at_s"], "stability": stab,
        "sse_x_pct": ax["x"]["steady_state_error_pct"],
        "sse_y_pct": ax["y"]["steady_state_error_pct"],
        "settling_x_s": ax["x"]["settling_time_s"], "settling_y_s": ax["y"]["settling_time_s"],
        "overshoot_x_pct": ax["x"]["overshoot_pct"], "overshoot_y_pct": ax["y"]["overshoot_pct"],
        "chattering_x_N": ax["x"]["chattering_pp_N"], "chattering_y_N": ax["y"]["chattering_pp_N"],
        "stiffness_error_pct": s["stiffness_error_pct"],
        "sim_time_s": float(s["duration_s"]), "wall_time_s": wall,
    }


Task = tuple[str, dict[str, Any]]


def run_batch(batch: list[Task], duration: float, window: float) -> list[dict[str, Any]]:
    """Worker entry: evaluate a batch of (key, values) points."""
    return [{"key": key, **evaluate(values, duration, window)} for key, values in batch]


def _run_batch_args(args: tuple[list[Task], float, float]) -> list[dict[str, Any]]:
    return run_batch(*args)


class Progress:
    """A one-line progress bar with rate and ETA on ``stream`` (stderr)."""

    def __init__(self, total: int, done: int, stream: TextIO | None = None,
                 width: int = 30) -> None:
        self.total, self.done, self.start_done = total, done, done
        self.stream = stream if stream is not None else sys.stderr
        self.width, self.t0 = width, time.perf_counter()
        self.tty = hasattr(self.stream, "isatty") and self.stream.isatty()
        self._last = 0.0
        self._shown = -1

    def update(self, n: int = 1, force: bool = False) -> None:
        self.done += n
        now = time.perf_counter()
        if self.done == self._shown or (
                not force and not self.tty and now - self._last < 2.0 and self.done < self.total):
            return
        self._last, self._shown = now, self.done
        el = now - self.t0
        new = self.done - self.start_done
        rate = new / el if el > 0 else 0.0
        left = self.total - self.done
        eta = left / rate if rate > 0 else float("nan")
        frac = self.done / self.total if self.total else 1.0
        fill = int(round(self.width * frac))
        bar = "#" * fill + "." * (self.width - fill)
        eta_s = _hms(eta) if eta == eta else "--:--"
        line = (f"[{bar}] {self.done}/{self.total} {100 * frac:3.0f}%  elapsed {_hms(el)}  "
                f"ETA {eta_s}  {rate:.2f} pt/s")
        self.stream.write(("\r" + line) if self.tty else (line + "\n"))
        self.stream.flush()

    def close(self) -> None:
        if self.tty:
            self.stream.write("\n")
            self.stream.flush()


def _hms(s: float) -> str:
    s = int(round(s))
    if s >= 3600:
        return f"{s // 3600}:{s // 60 % 60:02d}:{s % 60:02d}"
    return f"{s // 60}:{s % 60:02d}"


def read_done(path: Path) -> dict[str, dict[str, Any]]:
    """Finished points by key; a torn last line (killed mid-write) is ignored."""
    done: dict[str, dict[str, Any]] = {}
    if not path.exists():
        return done
    for line in path.read_text().splitlines():
        try:
            row = json.loads(line)
        except json.JSONDecodeError:
            continue
        if isinstance(row, dict) and "key" in row:
            done[row["key"]] = row
    return done


def _batches(tasks: list[Task], workers: int, batch_size: int | None) -> list[list[Task]]:
    if batch_size is None:  # ~4 tasks per worker, at most 64 points (≈1 s compiled) each
        batch_size = max(1, min(64, len(tasks) // (4 * max(1, workers))))
    return [tasks[i:i + batch_size] for i in range(0, len(tasks), batch_size)]


@dataclass
class SweepOutcome:
    rows: list[dict[str, Any]]      # every point of the spec, spec order
    computed: int                   # points simulated by this call
    skipped: int                    # points found finished in points.jsonl
    wall_s: float
    simulated_s: float              # model time simulated by this call
    outputs: dict[str, str]

    @property
    def throughput(self) -> float:
        """Simulated seconds per wall second of this call."""
        return self.simulated_s / self.wall_s if self.wall_s > 0 else 0.0


def run_sweep(spec: SweepSpec, out: str | Path, workers: int | None = None,
              progress: bool = True, batch_size: int | None = None, maps: bool = True,
              stream: TextIO | None = None,
              on_result: Callable[[dict[str, Any]], None] | None = None) -> SweepOutcome:
    """Run the points of ``spec`` that ``out``/points.jsonl lacks; write the table and maps.

    workers: processes (default os.cpu_count()); 1 runs in this process. batch_size: points
    per worker task (each point is one compiled ``simulate``).
    """
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    workers = max(1, workers or os.cpu_count() or 1)
    points_path = out / POINTS_FILE
    done = read_done(points_path)
    by_key = {p.key: p for p in spec.points}
    todo = [p for p in spec.points if p.key not in done]
    todo = list({p.key: p for p in todo}.values())     # identical points run once
    skipped = len(by_key) - len(todo)
    bar = Progress(len(by_key), skipped, stream) if progress else None
    tasks: list[Task] = [(p.key, p.values) for p in todo]
    t0 = time.perf_counter()
    simulated = 0.0
    if points_path.exists() and points_path.stat().st_size:
        with points_path.open("rb") as fh:
            fh.seek(-1, os.SEEK_END)
            torn = fh.read(1) != b"\n"
    else:
        torn = False
    with points_path.open("a") as fh:
        if torn:
            fh.write("\n")

        def record(rows: Iterable[dict[str, Any]]) -> None:
            nonlocal simulated
            for row in rows:
                p = by_key[row["key"]]
                full = {"key": p.key, "controller": p.controller,
                        "swept": {k: _jsonable(v) for k, v in p.swept.items()}, **row}
                fh.write(json.dumps(full) + "\n")
                fh.flush()
                done[p.key] = full
                simulated += row["sim_time_s"]
                if on_result:
                    on_result(full)
                if bar:
                    bar.update()

        batches = _batches(tasks, workers, batch_size)
        if workers == 1 or len(batches) <= 1:
            for b in batches:
                record(run_batch(b, spec.duration, spec.window))
        else:
            # Never plain fork: a parent with threads (rclpy, DDS) can leave a lock held in
            # the child, which then hangs (seen in the test suite). The fork server is a
            # fresh single-threaded process that forks the workers.
            methods = mp.get_all_start_methods()
            ctx = mp.get_context("forkserver" if "forkserver" in methods else "spawn")
            with ctx.Pool(min(workers, len(batches))) as pool:
                args = [(b, spec.duration, spec.window) for b in batches]
                for rows in pool.imap_unordered(_run_batch_args, args):
                    record(rows)
    wall = time.perf_counter() - t0
    if bar:
        bar.update(0, force=True)
        bar.close()
    rows = [table_row(spec, p, done[p.key]) for p in spec.points]
    outputs = {"points": str(points_path), "results": str(write_table(spec, rows, out))}
    if maps:
        from .maps import write_maps

        for name, path in write_maps(spec, rows, out / "maps").items():
            outputs[f"map_{name}"] = str(path)
    return SweepOutcome(rows, len(todo), skipped, wall, simulated, outputs)


def _jsonable(v: Any) -> Any:
    if isinstance(v, tuple):
        return [_jsonable(x) for x in v]
    return v


def table_row(spec: SweepSpec, point: Any, result: dict[str, Any]) -> dict[str, Any]:
    row: dict[str, Any] = {"index": point.index, "key": point.key, "controller": point.controller}
    for name in spec.swept_names:
        row[name] = display(point.swept[name]) if name in point.swept else ""
    for c in METRIC_COLUMNS:
        row[c] = result.get(c)
    return row


def write_table(spec: SweepSpec, rows: list[dict[str, Any]], out: Path) -> Path:
    path = out / RESULTS_FILE
    cols = ["index", "key", "controller", *spec.swept_names, *METRIC_COLUMNS]
    with path.open("w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=cols)
        w.writeheader()
        for r in rows:
            w.writerow({k: ("" if r.get(k) is None else r.get(k)) for k in cols})
    return path
