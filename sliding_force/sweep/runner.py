"""Run a sweep on all cores or a Dask cluster, resumably.

Each point is one ``simulation.simulate`` run of its scenario (the same code path as
``sliding-force simulate``), summarised by ``simulation.summary``. Points go to a backend
(local processes, or a Dask cluster: backends.py) in batches (fewer, larger tasks: less
pickling and scheduling per point); every finished point is appended at once to
``OUT/points.jsonl`` keyed by its hash (``spec.point_key``), so an interrupted sweep
restarted with the same ``--out`` computes only the points that are missing. At the end
``OUT/results.csv`` holds every point of the spec in spec order and ``OUT/maps/`` the maps.
"""

from __future__ import annotations

import csv
import json
import os
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any, TextIO

from sliding_force.core.scenario import ScenarioError, build_scenario, validate_values
from sliding_force.core.simulation import simulate, summary

from .backends import Backend, LocalBackend
from .maps import write_maps
from .margin import bisect_factors, bracket_ends, scaled
from .progress import EventLog, Progress
from .spec import Margin, SweepSpec, display

POINTS_FILE = "points.jsonl"
RESULTS_FILE = "results.csv"
METRIC_COLUMNS = (
    "diverged", "diverged_at_s", "stability",
    "sse_x_pct", "sse_y_pct", "settling_x_s", "settling_y_s",
    "overshoot_x_pct", "overshoot_y_pct", "chattering_x_N", "chattering_y_N",
    "tracking_rms_x_pct", "tracking_rms_y_pct", "tracking_max_x_pct", "tracking_max_y_pct",
    "effort_pp_1_Nm", "effort_pp_2_Nm", "effort_rate_1_Nm_s", "effort_rate_2_Nm_s",
    "env_velocity_pp_x_mps", "env_velocity_pp_y_mps",
    "stiffness_error_pct",
    # a unilateral contact (core/metrics.ContactStream; empty otherwise)
    "first_contact_s", "contact_overshoot_pct", "contact_bounces", "contact_settling_s",
    "impact_effort_max_Nm", "impact_effort_rate_max", "release_undershoot_pct",
    "contact_at_end",
    "sim_time_s", "wall_time_s",
)
CONTACT_COLUMNS = {  # column: key of summary(...)["contact"]
    "first_contact_s": "first_contact_s", "contact_overshoot_pct": "overshoot_pct",
    "contact_bounces": "bounces", "contact_settling_s": "settling_s",
    "impact_effort_max_Nm": "effort_max_Nm", "impact_effort_rate_max": "effort_rate_max_Nm_per_s",
    "release_undershoot_pct": "release_undershoot_pct", "contact_at_end": "touching_at_end",
}
MARGIN_COLUMNS = ("margin_down", "margin_up")


def evaluate(values: dict[str, Any], duration: float, window: float) -> dict[str, Any]:
    """Simulate one point and return its metrics (the METRIC_COLUMNS).

    stability: "diverged" (left the limits), "oscillating" (bounded but outside the 2 % band
    at the end on some axis) or "settled"; wall_time_s: the compiled loop's own time; the
    contact columns (CONTACT_COLUMNS) of a unilateral contact, None otherwise (a run that
    never touched has first_contact_s None).
    """
    res = simulate(build_scenario(values), duration=duration)
    s = summary(res, window=window, spectral=False)
    ax = {a["axis"]: a for a in s["axes"]}
    env = {e["axis"]: e["velocity_pp_mps"] for e in s["environment_oscillation"]}
    pp, rate = s["effort_pp_Nm"], s["effort_rate_max_Nm_per_s"]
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
        **{f"tracking_{m}_{a}_pct": ax[a][f"tracking_{m}_pct"] for m in ("rms", "max")
           for a in "xy"},
        "effort_pp_1_Nm": pp[0], "effort_pp_2_Nm": pp[1],
        "effort_rate_1_Nm_s": rate[0], "effort_rate_2_Nm_s": rate[1],
        "env_velocity_pp_x_mps": env["x"], "env_velocity_pp_y_mps": env["y"],
        "stiffness_error_pct": s["stiffness_error_pct"],
        **contact_columns(s.get("contact")),
        "sim_time_s": float(s["duration_s"]), "wall_time_s": res.wall_time,
    }


def contact_columns(c: dict[str, Any] | None) -> dict[str, Any]:
    """The CONTACT_COLUMNS of a summary's ``contact`` entry (None: no unilateral contact)."""
    c = c or {}
    out = {col: c.get(key) for col, key in CONTACT_COLUMNS.items()}
    if out["contact_at_end"] is not None:
        out["contact_at_end"] = int(out["contact_at_end"])
    return out


Task = tuple[str, dict[str, Any]]
# a batch: the values every point of it shares, then per point its key and what differs
Job = tuple[dict[str, Any], list[Task], float, float, Margin | None]


def point_margin(values: dict[str, Any], margin: Margin, duration: float) -> dict[str, Any]:
    """margin_down / margin_up: the factors on ``margin.key`` the point survives (margin.py)."""
    ends, names = bracket_ends(margin.bracket)

    def stable(factors: list[float]) -> list[bool]:
        out = []
        for f in factors:
            try:
                v = validate_values({**values, margin.key: scaled(margin.key, values[margin.key],
                                                                  f)}, "margin")
                out.append(not simulate(build_scenario(v), duration=duration).diverged)
            except (ScenarioError, ValueError):   # scaled out of its valid range
                out.append(False)
        return out

    found = bisect_factors(ends, margin.steps, stable)
    return dict(zip(names, found, strict=True))


def run_batch(job: Job) -> list[dict[str, Any]]:
    """Worker entry: evaluate a batch of points (and their margins)."""
    base, batch, duration, window, margin = job
    rows = []
    for key, delta in batch:
        values = {**base, **delta}
        row = {"key": key, **evaluate(values, duration, window)}
        if margin is not None:
            row.update({"margin_down": None, "margin_up": None})
            if not row["diverged"]:
                row.update(point_margin(values, margin, duration))
        rows.append(row)
    return rows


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


def batches(tasks: list[Any], workers: int, batch_size: int | None) -> list[list[Any]]:
    """Tasks of ``batch_size`` points; by default ~8 tasks per worker of at most 64 points,
    the last ones smaller (so the workers finish together, not one waiting on a long batch)."""
    if batch_size is not None:
        return [tasks[i:i + batch_size] for i in range(0, len(tasks), batch_size)]
    w = max(1, workers)
    out, i = [], 0
    while i < len(tasks):
        size = max(1, min(64, (len(tasks) - i) // (4 * w)))
        out.append(tasks[i:i + size])
        i += size
    return out


def delta_jobs(tasks: list[Task], workers: int, batch_size: int | None, duration: float,
               window: float, margin: Margin | None) -> list[Job]:
    """The jobs of ``tasks``: each batch sends the values its points share once and per
    point only what differs (a sweep's points differ in a few keys)."""
    jobs = []
    for b in batches(tasks, workers, batch_size):
        base = b[0][1]
        jobs.append((base, [(k, {n: v for n, v in values.items() if base[n] != v})
                            for k, values in b], duration, window, margin))
    return jobs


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


class PointStore:
    """``points.jsonl``: finished points by key, appended (and flushed) one line each."""

    def __init__(self, path: Path) -> None:
        self.path = path
        self.done = read_done(path)
        torn = False
        if path.exists() and path.stat().st_size:
            with path.open("rb") as fh:
                fh.seek(-1, os.SEEK_END)
                torn = fh.read(1) != b"\n"
        self._fh = path.open("a")
        if torn:
            self._fh.write("\n")

    def add(self, row: dict[str, Any]) -> bool:
        """Record a finished point; False (and nothing written) if its key is already in."""
        if row["key"] in self.done:
            return False
        self._fh.write(json.dumps(row) + "\n")
        self._fh.flush()
        self.done[row["key"]] = row
        return True

    def close(self) -> None:
        self._fh.close()


def compute(tasks: list[Task], store: PointStore, backend: Backend, duration: float,
            window: float, margin: Margin | None = None, batch_size: int | None = None,
            on_row: Callable[[dict[str, Any]], None] | None = None,
            annotate: Callable[[dict[str, Any]], dict[str, Any]] | None = None) -> float:
    """Run the tasks whose keys ``store`` lacks on ``backend``; returns simulated seconds.

    Each row is recorded once even if the engine runs a task twice (a resubmitted task).
    """
    todo = [t for t in {k: (k, v) for k, v in tasks}.values() if t[0] not in store.done]
    jobs = delta_jobs(todo, backend.workers, batch_size, duration, window, margin)
    simulated = 0.0
    for rows in backend.map(run_batch, jobs):
        for row in rows:
            if store.add(annotate(row) if annotate else row):
                simulated += row["sim_time_s"]
                if on_row:
                    on_row(row)
    return simulated


def run_sweep(spec: SweepSpec, out: str | Path, workers: int | None = None,
              progress: bool = True, batch_size: int | None = None, maps: bool = True,
              stream: TextIO | None = None,
              on_result: Callable[[dict[str, Any]], None] | None = None,
              backend: Backend | None = None, log: EventLog | None = None) -> SweepOutcome:
    """Run the points of ``spec`` that ``out``/points.jsonl lacks; write the table and maps.

    backend: where points run (default ``LocalBackend(workers)``: processes, os.cpu_count()
    of them; 1 runs in this process). batch_size: points per task (each point is one
    compiled ``simulate``). log: JSON-line events (start, point, done).
    """
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    own = backend is None
    backend = backend or LocalBackend(workers)
    log = log or EventLog(None)
    store = PointStore(out / POINTS_FILE)
    by_key = {p.key: p for p in spec.points}
    todo = [p for p in by_key.values() if p.key not in store.done]
    skipped = len(by_key) - len(todo)
    log("start", spec=spec.name, points=len(by_key), todo=len(todo), backend=backend.description,
        dashboard=backend.dashboard, out=str(out))
    bar = Progress(len(by_key), skipped, show=progress, stream=stream,
                   dashboard=backend.dashboard)

    def annotate(row: dict[str, Any]) -> dict[str, Any]:
        p = by_key[row["key"]]
        return {"key": p.key, "controller": p.controller,
                "swept": {k: _jsonable(v) for k, v in p.swept.items()}, **row}

    def on_row(row: dict[str, Any]) -> None:
        p = by_key[row["key"]]
        log("point", key=p.key, index=p.index, stability=row["stability"],
            wall_s=round(row["wall_time_s"], 4))
        if on_result:
            on_result(row)
        bar.update()

    t0 = time.perf_counter()
    try:
        simulated = compute([(p.key, p.values) for p in todo], store, backend, spec.duration,
                            spec.window, spec.margin, batch_size, on_row, annotate)
    finally:
        store.close()
        bar.close()
        if own:
            backend.close()
    wall = time.perf_counter() - t0
    log("done", computed=len(todo), skipped=skipped, wall_s=round(wall, 3),
        simulated_s=simulated)
    rows = [table_row(spec, p, store.done[p.key]) for p in spec.points]
    outputs = {"points": str(store.path), "results": str(write_table(spec, rows, out))}
    if maps:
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
    for c in metric_columns(spec):
        row[c] = result.get(c)
    return row


def metric_columns(spec: SweepSpec) -> tuple[str, ...]:
    """The result columns; with a ``margin:`` section, margin_down and margin_up too."""
    return METRIC_COLUMNS + (MARGIN_COLUMNS if spec.margin else ())


def write_table(spec: SweepSpec, rows: list[dict[str, Any]], out: Path) -> Path:
    path = out / RESULTS_FILE
    cols = ["index", "key", "controller", *spec.swept_names, *metric_columns(spec)]
    with path.open("w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=cols)
        w.writeheader()
        for r in rows:
            w.writerow({k: ("" if r.get(k) is None else r.get(k)) for k in cols})
    return path
