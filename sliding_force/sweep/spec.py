"""Sweep specifications: a base scenario, the controllers to compare and the points to run.

A spec is YAML (docs/robustness.md shows the ones used there)::

    base: ../config/scenarios/example1.yaml    # relative to the spec file
    duration: 5.0                              # model time per point (s)
    window: 1.0                                # metrics window at the end (s), optional
    fixed: {reference.value: 10.0}             # overrides applied to every point, optional
    controllers:                               # label -> overrides; default {<type>: {}}
      sliding: {controller.type: sliding}
      pi: {controller.type: pi}
    grid:                                      # a full grid (or ``random:``, not both)
      environment.stiffness: {log: [1.0e2, 1.0e5], n: 7}
      environment.damping: [0.0, 10.0, 100.0]
    random:                                    # a seeded random sample
      n: 50
      seed: 1
      params:
        environment.stiffness: {log_uniform: [1.0e2, 1.0e5]}
        sensor.noise_std: {uniform: [0.0, 0.1]}
        controller.type: {choice: [sliding, pi]}
    maps: {x: environment.stiffness, y: environment.damping}
    margin:                                    # optional: per point, the margin to divergence
      key: controller.delta                    # a float, vec2 or mat2 scenario name
      bracket: [0.01, 100.0]                   # factors on the point's value (around 1)
      steps: 6                                 # bisections per direction (sweep/margin.py)

Every dotted name is a scenario name of ``core.schema.SPECS`` and every value is checked
against its spec (a scalar for a matrix means a·I). Every point is built as a scenario
when the spec is loaded, so a non-passive or otherwise invalid point is refused before
anything runs. Errors name the file and the key.
"""

from __future__ import annotations

import hashlib
import json
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import yaml

from sliding_force.core.scenario import (
    ScenarioError,
    build_scenario,
    flatten,
    read_yaml,
    validate_values,
)
from sliding_force.core.schema import BY_NAME

TOP_KEYS = ("base", "duration", "window", "fixed", "controllers", "grid", "random", "maps",
            "margin", "name", "description")
MARGIN_KEYS = ("key", "bracket", "steps")
RANDOM_KEYS = ("n", "seed", "params")
AXIS_FORMS = ("log", "linear", "values")
DISTRIBUTIONS = ("log_uniform", "uniform", "choice")
STABILITY = ("diverged", "oscillating", "settled")  # of a point, worst first


class SweepSpecError(ValueError):
    """A sweep spec that cannot be run; the message names the file and the key."""


@dataclass(frozen=True)
class Point:
    """One run: its controller label, the swept values, and the full validated values."""

    index: int
    controller: str
    swept: dict[str, Any]
    values: dict[str, Any] = field(repr=False)
    key: str = ""


@dataclass(frozen=True)
class Margin:
    """Margin to divergence of ``key``: factors searched toward the bracket's ends."""

    key: str
    bracket: tuple[float, float]
    steps: int = 6

    def doc(self) -> dict[str, Any]:
        return {"key": self.key, "bracket": list(self.bracket), "steps": self.steps}


@dataclass(frozen=True)
class SweepSpec:
    path: Path
    name: str
    base: Path
    duration: float
    window: float
    controllers: dict[str, dict[str, Any]]
    axes: dict[str, list[Any]]          # grid axes (empty for a random sample)
    random: bool
    map_x: str
    map_y: str
    points: tuple[Point, ...]
    margin: Margin | None = None

    @property
    def swept_names(self) -> list[str]:
        return list(self.axes) if self.axes else list(
            dict.fromkeys(n for p in self.points for n in p.swept))


def _err(where: str, key: str, msg: str) -> SweepSpecError:
    return SweepSpecError(f"{where}: {key}: {msg}")


def _canon(v: Any) -> Any:
    if isinstance(v, tuple | list):
        return [_canon(x) for x in v]
    if isinstance(v, float) and v == int(v) and abs(v) < 1e15:
        return float(v)
    return v


def point_key(values: dict[str, Any], duration: float, window: float,
              margin: Margin | None = None) -> str:
    """Stable 16-hex-digit hash of everything that determines a point's result."""
    doc: dict[str, Any] = {"values": {k: _canon(values[k]) for k in sorted(values)},
                           "duration": float(duration), "window": float(window)}
    if margin is not None:
        doc["margin"] = margin.doc()
    text = json.dumps(doc, sort_keys=True, separators=(",", ":"))
    return hashlib.sha256(text.encode()).hexdigest()[:16]


def _check_name(where: str, name: Any, ctx: str) -> str:
    if not isinstance(name, str) or name not in BY_NAME:
        raise _err(where, f"{ctx}.{name}", "unknown scenario name (see docs/parameters.md "
                   "for the dotted names)")
    if name in ("simulation.duration",):
        raise _err(where, f"{ctx}.{name}", "set the sweep's top-level duration instead")
    return name


def _check_value(where: str, name: str, value: Any, ctx: str) -> Any:
    try:
        BY_NAME[name].validate(value)
    except ValueError as exc:
        raise _err(where, f"{ctx}.{name}", str(exc)) from None
    return value


def _mapping(where: str, key: str, value: Any) -> dict[str, Any]:
    if not isinstance(value, dict):
        raise _err(where, key, "expected a mapping")
    return value


def _number(where: str, key: str, value: Any, positive: bool = False) -> float:
    if isinstance(value, bool) or not isinstance(value, int | float) or not math.isfinite(value):
        raise _err(where, key, f"expected a number, got {value!r}")
    if positive and value <= 0:
        raise _err(where, key, f"must be > 0, got {value!r}")
    return float(value)


def _axis(where: str, name: str, body: Any) -> list[Any]:
    ctx = f"grid.{name}"
    if isinstance(body, list):
        if not body:
            raise _err(where, ctx, "empty list of values")
        return [_check_value(where, name, v, "grid") for v in body]
    if not isinstance(body, dict):
        raise _err(where, ctx, "expected a list of values or {log|linear: [lo, hi], n: N}")
    unknown = [k for k in body if k not in (*AXIS_FORMS, "n")]
    if unknown:
        raise _err(where, f"{ctx}.{unknown[0]}", f"unknown key (known: {', '.join(AXIS_FORMS)}, n)")
    forms = [k for k in AXIS_FORMS if k in body]
    if len(forms) != 1:
        raise _err(where, ctx, "give exactly one of log, linear, values")
    form = forms[0]
    if form == "values":
        return _axis(where, name, body["values"])
    lohi = body[form]
    if not (isinstance(lohi, list) and len(lohi) == 2):
        raise _err(where, f"{ctx}.{form}", "expected [lo, hi]")
    lo, hi = (_number(where, f"{ctx}.{form}", v, positive=form == "log") for v in lohi)
    n = body.get("n")
    if isinstance(n, bool) or not isinstance(n, int) or n < 1:
        raise _err(where, f"{ctx}.n", f"expected an integer >= 1, got {n!r}")
    vals = np.geomspace(lo, hi, n) if form == "log" else np.linspace(lo, hi, n)
    return [_check_value(where, name, float(f"{v:.6g}"), "grid") for v in vals]


def _draw(where: str, name: str, body: Any, rng: np.random.Generator) -> Any:
    ctx = f"random.params.{name}"
    body = _mapping(where, ctx, body)
    if len(body) != 1 or next(iter(body)) not in DISTRIBUTIONS:
        raise _err(where, ctx, f"expected one of {{{', '.join(DISTRIBUTIONS)}: ...}}")
    kind, arg = next(iter(body.items()))
    if kind == "choice":
        if not isinstance(arg, list) or not arg:
            raise _err(where, f"{ctx}.choice", "expected a non-empty list")
        return arg[int(rng.integers(len(arg)))]
    if not (isinstance(arg, list) and len(arg) == 2):
        raise _err(where, f"{ctx}.{kind}", "expected [lo, hi]")
    lo, hi = (_number(where, f"{ctx}.{kind}", v, positive=kind == "log_uniform") for v in arg)
    if hi < lo:
        raise _err(where, f"{ctx}.{kind}", "expected lo <= hi")
    if kind == "log_uniform":
        return float(f"{math.exp(rng.uniform(math.log(lo), math.log(hi))):.6g}")
    return float(f"{rng.uniform(lo, hi):.6g}")


def _overrides(where: str, key: str, body: Any) -> dict[str, Any]:
    body = _mapping(where, key, body or {})
    return {_check_name(where, n, key): _check_value(where, n, v, key) for n, v in body.items()}


def read_doc(path: Path) -> dict[str, Any]:
    """A spec file's top-level mapping; errors name the file."""
    where = str(path)
    try:
        doc = read_yaml(path.read_text())
    except OSError as exc:
        raise SweepSpecError(f"{where}: cannot read: {exc.strerror}") from None
    except yaml.YAMLError as exc:
        raise SweepSpecError(f"{where}: not valid YAML: {exc}") from None
    if not isinstance(doc, dict):
        raise SweepSpecError(f"{where}: expected a mapping at the top level")
    return doc


def load_spec(path: str | Path) -> SweepSpec:
    """Read and validate a sweep spec; every point is built (and so checked) here."""
    path = Path(path)
    return spec_from_doc(read_doc(path), path)


def _margin(where: str, body: Any) -> Margin:
    body = _mapping(where, "margin", body)
    for key in body:
        if key not in MARGIN_KEYS:
            raise _err(where, f"margin.{key}", f"unknown key (known: {', '.join(MARGIN_KEYS)})")
    name = _check_name(where, body.get("key"), "margin.key")
    if BY_NAME[name].kind not in ("float", "vec2", "mat2"):
        raise _err(where, "margin.key", f"{name} is not numeric")
    br = body.get("bracket")
    if not (isinstance(br, list) and len(br) == 2):
        raise _err(where, "margin.bracket", "expected [lo, hi] factors around 1")
    lo, hi = (_number(where, "margin.bracket", v, positive=True) for v in br)
    if not lo <= 1.0 <= hi or lo == hi:
        raise _err(where, "margin.bracket", f"expected lo <= 1 <= hi, got {br}")
    steps = body.get("steps", 6)
    if isinstance(steps, bool) or not isinstance(steps, int) or not 0 <= steps <= 30:
        raise _err(where, "margin.steps", f"expected an integer 0..30, got {steps!r}")
    return Margin(name, (lo, hi), steps)


def spec_from_doc(doc: dict[str, Any], path: Path) -> SweepSpec:
    """A validated spec from its mapping; ``path`` names it and anchors ``base``."""
    where = str(path)
    for key in doc:
        if key not in TOP_KEYS:
            raise _err(where, str(key), f"unknown key (known: {', '.join(TOP_KEYS)})")
    if "base" not in doc or not isinstance(doc["base"], str):
        raise _err(where, "base", "required: the base scenario file (relative to the spec)")
    base = (path.parent / doc["base"]).resolve()
    try:
        base_doc = read_yaml(base.read_text())
    except OSError as exc:
        raise _err(where, "base", f"cannot read {base}: {exc.strerror}") from None
    if not isinstance(base_doc, dict):
        raise _err(where, "base", f"{base}: expected a scenario mapping")
    try:
        base_flat = flatten(base_doc, str(base))
        validate_values(base_flat, str(base))
    except ScenarioError as exc:
        raise _err(where, "base", str(exc)) from None
    duration = _number(where, "duration", doc.get("duration", 10.0), positive=True)
    window = _number(where, "window", doc.get("window", 1.0), positive=True)
    if window > duration:
        raise _err(where, "window", f"longer than the duration ({window:g} > {duration:g} s)")
    fixed = _overrides(where, "fixed", doc.get("fixed"))
    ctrl_doc = _mapping(where, "controllers", doc.get("controllers") or {})
    controllers = {str(label): _overrides(where, f"controllers.{label}", body)
                   for label, body in ctrl_doc.items()}
    if ("grid" in doc) == ("random" in doc):
        raise _err(where, "grid", "give exactly one of grid and random")
    axes: dict[str, list[Any]] = {}
    samples: list[dict[str, Any]] = []
    if "grid" in doc:
        grid = _mapping(where, "grid", doc["grid"])
        if not grid:
            raise _err(where, "grid", "no axes")
        for name, body in grid.items():
            _check_name(where, name, "grid")
            axes[name] = _axis(where, name, body)
        samples = [dict(zip(axes, combo, strict=True))
                   for combo in _product(list(axes.values()))]
    else:
        rnd = _mapping(where, "random", doc["random"])
        for key in rnd:
            if key not in RANDOM_KEYS:
                raise _err(where, f"random.{key}", f"unknown key (known: {', '.join(RANDOM_KEYS)})")
        n, seed = rnd.get("n"), rnd.get("seed", 0)
        if isinstance(n, bool) or not isinstance(n, int) or n < 1:
            raise _err(where, "random.n", f"expected an integer >= 1, got {n!r}")
        if isinstance(seed, bool) or not isinstance(seed, int):
            raise _err(where, "random.seed", f"expected an integer, got {seed!r}")
        params = _mapping(where, "random.params", rnd.get("params"))
        if not params:
            raise _err(where, "random.params", "no parameters to sample")
        for name in params:
            _check_name(where, name, "random.params")
        rng = np.random.default_rng(seed)
        for _ in range(n):
            s = {name: _draw(where, name, body, rng) for name, body in params.items()}
            for name, v in s.items():
                _check_value(where, name, v, "random.params")
            samples.append(s)
    if not controllers:
        controllers = {"": {}}  # one unnamed controller: labelled by controller.type
    maps = _mapping(where, "maps", doc.get("maps") or {})
    for key in maps:
        if key not in ("x", "y"):
            raise _err(where, f"maps.{key}", "unknown key (known: x, y)")
    map_x = _check_name(where, maps.get("x", "environment.stiffness"), "maps")
    map_y = _check_name(where, maps.get("y", "environment.damping"), "maps")
    margin = _margin(where, doc["margin"]) if "margin" in doc else None
    points: list[Point] = []
    for label, ctrl in controllers.items():
        for s in samples:
            flat = {**base_flat, **fixed, **ctrl, **s}
            ctx = f"point {len(points)} ({label or 'base'}: {_describe(s)})"
            try:
                values = validate_values(flat, f"{where}: {ctx}")
                build_scenario(values, where=f"{where}: {ctx}")
            except ScenarioError as exc:
                raise SweepSpecError(str(exc)) from None
            points.append(Point(len(points), label or str(values["controller.type"]), dict(s),
                                values,
                                point_key(values, duration, window, margin)))
    return SweepSpec(path, str(doc.get("name", path.stem)), base, duration, window, controllers,
                     axes, "random" in doc, map_x, map_y, tuple(points), margin)


def _product(axes: list[list[Any]]) -> list[tuple[Any, ...]]:
    out: list[tuple[Any, ...]] = [()]
    for vals in axes:
        out = [(*o, v) for o in out for v in vals]
    return out


def display(value: Any) -> Any:
    """A swept value as one table cell: a·I and (v, v) become v."""
    if isinstance(value, list | tuple):
        flat = [x for row in value for x in (row if isinstance(row, list | tuple) else [row])]
        if len(flat) == 4 and flat[1] == flat[2] == 0 and flat[0] == flat[3]:
            return flat[0]
        if len(flat) == 2 and flat[0] == flat[1]:
            return flat[0]
        return json.dumps(value)
    return value


def _describe(s: dict[str, Any]) -> str:
    return ", ".join(f"{k}={display(v)}" for k, v in s.items())
