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
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

import numpy as np

from sliding_force.core.scenario import validate_values
from sliding_force.sweep.backends import Backend
from sliding_force.sweep.margin import bisect_factors, bracket_ends
from sliding_force.sweep.progress import EventLog, Progress
from sliding_force.sweep.runner import POINTS_FILE, PointStore, Task, compute
from sliding_force.sweep.spec import point_key

from .spec import COST_TERMS, TuneSpec, as_value

STATE_FILE = "state.pkl"
HISTORY_FILE = "history.jsonl"
Design = dict[str, float]
DIVERGED_RANK = 1e9   # CMA-ES's value of a design that diverges somewhere: past every finite
INFEASIBLE_RANK = 1e7  # ... of one that breaks a constraint: past every feasible one


def scenario_terms(row: dict[str, Any], duration: float) -> dict[str, float]:
    """A scenario's cost terms (spec.COST_TERMS) from its sweep row: the worse axis or joint;
    a metric the row lacks counts as the worst it can be (100 %, the whole duration, inf)."""

    def worst(*cols: str, missing: float = 0.0) -> float:
        vals = [row.get(c) for c in cols]
        return max(missing if v is None else float(v) for v in vals)

    return {
        "steady_state_error_pct": worst("sse_x_pct", "sse_y_pct", missing=100.0),
        "settling_time_s": worst("settling_x_s", "settling_y_s", missing=duration),
        "overshoot_pct": worst("overshoot_x_pct", "overshoot_y_pct"),
        "chattering_N": worst("chattering_x_N", "chattering_y_N"),
        "stiffness_error_pct": worst("stiffness_error_pct"),
        "tracking_rms_pct": worst("tracking_rms_x_pct", "tracking_rms_y_pct", missing=100.0),
        "tracking_max_pct": worst("tracking_max_x_pct", "tracking_max_y_pct", missing=100.0),
        "effort_pp_Nm": worst("effort_pp_1_Nm", "effort_pp_2_Nm", missing=math.inf),
        "effort_rate_max": worst("effort_rate_1_Nm_s", "effort_rate_2_Nm_s",
                                 missing=math.inf),
        "environment_velocity_pp": worst("env_velocity_pp_x_mps", "env_velocity_pp_y_mps",
                                         missing=math.inf),
    }


def scenario_cost(row: dict[str, Any], weights: dict[str, float], duration: float) -> float:
    """One scenario's cost (inf when diverged)."""
    if row["diverged"]:
        return math.inf
    terms = scenario_terms(row, duration)
    return sum(w * terms[k] for k, w in weights.items())


def violation(row: dict[str, Any], bounds: dict[str, float], duration: float) -> float:
    """How far a scenario breaks its constraints: the sum over the bounded terms of the
    excess over each bound, relative to it (0: feasible)."""
    if row["diverged"] or not bounds:
        return 0.0
    terms = scenario_terms(row, duration)
    out = 0.0
    for k, b in bounds.items():
        v = terms[k]
        if v > b:
            out += math.inf if math.isinf(v) else (v - b) / max(abs(b), 1e-12)
    return out


def constraint_bounds(spec: TuneSpec, hand: list[dict[str, Any]]) -> list[dict[str, float]]:
    """Per scenario, the value each constrained term must not exceed: a number, or the hand
    design's own value in that scenario times the factor. Where the hand design diverged (its
    value is not finite) the bound is its largest finite value over the set times the factor,
    not none: a design must not buy a diverging cell back with any effort (a PI design that
    limit-cycles at 1,400 N·m where the hand gains diverged met a vacuous bound there)."""
    terms = [scenario_terms(row, spec.duration) for row in hand]
    worst = {}
    for k in spec.constraints:
        finite = [t[k] for t in terms if math.isfinite(t[k])]
        worst[k] = max(finite) if finite else math.inf
    out = []
    for t in terms:
        out.append({k: (f * (t[k] if math.isfinite(t[k]) else worst[k]) if kind == "hand"
                        else f)
                    for k, (kind, f) in spec.constraints.items()})
    return out


@dataclass
class Evaluation:
    """A design over the scenario set."""

    design: Design
    costs: list[float]              # per scenario, spec order
    rows: list[dict[str, Any]]
    violations: list[float] = field(default_factory=list)  # per scenario (0: feasible)

    @property
    def worst(self) -> float:
        return max(self.costs)

    @property
    def diverged(self) -> int:
        return sum(1 for c in self.costs if math.isinf(c))

    @property
    def feasible(self) -> bool:
        return not any(self.violations)

    def rank(self, duration: float) -> float:
        """What CMA-ES minimises: the worst cost of a feasible design; an infeasible one
        past every feasible one, by how far it breaks its constraints; a diverging one past
        those."""
        if not self.diverged:
            if self.feasible:
                return self.worst
            return INFEASIBLE_RANK + min(1e6, sum(self.violations))
        early = [1.0 - float(r["diverged_at_s"] or duration) / duration for r in self.rows
                 if r["diverged"]]
        return DIVERGED_RANK + 1e6 * self.diverged + 1e3 * float(np.mean(early))


class Evaluator:
    """Designs -> evaluations over the set, through a backend and the point cache."""

    def __init__(self, spec: TuneSpec, store: PointStore, backend: Backend,
                 batch_size: int | None = None,
                 on_row: Callable[[dict[str, Any]], None] | None = None,
                 scenarios: tuple[Any, ...] | None = None) -> None:
        self.spec, self.store, self.backend = spec, store, backend
        self.batch_size, self.on_row = batch_size, on_row
        self.scenarios = spec.scenarios if scenarios is None else scenarios
        self.bounds: list[dict[str, float]] = []  # per scenario, set from the hand design
        self.simulated = 0.0

    def tasks(self, design: Design) -> list[Task]:
        """One point per scenario: its values with the design's (only those are checked:
        the scenario's were when the spec was loaded)."""
        where = f"{self.spec.path}: design {design}"
        dv = validate_values({k: as_value(k, v) for k, v in design.items()}, where)
        named = {k: dv[k] for k in design}
        out = []
        for p in self.scenarios:
            values = {**p.values, **named}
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
            viol = [violation(r, b, self.spec.duration)
                    for r, b in zip(rows, self.bounds or [{}] * len(rows), strict=True)]
            out.append(Evaluation(d, costs, rows, viol))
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
    # the hand and tuned designs on the set with the validation seeds instead of its own
    unseen: tuple[Evaluation, Evaluation] | None = None


def worst_terms(ev: Evaluation, duration: float) -> dict[str, float]:
    """Each cost term's worst value over the design's scenarios (inf if one diverged)."""
    if ev.diverged:
        return dict.fromkeys(COST_TERMS, math.inf)
    per = [scenario_terms(r, duration) for r in ev.rows]
    return {k: max(p[k] for p in per) for k in COST_TERMS}


def worse_than_hand(hand: Evaluation, best: Evaluation, duration: float
                    ) -> dict[str, tuple[float, float]]:
    """The cost terms whose worst case over the set is worse for the tuned design than for
    the hand design: term -> (hand, tuned)."""
    h, b = worst_terms(hand, duration), worst_terms(best, duration)
    return {k: (h[k], b[k]) for k in COST_TERMS
            if b[k] > h[k] * (1 + 1e-9) + 1e-12 and not (math.isinf(h[k]) and math.isinf(b[k]))}


def unseen_scenarios(spec: TuneSpec) -> tuple[Any, ...]:
    """The set with its noise seeds replaced by the validation seeds (each other cell
    once per seed), for a winner checked on noise it was not tuned on."""
    cells: dict[str, Any] = {}
    for p in spec.scenarios:
        key = json.dumps({k: v for k, v in p.values.items() if k != "sensor.seed"},
                         sort_keys=True, default=str)
        cells.setdefault(key, p)
    return tuple(replace(p, values={**p.values, "sensor.seed": s},
                         swept={**p.swept, "sensor.seed": s})
                 for p in cells.values() for s in spec.validation_seeds)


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
    n_unseen = 2 * len(unseen_scenarios(spec)) if spec.validation_seeds else 0
    total = gens * spec.popsize * n_set + 2 * n_set + n_margin + n_unseen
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
    evaluator.bounds = constraint_bounds(spec, hand.rows)
    hand = evaluator([spec.hand()])[0]   # its own constraints (held unless a factor < 1)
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
        finite = [e.worst for e in evals if not e.diverged and e.feasible]
        h = {"generation": gen, "best_worst_cost": _j(best[0]), "best_rank": best[0],
             "best_design": best[1], "generation_best": _j(g_best.rank(spec.duration)),
             "generation_median": _j(float(np.median(finite))) if finite else None,
             "diverged_designs": sum(1 for e in evals if e.diverged),
             "infeasible_designs": sum(1 for e in evals if not e.diverged
                                       and not e.feasible),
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
    unseen = None
    if spec.validation_seeds:  # the winner on noise it was not tuned on, beside the hand
        check = Evaluator(spec, store, backend, batch_size, on_row=lambda _r: bar.update(),
                          scenarios=unseen_scenarios(spec))
        h_u = check([spec.hand()])[0]
        check.bounds = constraint_bounds(spec, h_u.rows)
        unseen = (check([spec.hand()])[0], check([best_design])[0])
        evaluator.simulated += check.simulated
    bar.close()
    store.close()
    wall = time.perf_counter() - t0
    log("done", best_worst_cost=_j(best_eval.worst), hand_worst_cost=_j(hand.worst),
        wall_s=round(wall, 3), simulated_s=evaluator.simulated)
    return TuneResult(spec, hand, best_eval, history, margins, len(store.done), wall, out,
                      unseen)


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
