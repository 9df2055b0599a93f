"""What a tune leaves: the tuned scenario YAML, a report, a convergence plot, a validation.

- ``tuned.yaml``: the base scenario with the tuned values, each marked ``# tuned``, and a
  header naming the parameters, the scenario set and the worst-case costs.
- ``report.md`` / ``report.json``: hand design and tuned design side by side per cell, the
  best and worst cell, the margin to divergence of each parameter.
- ``convergence.png``: best worst-case cost so far and each generation's best and median.
- validation: the tuned scenario through the two ROS nodes in lockstep
  (``sliding-force run --mode lockstep``), compared with ``simulate`` of the same file.
"""

from __future__ import annotations

import json
import math
import os
import subprocess
import sys
from pathlib import Path
from typing import Any

import yaml

from sliding_force.core.scenario import load_scenario, read_yaml
from sliding_force.core.simulation import simulate, summary
from sliding_force.sweep.spec import display

from .runner import Evaluation, TuneResult, worse_than_hand, worst_terms
from .spec import as_value


class _Dumper(yaml.SafeDumper):
    """Sections as blocks, vectors and matrices inline (as the scenario files are)."""


_Dumper.add_representer(list, lambda d, v: d.represent_sequence(
    "tag:yaml.org,2002:seq", v, flow_style=True))


def _cell(spec: Any, i: int) -> str:
    p = spec.scenarios[i]
    return ", ".join(f"{k}={display(v)}" for k, v in p.swept.items())


def _fmt(c: float) -> str:
    return "diverged" if math.isinf(c) else f"{c:.4g}"


def write_tuned_yaml(res: TuneResult) -> Path:
    """The base scenario with the tuned values (comments say what, over what set, the cost)."""
    spec = res.spec
    doc = read_yaml(spec.base.read_text())
    tuned = {p.name: res.best.design[p.name] for p in spec.params}
    for name, v in tuned.items():
        sec, key = name.split(".", 1)
        doc.setdefault(sec, {})[key] = as_value(name, v)
    doc["name"] = f"{doc.get('name', spec.base.stem)}_tuned"
    doc["description"] = f"{doc.get('description', '')} Gains tuned by sliding-force tune " \
        f"({spec.name}).".strip()
    text = yaml.dump(doc, Dumper=_Dumper, sort_keys=False, width=100)
    lines, section = [], ""
    hand = spec.hand()
    for line in text.splitlines():
        if line and not line.startswith(" "):
            section = line.split(":", 1)[0]
        elif line.startswith("  ") and ":" in line:
            name = f"{section}.{line.strip().split(':', 1)[0]}"
            p = next((q for q in spec.params if q.name == name), None)
            if p is not None:
                line += f"  # tuned (hand {hand[name]:g}; bounds [{p.lo:g}, {p.hi:g}])"
        lines.append(line)
    axes = "; ".join(f"{k}: {', '.join(str(display(v)) for v in vals)}"
                     for k, vals in spec.axes.items())
    fixed = ", ".join(f"{k}={display(v)}" for k, v in spec.fixed.items()) or "none"
    head = [
        f"# Tuned by `sliding-force tune {spec.path}` from {spec.base.name}.",
        f"# Tuned: {', '.join(p.name for p in spec.params)} (CMA-ES, seed {spec.seed}, "
        f"{len(res.history)} generations of {spec.popsize}).",
        f"# Over {len(spec.scenarios)} scenarios x {spec.duration:g} s: {axes}; fixed: {fixed}.",
        f"# Cost per scenario: {' + '.join(f'{w:g}*{k}' for k, w in spec.cost.items())} "
        "(worse axis; diverged = infinite); worst case over the set:",
        f"#   tuned {_fmt(res.best.worst)}, hand design {_fmt(res.hand.worst)}.",
    ]
    path = res.out / "tuned.yaml"
    path.write_text("\n".join(head + lines) + "\n")
    return path


def convergence_plot(res: TuneResult) -> Path:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    h = res.history
    g = [r["generation"] + 1 for r in h]
    nan = float("nan")
    fig, ax = plt.subplots(figsize=(6, 3.6))
    ax.plot(g, [r["best_worst_cost"] if r["best_worst_cost"] is not None else nan for r in h],
            "-o", ms=3, label="best worst-case so far")
    ax.plot(g, [r["generation_best"] if r["generation_best"] is not None else nan for r in h],
            ".", label="generation best")
    ax.plot(g, [r["generation_median"] if r["generation_median"] is not None else nan
                for r in h], "x", ms=4, label="generation median (finite)")
    if not math.isinf(res.hand.worst):
        ax.axhline(res.hand.worst, color="0.4", ls="--", lw=1, label="hand design")
    ax.set_yscale("log")
    ax.set_xlabel("generation")
    ax.set_ylabel("worst-case cost over the set")
    ax.set_title(f"{res.spec.name}: CMA-ES, {len(res.spec.scenarios)} scenarios", fontsize=9)
    ax.legend(fontsize=7)
    fig.tight_layout()
    path = res.out / "convergence.png"
    fig.savefig(path, dpi=90)
    plt.close(fig)
    return path


def _extreme(ev: Evaluation, worst: bool) -> int:
    key = [c if not math.isinf(c) else 1e300 for c in ev.costs]
    return key.index(max(key) if worst else min(key))


def report_doc(res: TuneResult, validation: dict[str, Any] | None) -> dict[str, Any]:
    spec = res.spec
    hand = spec.hand()
    params = []
    for p in spec.params:
        m = res.margins.get(p.name, {})
        v = res.best.design[p.name]
        params.append({"name": p.name, "bounds": [p.lo, p.hi], "scale": "log" if p.log else
                       "linear", "hand": hand[p.name], "tuned": v,
                       **{k: f for k, f in m.items()},
                       **{f"{k}_value": v * f for k, f in m.items()}})
    cells = [{"cell": _cell(spec, i), "hand_cost": _j(res.hand.costs[i]),
              "tuned_cost": _j(res.best.costs[i]),
              "tuned_stability": res.best.rows[i]["stability"]}
             for i in range(len(spec.scenarios))]
    terms = {"hand": worst_terms(res.hand, spec.duration),
             "tuned": worst_terms(res.best, spec.duration)}
    unseen = None
    if res.unseen is not None:
        h_u, b_u = res.unseen
        unseen = {"seeds": list(spec.validation_seeds), "scenarios": len(h_u.rows),
                  "hand_worst": _j(h_u.worst), "tuned_worst": _j(b_u.worst),
                  "tuned_feasible": b_u.feasible, "tuned_diverged": b_u.diverged,
                  "terms": {"hand": worst_terms(h_u, spec.duration),
                            "tuned": worst_terms(b_u, spec.duration)},
                  "worse_than_hand": worse_than_hand(h_u, b_u, spec.duration)}
    return {"spec": str(spec.path), "name": spec.name, "params": params, "cells": cells,
            "constraints": {k: list(v) for k, v in spec.constraints.items()},
            "tuned_feasible": res.best.feasible, "terms": terms,
            "worse_than_hand": worse_than_hand(res.hand, res.best, spec.duration),
            "unseen": unseen,
            "hand_worst": _j(res.hand.worst), "tuned_worst": _j(res.best.worst),
            "best_cell": _cell(spec, _extreme(res.best, False)),
            "worst_cell": _cell(spec, _extreme(res.best, True)),
            "generations": len(res.history), "evaluations": res.evaluations,
            "wall_s": res.wall_s, "margin_bracket": list(spec.margin_bracket),
            "validation": validation}


def _j(c: float) -> float | None:
    return None if math.isinf(c) else c


def write_report(res: TuneResult, validation: dict[str, Any] | None) -> tuple[Path, Path]:
    d = report_doc(res, validation)
    spec = res.spec
    md = [f"# Tune {spec.name}", "",
          f"Spec `{spec.path}`, base `{spec.base}`; {len(spec.scenarios)} scenarios x "
          f"{spec.duration:g} s; CMA-ES ({d['generations']} generations of {spec.popsize}, "
          f"seed {spec.seed}); {d['evaluations']} evaluations in {res.wall_s:.1f} s wall.", "",
          f"Worst-case cost: **tuned {_fmt(res.best.worst)}**, hand design "
          f"{_fmt(res.hand.worst)}. Tuned design's best cell: {d['best_cell']}; worst cell: "
          f"{d['worst_cell']}.", "",
          "| parameter | bounds | hand | tuned | margin down (factor) | margin up (factor) |",
          "|---|---|---|---|---|---|"]
    lo, hi = spec.margin_bracket
    for p in d["params"]:
        def m(k: str, end: float, p: dict = p) -> str:
            f = p.get(k)
            if f is None:
                return "—"
            if isinstance(f, float) and math.isnan(f):
                return "diverges"
            more = "≥ " if f == end else ""
            return f"{more}{f:.3g} ({p['tuned'] * f:.4g})"
        md.append(f"| {p['name']} | [{p['bounds'][0]:g}, {p['bounds'][1]:g}] {p['scale']} | "
                  f"{p['hand']:g} | {p['tuned']:g} | {m('margin_down', lo)} | "
                  f"{m('margin_up', hi)} |")
    cons = ", ".join(f"{k} ≤ {f:g}× the hand design's" if kind == "hand" else f"{k} ≤ {f:g}"
                     for k, (kind, f) in spec.constraints.items()) or "none"
    md += ["", f"Constraints in every scenario: {cons}; the tuned design "
           f"{'meets them' if res.best.feasible else 'does NOT meet them'}.", "",
           "| term (worst over the set) | hand | tuned |", "|---|---|---|"]
    for k, hv in d["terms"]["hand"].items():
        md.append(f"| {k} | {hv:.4g} | {d['terms']['tuned'][k]:.4g} |")
    worse = d["worse_than_hand"]
    md += ["", "Where the tuned design is worse than the hand design (worst case over the "
           "set): " + (", ".join(f"{k} ({h:.4g} → {b:.4g})" for k, (h, b) in worse.items())
                      or "nowhere") + "."]
    u = d["unseen"]
    if u:
        md += ["", f"On the set with sensor seeds {u['seeds']} (not tuned on; "
               f"{u['scenarios']} scenarios): worst-case cost tuned {_fmt(u['tuned_worst'] if u['tuned_worst'] is not None else math.inf)}, "  # noqa: E501
               f"hand {_fmt(u['hand_worst'] if u['hand_worst'] is not None else math.inf)}; the tuned design "  # noqa: E501
               f"{'meets' if u['tuned_feasible'] else 'does NOT meet'} the constraints; worse "
               "than the hand design: " + (", ".join(
                   f"{k} ({h:.4g} → {b:.4g})" for k, (h, b) in u["worse_than_hand"].items())
                   or "nowhere") + "."]
    md += ["", "Margins: the factor each parameter alone can move by before some scenario of "
           f"the set diverges (bisection, bracket [{lo:g}, {hi:g}], ≥ = none within it).", "",
           "| cell | hand cost | tuned cost | tuned |", "|---|---|---|---|"]
    for c in d["cells"]:
        md.append(f"| {c['cell']} | {_fmt(c['hand_cost'] if c['hand_cost'] is not None else math.inf)} | "  # noqa: E501
                  f"{_fmt(c['tuned_cost'] if c['tuned_cost'] is not None else math.inf)} | "
                  f"{c['tuned_stability']} |")
    rt = (validation or {}).get("realtime")
    if rt:
        md += ["", "## Through the nodes in realtime (composed)", "", f"`{rt['command']}`:", ""]
        for i, r in enumerate(rt["runs"], 1):
            md.append(f"- run {i}: exit {r['exit_code']}, steady-state error "
                      f"{r.get('steady_state_error_pct')} %, effort p-p "
                      f"{r.get('effort_pp_Nm')} N·m, claims {r.get('claims_met')}")
    if validation and "command" in validation:
        md += ["", "## Validation through the two ROS nodes (lockstep)", "",
               f"`{validation['command']}`: exit {validation['exit_code']}; "
               f"lockstep equals simulate: {validation.get('equal')}.", ""]
        for ax in validation.get("lockstep_axes", []):
            md.append(f"- axis {ax['axis']}: steady-state error {ax['steady_state_error_pct']} %, "
                      f"settling {ax['settling_time_s']} s, chattering {ax['chattering_pp_N']} N")
    md_path = res.out / "report.md"
    md_path.write_text("\n".join(md) + "\n")
    js = res.out / "report.json"
    js.write_text(json.dumps(d, indent=1, default=str) + "\n")
    return md_path, js


METRIC_KEYS = ("steady_state_error_pct", "settling_time_s", "chattering_pp_N", "overshoot_pct")


def validate_lockstep(tuned: Path, duration: float, timeout: float = 300.0) -> dict[str, Any]:
    """Run the tuned scenario through both nodes in lockstep; compare with ``simulate``."""
    cmd = [sys.executable, "-m", "sliding_force.cli.main", "run", "--scenario", str(tuned),
           "--mode", "lockstep", "--duration", f"{duration:g}", "--json"]
    env = dict(os.environ, ROS_AUTOMATIC_DISCOVERY_RANGE="LOCALHOST")
    proc = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout, env=env)
    out: dict[str, Any] = {"command": "sliding-force " + " ".join(cmd[3:]),
                           "exit_code": proc.returncode}
    try:
        ros = json.loads(proc.stdout.strip().splitlines()[-1])
    except (IndexError, json.JSONDecodeError):
        out["error"] = (proc.stderr or proc.stdout)[-2000:]
        return out
    ref = summary(simulate(load_scenario(tuned), duration=duration))
    pick = [{k: a[k] for k in ("axis", *METRIC_KEYS)} for a in ros["axes"]]
    out["lockstep_axes"] = pick
    out["diverged"] = ros["diverged"]
    out["equal"] = ros["diverged"] == ref["diverged"] and all(
        _close(a.get(k), b.get(k)) for a, b in zip(pick, ref["axes"], strict=True)
        for k in METRIC_KEYS)
    return out


def validate_realtime(tuned: Path, runs: int, duration: float = 60.0,
                      timeout: float = 600.0) -> dict[str, Any]:
    """The tuned scenario through the nodes in realtime, composed, ``runs`` times: each run's
    exit code, whether its claims held, and its worse-axis metrics."""
    cmd = [sys.executable, "-m", "sliding_force.cli.main", "run", "--scenario", str(tuned),
           "--mode", "realtime", "--composed", "--duration", f"{duration:g}", "--json"]
    env = dict(os.environ, ROS_AUTOMATIC_DISCOVERY_RANGE="LOCALHOST")
    out: dict[str, Any] = {"command": "sliding-force " + " ".join(cmd[3:]), "runs": []}
    for _ in range(runs):
        proc = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout, env=env)
        run: dict[str, Any] = {"exit_code": proc.returncode}
        try:
            s = json.loads(proc.stdout.strip().splitlines()[-1])
            run["claims_met"] = s.get("claims_met")
            run["steady_state_error_pct"] = max(
                (a["steady_state_error_pct"] or math.inf) for a in s["axes"])
            run["effort_pp_Nm"] = max(v or math.inf for v in s["effort_pp_Nm"])
        except (IndexError, json.JSONDecodeError, KeyError, TypeError):
            run["error"] = (proc.stderr or proc.stdout)[-500:]
        out["runs"].append(run)
    return out


def _close(a: Any, b: Any) -> bool:
    """Equal, or equal floats but for the last bits (a settling time from node stamps)."""
    if isinstance(a, float) and isinstance(b, float):
        return math.isclose(a, b, rel_tol=1e-9, abs_tol=1e-12)
    return a == b
