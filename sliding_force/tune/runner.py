"""The worst-case tuner: CMA-ES (``cma``) over a spec's parameters, one scenario set.

A design θ is a value per parameter. Its cost on one scenario is the spec's weighted sum of
metrics (the worse axis; a loop that has not settled counts the whole duration), and
infinite if the loop diverged; its cost is the worst over the set. CMA-ES searches the
parameters as coordinates in [0, 1] (log or linear in the bounds) and ranks a diverging
design behind every finite one, then by how many scenarios diverge and how early.

Every evaluation is a sweep point (``sweep.runner.compute``) on the same backends, cached
in ``OUT/points.jsonl`` by its key. After each generation the optimiser's state (with
numpy's global random state, which ``cma`` draws from) goes to ``OUT/state.pkl`` and the
generation to ``OUT/history.jsonl``: a killed tune started again with the same ``--out``
goes on from its last generation, and asks for the same designs it would have asked for.
"""

from __future__ import annotations

import json
import math
import os
import pickle
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from sliding_force.core.scenario import validate_values
from sliding_force.sweep.backends import Backend
from sliding_force.sweep.margin import bisect_factors, bracket_ends
from sliding_force.sweep.progress import EventLog, Progress
from sliding_force.sweep.runner import POINTS_FILE, PointStore, Task, compute
from sliding_force.sweep.spec import point_key

from .spec import TuneSpec, as_value

STATE_FILE = "state.pkl"
HISTORY_FILE = "history.jsonl"
Design = dict[str, float]
DIVERGED_RANK = 1e9   # CMA-ES's value of a design that diverges somewhere: past every finite


def scenario_cost(row: dict[str, Any], weights: dict[str, float], duration: float) -> float:
    """One scenario's cost (inf when diverged)."""
    if row["diverged"]:
        return math.inf

    def worst(*cols: str, missing: float = 0.0) -> float:
        vals = [row.get(c) for c in cols]
        return max(missing if v is None else float(v) for v in vals)

    terms = {
        "steady_state_error_pct": worst("sse_x_pct", "sse_y_pct", missing=100.0),
        "settling_time_s": worst("settling_x_s", "settling_y_s", missing=duration),
        "overshoot_pct": worst("overshoot_x_pct", "overshoot_y_pct"),
        "chattering_N": worst("chattering_x_N", "chattering_y_N"),
        "stiffness_error_pct": worst("stiffness_error_pct"),
    }
    return sum(w * terms[k] for k, w in weights.items())


@dataclass
class Evaluation:
    """A design over the scenario set."""

    design: Design
    costs: list[float]              # per scenario, spec order
    rows: list[dict[str, Any]]

    @property
    def worst(self) -> float:
        return max(self.costs)

    @property
    def diverged(self) -> int:
        return sum(1 for c in self.costs if math.isinf(c))

    def rank(self, duration: float) -> float:
        """What CMA-ES minimises: the worst cost, or past every finite cost if diverged."""
        if not self.diverged:
            return self.worst
        early = [1.0 - float(r["diverged_at_s"] or duration) / duration for r in self.rows
                 if r["diverged"]]
        return DIVERGED_RANK + 1e6 * self.diverged + 1e3 * float(np.mean(early))


class Evaluator:
    """Designs -> evaluations over the set, through a backend and the point cache."""

    def __init__(self, spec: TuneSpec, store: PointStore, backend: Backend,
                 batch_size: int | None = None,
                 on_row: Callable[[dict[str, Any]], None] | None = None) -> None:
        self.spec, self.store, self.backend = spec, store, backend
        self.batch_size, self.on_row = batch_size, on_row
        self.simulated = 0.0

    def tasks(self, design: Design) -> list[Task]:
        out = []
        for p in self.spec.scenarios:
            flat = {**p.values, **{k: as_value(k, v) for k, v in design.items()}}
            values = validate_values(flat, f"{self.spec.path}: design {design}")
            out.append((point_key(values, self.spec.duration, self.spec.window), values))
        return out

    def __call__(self, designs: list[Design]) -> list[Evaluation]:
        tasks = [self.tasks(d) for d in designs]
        self.simulated += compute([t for ts in tasks for t in ts], self.store, self.backend,
                                  self.spec.duration, self.spec.window,
                                  batch_size=self.batch_size, on_row=self.on_row)
        out = []
        for d, ts in zip(designs, tasks, strict=True):
            rows = [self.store.done[k] for k, _ in ts]
            costs = [scenario_cost(r, self.spec.cost, self.spec.duration) for r in rows]
            out.append(Evaluation(d, costs, rows))
        return out


@dataclass
class TuneResult:
    spec: TuneSpec
    hand: Evaluation
    best: Evaluation
    history: list[dict[str, Any]]
    margins: dict[str, dict[str, float]]   # parameter -> {margin_down, margin_up} factors
    evaluations: int
    wall_s: float
    out: Path


def _save_state(out: Path, es: Any, gen: int, fingerprint: str) -> None:
    tmp = out / (STATE_FILE + ".tmp")
    with tmp.open("wb") as fh:
        pickle.dump({"es": es, "rng": np.random.get_state(), "generation": gen,
                     "fingerprint": fingerprint}, fh)
    os.replace(tmp, out / STATE_FILE)


def _load_history(path: Path, upto: int) -> list[dict[str, Any]]:
    if not path.exists():
        return []
    rows = []
    for line in path.read_text().splitlines():
        try:
            rows.append(json.loads(line))
        except json.JSONDecodeError:
            continue
    return [r for r in rows if r.get("generation", upto) < upto]


def tune(spec: TuneSpec, out: str | Path, backend: Backend, generations: int | None = None,
         progress: bool = True, log: EventLog | None = None,
         batch_size: int | None = None) -> TuneResult:
    """Run (or resume) the search; returns the best design, the hand design and margins."""
    import cma

    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    log = log or EventLog(None)
    gens = generations or spec.generations
    store = PointStore(out / POINTS_FILE)
    n_set = len(spec.scenarios)
    n_margin = len(spec.params) * 2 * (spec.margin_steps + 1) * n_set
    total = gens * spec.popsize * n_set + 2 * n_set + n_margin
    bar = Progress(total, min(len(store.done), total), show=progress, desc="evaluations",
                   dashboard=backend.dashboard)
    evaluator = Evaluator(spec, store, backend, batch_size, on_row=lambda _r: bar.update())
    state_path = out / STATE_FILE
    start = 0
    if state_path.exists():
        with state_path.open("rb") as fh:
            state = pickle.load(fh)  # noqa: S301 - our own file, written by _save_state
        if state["fingerprint"] != spec.fingerprint:
            raise ValueError(f"{out}: holds a tune of a different spec; use another --out")
        es, start = state["es"], state["generation"]
        np.random.set_state(state["rng"])
    else:
        x0 = [p.encode(spec.hand()[p.name]) for p in spec.params]
        es = cma.CMAEvolutionStrategy(x0, spec.sigma0, {
            "bounds": [0.0, 1.0], "popsize": spec.popsize, "seed": spec.seed,
            "verbose": -9})
    history = _load_history(out / HISTORY_FILE, start)
    log("start", spec=spec.name, scenarios=n_set, params=[p.name for p in spec.params],
        generations=gens, resumed_at=start, backend=backend.description,
        dashboard=backend.dashboard)
    t0 = time.perf_counter()
    hand = evaluator([spec.hand()])[0]
    bar.update(0)
    # the hand design is a candidate too: a tune never returns a worse worst case
    best = min([(hand.rank(spec.duration), hand.design), *(_eval_of(h) for h in history)],
               key=lambda e: e[0])
    with (out / HISTORY_FILE).open("w") as fh:
        for h in history:
            fh.write(json.dumps(h) + "\n")
    for gen in range(start, gens):
        xs = es.ask()
        designs = [{p.name: p.decode(u) for p, u in zip(spec.params, x, strict=True)}
                   for x in xs]
        evals = evaluator(designs)
        es.tell(xs, [e.rank(spec.duration) for e in evals])
        g_best = min(evals, key=lambda e: e.rank(spec.duration))
        if g_best.rank(spec.duration) < best[0]:
            best = (g_best.rank(spec.duration), g_best.design)
        finite = [e.worst for e in evals if not e.diverged]
        h = {"generation": gen, "best_worst_cost": _j(best[0]), "best_rank": best[0],
             "best_design": best[1], "generation_best": _j(g_best.rank(spec.duration)),
             "generation_median": _j(float(np.median(finite))) if finite else None,
             "diverged_designs": sum(1 for e in evals if e.diverged),
             "sigma": float(es.sigma)}
        history.append(h)
        with (out / HISTORY_FILE).open("a") as fh:
            fh.write(json.dumps(h) + "\n")
        _save_state(out, es, gen + 1, spec.fingerprint)
        log("generation", **h)
        bar.note(f"gen {gen + 1}/{gens} worst-case {best[0]:.4g}")
    best_design = best[1]
    best_eval = evaluator([best_design])[0]
    margins = design_margins(spec, evaluator, best_design)
    bar.close()
    store.close()
    wall = time.perf_counter() - t0
    log("done", best_worst_cost=_j(best_eval.worst), hand_worst_cost=_j(hand.worst),
        wall_s=round(wall, 3), simulated_s=evaluator.simulated)
    return TuneResult(spec, hand, best_eval, history, margins, len(store.done), wall, out)


def _eval_of(h: dict[str, Any]) -> tuple[float, Design]:
    return float(h["best_rank"]), h["best_design"]


def _j(v: float) -> float | None:
    """A cost for JSON: None for a diverging design (inf, or a rank past every finite one)."""
    return None if math.isinf(v) or v >= DIVERGED_RANK else float(v)


def _valid(design: Design) -> bool:
    from sliding_force.core.schema import BY_NAME

    try:
        for k, v in design.items():
            BY_NAME[k].validate(as_value(k, v))
    except ValueError:
        return False
    return True


def design_margins(spec: TuneSpec, evaluator: Evaluator, design: Design
                   ) -> dict[str, dict[str, float]]:
    """Per parameter: the factors it can move by (others fixed) with no scenario diverging."""
    ends, names = bracket_ends(spec.margin_bracket)
    out: dict[str, dict[str, float]] = {}
    for p in spec.params:
        def stable(factors: list[float], name: str = p.name) -> list[bool]:
            designs = [{**design, name: float(f"{design[name] * f:.6g}")} for f in factors]
            valid = [d for d in designs if _valid(d)]   # out of its schema range: unstable
            ok = {json.dumps(e.design, sort_keys=True): e.diverged == 0
                  for e in evaluator(valid)}
            return [ok.get(json.dumps(d, sort_keys=True), False) for d in designs]

        if evaluator([design])[0].diverged:
            out[p.name] = {n: math.nan for n in names}
            continue
        out[p.name] = dict(zip(names, bisect_factors(ends, spec.margin_steps, stable),
                               strict=True))
    return out
