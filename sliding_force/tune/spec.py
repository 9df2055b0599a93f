"""Tune specifications: which scenario values to search, within what bounds, over which set.

A spec is YAML (config/tune/example1_gains.yaml)::

    name: example1_gains
    base: ../scenarios/example1.yaml     # the hand design (relative to the spec)
    duration: 4.0                        # model time per evaluation (s)
    window: 1.0                          # metrics window at the end (s)
    fixed: {sensor.noise_std: 0.02}      # conditions of every scenario, optional
    scenarios:                           # the set: a grid exactly as a sweep's ``grid:``
      environment.stiffness: {log: [3.0e2, 3.0e3], n: 3}
      sensor.seed: [1, 2]
    params:                              # any numeric dotted names, with bounds
      controller.delta: {bounds: [30.0, 3000.0], scale: log}     # scale: log | linear
    cost: {steady_state_error_pct: 1.0, settling_time_s: 1.0, chattering_N: 1.0}
    constraints: {effort_pp_Nm: hand, environment_velocity_pp: hand}   # the default
    optimizer: {popsize: 8, generations: 12, sigma0: 0.25, seed: 1}
    margin: {bracket: [0.1, 10.0], steps: 5}   # margin to divergence per parameter
    validation: {seeds: [11, 12, 13]}          # sensor seeds the winner is checked on

Cost terms and constraints (the worse axis or joint of a scenario's row, sweep/runner.py):
steady_state_error_pct, settling_time_s, overshoot_pct, chattering_N, stiffness_error_pct,
tracking_rms_pct, tracking_max_pct, effort_pp_Nm, effort_rate_max (N·m/s),
environment_velocity_pp (m/s). A constraint bounds a term in every scenario of the set: a
number, ``hand`` (no worse than the hand design in that scenario) or ``{hand: f}`` (f times
it); a design that breaks one anywhere is infeasible, ranked after every feasible design
whatever its cost. When the set's reference moves (not a set-point kind) the default cost
also weighs tracking_rms_pct. ``constraints: {}`` turns them off.
A vec2 or mat2 parameter is searched as one number v, set as (v, v) or v·I, starting from
its first element. The scenario set is built by the sweep loader, so its names, values and
points are checked the same way; errors name the file and the key.
"""

from __future__ import annotations

import hashlib
import json
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from sliding_force.core.params import SETPOINT_KINDS
from sliding_force.core.schema import BY_NAME
from sliding_force.sweep.spec import (
    Point,
    SweepSpecError,
    _check_name,
    _err,
    _mapping,
    _number,
    read_doc,
    spec_from_doc,
)

TOP_KEYS = ("name", "description", "base", "duration", "window", "fixed", "scenarios",
            "params", "cost", "constraints", "optimizer", "margin", "validation")
COST_TERMS = ("steady_state_error_pct", "settling_time_s", "overshoot_pct", "chattering_N",
              "stiffness_error_pct", "tracking_rms_pct", "tracking_max_pct", "effort_pp_Nm",
              "effort_rate_max", "environment_velocity_pp")
OPTIMIZER_KEYS = {"popsize": 8, "generations": 12, "sigma0": 0.25, "seed": 1}
DEFAULT_COST = {"steady_state_error_pct": 1.0, "settling_time_s": 1.0, "chattering_N": 1.0}
DEFAULT_CONSTRAINTS = {"effort_pp_Nm": ("hand", 1.0), "environment_velocity_pp": ("hand", 1.0)}
DEFAULT_VALIDATION_SEEDS = (11, 12, 13)
Bound = tuple[str, float]  # ("hand", factor) or ("abs", value)


@dataclass(frozen=True)
class Param:
    """One searched value: ``name`` within [lo, hi], on a log or linear scale."""

    name: str
    lo: float
    hi: float
    log: bool

    def encode(self, v: float) -> float:
        """The value as a coordinate in [0, 1] (clipped to the bounds)."""
        v = min(max(v, self.lo), self.hi)
        if self.log:
            return (math.log(v) - math.log(self.lo)) / (math.log(self.hi) - math.log(self.lo))
        return (v - self.lo) / (self.hi - self.lo)

    def decode(self, u: float) -> float:
        """A coordinate in [0, 1] as a value, to 6 significant digits."""
        u = min(max(float(u), 0.0), 1.0)
        v = (math.exp(math.log(self.lo) + u * (math.log(self.hi) - math.log(self.lo)))
             if self.log else self.lo + u * (self.hi - self.lo))
        return float(f"{min(max(v, self.lo), self.hi):.6g}")


@dataclass(frozen=True)
class TuneSpec:
    path: Path
    name: str
    base: Path
    duration: float
    window: float
    scenarios: tuple[Point, ...]        # the set; each with the base design's values
    axes: dict[str, list[Any]]
    fixed: dict[str, Any]
    params: tuple[Param, ...]
    cost: dict[str, float]
    constraints: dict[str, Bound]
    validation_seeds: tuple[int, ...]
    popsize: int
    generations: int
    sigma0: float
    seed: int
    margin_bracket: tuple[float, float]
    margin_steps: int
    fingerprint: str                    # what a resumed tune must share (not generations)

    def hand(self) -> dict[str, float]:
        """The base design's value of each parameter (first element of a vec2/mat2)."""
        values = self.scenarios[0].values
        return {p.name: float(np.asarray(values[p.name], dtype=float).flat[0])
                for p in self.params}


def as_value(name: str, v: float) -> Any:
    """A searched number in its schema form: v, (v, v) or v·I."""
    kind = BY_NAME[name].kind
    return v if kind == "float" else [v, v] if kind == "vec2" else [[v, 0.0], [0.0, v]]


def _params(where: str, body: Any) -> tuple[Param, ...]:
    body = _mapping(where, "params", body)
    if not body:
        raise _err(where, "params", "no parameters to tune")
    out = []
    for name, b in body.items():
        ctx = f"params.{name}"
        _check_name(where, name, "params")
        if BY_NAME[name].kind not in ("float", "vec2", "mat2"):
            raise _err(where, ctx, "only float, vec2 and mat2 values can be tuned")
        b = _mapping(where, ctx, b)
        unknown = [k for k in b if k not in ("bounds", "scale")]
        if unknown:
            raise _err(where, f"{ctx}.{unknown[0]}", "unknown key (known: bounds, scale)")
        br = b.get("bounds")
        if not (isinstance(br, list) and len(br) == 2):
            raise _err(where, f"{ctx}.bounds", "expected [lo, hi]")
        scale = b.get("scale", "log")
        if scale not in ("log", "linear"):
            raise _err(where, f"{ctx}.scale", f"expected log or linear, got {scale!r}")
        lo, hi = (_number(where, f"{ctx}.bounds", v, positive=scale == "log") for v in br)
        if not lo < hi:
            raise _err(where, f"{ctx}.bounds", "expected lo < hi")
        for v in (lo, hi):
            try:
                BY_NAME[name].validate(as_value(name, v))
            except ValueError as exc:
                raise _err(where, f"{ctx}.bounds", str(exc)) from None
        out.append(Param(name, lo, hi, scale == "log"))
    return tuple(out)


def _cost(where: str, body: Any) -> dict[str, float]:
    if body is None:
        return dict(DEFAULT_COST)
    body = _mapping(where, "cost", body)
    for k in body:
        if k not in COST_TERMS:
            raise _err(where, f"cost.{k}", f"unknown term (known: {', '.join(COST_TERMS)})")
    cost = {k: _number(where, f"cost.{k}", v) for k, v in body.items()}
    if not any(v > 0 for v in cost.values()) or any(v < 0 for v in cost.values()):
        raise _err(where, "cost", "weights must be >= 0 with at least one > 0")
    return cost


def _constraints(where: str, body: Any) -> dict[str, Bound]:
    if body is None:
        return dict(DEFAULT_CONSTRAINTS)
    body = _mapping(where, "constraints", body)
    out: dict[str, Bound] = {}
    for k, v in body.items():
        ctx = f"constraints.{k}"
        if k not in COST_TERMS:
            raise _err(where, ctx, f"unknown term (known: {', '.join(COST_TERMS)})")
        if v == "hand":
            out[k] = ("hand", 1.0)
        elif isinstance(v, dict) and list(v) == ["hand"]:
            out[k] = ("hand", _number(where, f"{ctx}.hand", v["hand"], positive=True))
        else:
            try:
                out[k] = ("abs", _number(where, ctx, v))
            except SweepSpecError:
                raise _err(where, ctx, f"expected a number, hand or {{hand: factor}}, got "
                                       f"{v!r}") from None
    return out


def _validation(where: str, body: Any) -> tuple[int, ...]:
    body = _mapping(where, "validation", body or {})
    for k in body:
        if k != "seeds":
            raise _err(where, f"validation.{k}", "unknown key (known: seeds)")
    seeds = body.get("seeds", list(DEFAULT_VALIDATION_SEEDS))
    if not (isinstance(seeds, list) and all(isinstance(s, int) and not isinstance(s, bool)
                                            for s in seeds)):
        raise _err(where, "validation.seeds", f"expected a list of integers, got {seeds!r}")
    return tuple(seeds)


def _int(where: str, key: str, v: Any, lo: int) -> int:
    if isinstance(v, bool) or not isinstance(v, int) or v < lo:
        raise _err(where, key, f"expected an integer >= {lo}, got {v!r}")
    return v


def load_tune_spec(path: str | Path) -> TuneSpec:
    """Read and validate a tune spec; the scenario set is built (and checked) here."""
    path = Path(path)
    where = str(path)
    doc = read_doc(path)
    for key in doc:
        if key not in TOP_KEYS:
            raise _err(where, str(key), f"unknown key (known: {', '.join(TOP_KEYS)})")
    if "scenarios" not in doc:
        raise _err(where, "scenarios", "required: the scenario set as a grid")
    params = _params(where, doc.get("params"))
    axes_doc = _mapping(where, "scenarios", doc["scenarios"])
    fixed_doc = _mapping(where, "fixed", doc.get("fixed") or {})
    for p in params:
        if p.name in axes_doc or p.name in fixed_doc:
            raise _err(where, f"params.{p.name}", "also set by scenarios or fixed")
    sweep_doc = {k: doc[k] for k in ("base", "duration", "window", "fixed") if k in doc}
    sweep_doc["grid"] = axes_doc
    try:
        sw = spec_from_doc(sweep_doc, path)
    except SweepSpecError as exc:
        raise SweepSpecError(str(exc).replace(": grid.", ": scenarios.")) from None
    opt = _mapping(where, "optimizer", doc.get("optimizer") or {})
    for k in opt:
        if k not in OPTIMIZER_KEYS:
            raise _err(where, f"optimizer.{k}", f"unknown key (known: {', '.join(OPTIMIZER_KEYS)})")
    o = {**OPTIMIZER_KEYS, **opt}
    popsize = _int(where, "optimizer.popsize", o["popsize"], 2)
    generations = _int(where, "optimizer.generations", o["generations"], 1)
    seed = _int(where, "optimizer.seed", o["seed"], 1)
    sigma0 = _number(where, "optimizer.sigma0", o["sigma0"], positive=True)
    mdoc = _mapping(where, "margin", doc.get("margin") or {})
    for k in mdoc:
        if k not in ("bracket", "steps"):
            raise _err(where, f"margin.{k}", "unknown key (known: bracket, steps)")
    br = mdoc.get("bracket", [0.1, 10.0])
    if not (isinstance(br, list) and len(br) == 2):
        raise _err(where, "margin.bracket", "expected [lo, hi] factors around 1")
    mlo, mhi = (_number(where, "margin.bracket", v, positive=True) for v in br)
    if not mlo <= 1.0 <= mhi or mlo == mhi:
        raise _err(where, "margin.bracket", f"expected lo <= 1 <= hi, got {br}")
    steps = _int(where, "margin.steps", mdoc.get("steps", 5), 0)
    cost = _cost(where, doc.get("cost"))
    if doc.get("cost") is None and sw.points and not _setpoint(sw.points[0].values):
        cost["tracking_rms_pct"] = 1.0   # a moving reference: how well it is tracked counts
    constraints = _constraints(where, doc.get("constraints"))
    seeds = _validation(where, doc.get("validation"))
    fp_doc = {"points": [p.key for p in sw.points], "params": [vars(p) for p in params],
              "cost": cost, "constraints": constraints, "popsize": popsize,
              "sigma0": sigma0, "seed": seed}
    fingerprint = hashlib.sha256(json.dumps(fp_doc, sort_keys=True).encode()).hexdigest()[:16]
    return TuneSpec(path, str(doc.get("name", path.stem)), sw.base, sw.duration, sw.window,
                    sw.points, sw.axes, dict(fixed_doc), params, cost, constraints, seeds,
                    popsize, generations, sigma0, seed, (mlo, mhi), steps, fingerprint)


def _setpoint(values: dict[str, Any]) -> bool:
    return values["reference.kind"] in SETPOINT_KINDS
