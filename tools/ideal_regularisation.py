"""How close to the printed law can the continuous-time loop get (issue 12)?

One-at-a-time sweeps over decades of the three regularisations around
config/scenarios/paper_example{1,2}_ideal.yaml (the published values with sgn → sat(s/φ),
φ = 10⁻³ N/s, and eq. 18 with the printed ‖w‖), with the law inside the integrator
(``simulate_continuous``, Radau, rtol 10⁻⁶):

    phi     saturation width of eq. 15's sgn (N/s); "sign" is the printed eq. 15
    delta   δ of eqs. 7/14 (N/s); the published scenarios use 10⁻³
    epsilon ε in eq. 18's denominator, for the printed ‖w‖ ("paper") and ‖w‖² ("squared");
            "off" removes eq. 18

Each row says whether the run exists (finished the duration, or where and why the guard
stopped it), the solver's smallest step, and the claims' metrics.

``--estimator`` instead runs paper_example1_ideal.yaml with a larger γ or F_d (the K̂_e and
D_k claims) and evaluates four readings of eqs. 30–34 on each run. In continuous time with
no environment damping and the exact ẍ_e, eq. 25 gives e = (K̂_e − K_e) x_e per axis, so
eq. 34's δ is exactly K_e/K̂_e − 1 and each reading is a functional of the K̂_e trajectory:

    (a) ḋ = sign(δ) δ̇, eqs. 30–32 with ERRATA 4's dot (implemented): d = d(0) − |δ(0)| + |δ|
    (b) ḋ = sign(δ) δ = |δ|, eq. 32 as printed:                      d = d(0) + ∫|δ| dt
    (c) ḋ = −|δ̇|, d shrinks by every change of δ:                    d = d(0) − TV(δ)
    (d) ḋ = −|δ|, d shrinks at the rate of the current error:         d = d(0) − ∫|δ| dt

(a) is also the run's own D_k column, which the table shows next to it as a check.

    .venv/bin/python tools/ideal_regularisation.py [--examples 1,2] [--workers 2] \
        [--duration 10] [--max-wall 60] > out/ideal_regularisation.md
    .venv/bin/python tools/ideal_regularisation.py --estimator [--workers 2]
"""

from __future__ import annotations

import argparse
import sys
from concurrent.futures import ProcessPoolExecutor
from multiprocessing import get_context
from pathlib import Path
from typing import Any

from sliding_force.analysis.report import check_claims
from sliding_force.core.continuous import simulate_continuous
from sliding_force.core.scenario import load_scenario
from sliding_force.core.simulation import SimResult, summary

ROOT = Path(__file__).resolve().parents[1] / "config" / "scenarios"

PHI = (1e3, 10.0, 1.0, 1e-1, 1e-2, 1e-3, 1e-4, 1e-5)
DELTA = (10.0, 1.0, 1e-1, 1e-2, 1e-3, 1e-4)
EPS_PAPER = (1e-1, 1e-3, 1e-5, 1e-7, 1e-9)
EPS_SQUARED = (1e-3, 1e-5, 1e-9)


def settings() -> list[tuple[str, dict[str, Any]]]:
    """(label, overrides of the ideal file) for every row of one example."""
    rows: list[tuple[str, dict[str, Any]]] = []
    rows += [(f"phi = {v:g}", {"controller.phi": (v, v)}) for v in PHI]
    rows.append(("phi = 0 (sign, printed)", {"controller.switching": "sign"}))
    rows += [(f"delta = {v:g}", {"controller.delta": v}) for v in DELTA]
    rows += [(f"paper, eps = {v:g}", {"controller.epsilon": v}) for v in EPS_PAPER]
    rows += [(f"squared, eps = {v:g}", {"controller.absorption": "squared",
                                        "controller.epsilon": v}) for v in EPS_SQUARED]
    rows.append(("eq. 18 off", {"controller.absorption": "off"}))
    return rows


# (label, overrides of paper_example1_ideal.yaml) for the estimator claims.
ESTIMATOR: tuple[tuple[str, dict[str, Any]], ...] = (
    ("published: gamma = 100, F_d = 10 N", {}),
    ("gamma = 1e3", {"estimator.gamma": 1e3}),
    ("gamma = 1e4", {"estimator.gamma": 1e4}),
    ("gamma = 1e5", {"estimator.gamma": 1e5}),
    ("F_d = 30 N", {"reference.value": (30.0, 30.0)}),
    ("F_d = 100 N", {"reference.value": (100.0, 100.0)}),
    ("normalised, gamma = 400 1/s", {"estimator.normalised": True, "estimator.gamma": 400.0}),
)


def readings(res: SimResult) -> dict[str, list[float]]:
    """Final d_k11, d_k22 under readings (a)-(d) of eqs. 30-34, from δ = K_e/K̂_e − 1."""
    t = res.col("t")
    out: dict[str, list[float]] = {"a": [], "b": [], "c": [], "d": []}
    for ii, k in (("11", 0), ("22", 3)):
        K_e = res.scenario.environment.stiffness.matrix_at((0.0, 0.0))[k]
        d0 = res.scenario.controller.D_k[k]
        delta = K_e / res.col(f"Khat_{ii}") - 1.0
        area = float(sum(0.5 * (abs(a) + abs(b)) * (t1 - t0) for a, b, t0, t1
                         in zip(delta[:-1], delta[1:], t[:-1], t[1:], strict=True)))
        tv = float(sum(abs(b - a) for a, b in zip(delta[:-1], delta[1:], strict=True)))
        out["a"].append(d0 - abs(float(delta[0])) + abs(float(delta[-1])))
        out["b"].append(d0 + area)
        out["c"].append(max(0.0, d0 - tv))
        out["d"].append(max(0.0, d0 - area))
    return out


def run_one(job: tuple[str, str, dict[str, Any], float | None, float]) -> dict[str, Any]:
    """One continuous run of ``name`` with ``overrides``: the summary with the claims checked,
    the label and, with the estimator on, the readings of eqs. 30–34."""
    name, label, overrides, duration, max_wall = job
    sc = load_scenario(ROOT / f"{name}.yaml", overrides)
    res = simulate_continuous(sc, duration, max_wall_s=max_wall)
    s = summary(res)
    s["label"], s["claims_met"] = label, check_claims(s, sc.claims)
    if sc.controller.estimator.enabled and len(res.data):
        s["readings"] = readings(res)
    return s


def _f(v: float | None) -> str:
    return "—" if v is None else f"{v:.3g}"


def outcome(s: dict[str, Any]) -> str:
    """'10 s' if the run finished, else where the guard stopped it and the kind of stop."""
    if not s["diverged"]:
        return f"{s['duration_s']:.3g} s"
    reason = s["divergence_reason"] or ""
    kind = ("step collapse" if reason.startswith("step size collapsed")
            else "solver failure" if reason.startswith("solver failed")
            else "wall-time guard" if reason.startswith("wall time")
            else "right-hand side failed" if reason.startswith("right-hand side")
            else "left the bounds")
    return f"**stops at {s['diverged_at_s']:.3g} s** ({kind})"


HEAD = ("| setting | run exists to | min step s | wall s | sse % x / y | settling s x / y "
        "| chatter N x / y | K̂ err % | D_k final | claims met |\n"
        "|---|---|---|---|---|---|---|---|---|---|")


def row(s: dict[str, Any]) -> str:
    ax, sol = s["axes"], s.get("solver", {})
    met = s["claims_met"]
    ok = ("all" if all(met.values()) else
          ", ".join(k.removesuffix("_pct").removesuffix("_s") for k, v in met.items() if v)
          or "none")
    dk = s.get("uncertainty_bound") if s.get("estimator_enabled") else None
    dks = f"{dk[0][0]:.3g}, {dk[1][1]:.3g}" if dk else "—"
    k = _f(s.get("stiffness_error_pct")) if s.get("estimator_enabled") else "—"
    pair = " / ".join
    return (f"| {s['label']} | {outcome(s)} | {_f(sol.get('min_step_s'))} | "
            f"{s['wall_time_s']:.1f} | "
            f"{pair(_f(a['steady_state_error_pct']) for a in ax)} | "
            f"{pair(_f(a['settling_time_s']) for a in ax)} | "
            f"{pair(_f(a['chattering_pp_N']) for a in ax)} | {k} | {dks} | {ok} |")


EST_HEAD = ("| setting | run exists to | sse % x / y | settling s x / y | K̂ err % | D_k of the run "
            "| (a) | (b) | (c) | (d) |\n" + "|---" * 10 + "|")


def est_row(s: dict[str, Any]) -> str:
    """One row of the estimator table: force metrics, K̂_e error, D_k under each reading."""
    ax, dk = s["axes"], s.get("uncertainty_bound")
    r = s.get("readings", {})

    def pair(v: list[float] | None) -> str:
        return "—" if not v else f"{v[0]:.3g}, {v[1]:.3g}"

    return (f"| {s['label']} | {outcome(s)} | "
            f"{' / '.join(_f(x['steady_state_error_pct']) for x in ax)} | "
            f"{' / '.join(_f(x['settling_time_s']) for x in ax)} | "
            f"{_f(s.get('stiffness_error_pct'))} | "
            f"{pair([dk[0][0], dk[1][1]] if dk else None)} | "
            + " | ".join(pair(r.get(k)) for k in "abcd") + " |")


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--examples", default="1,2", help="comma-separated: 1, 2 or both")
    ap.add_argument("--workers", type=int, default=1, help="parallel processes")
    ap.add_argument("--duration", type=float, default=None, help="model time, s (default 10)")
    ap.add_argument("--max-wall", type=float, default=60.0, help="wall-time guard per run, s")
    ap.add_argument("--estimator", action="store_true",
                    help="the K̂_e and D_k claims on paper_example1_ideal.yaml instead")
    args = ap.parse_args(argv)
    if args.estimator:
        names, rows, fmt = ["paper_example1_ideal"], list(ESTIMATOR), est_row
        title, head = "the estimator claims", EST_HEAD
    else:
        names = [f"paper_example{e.strip()}_ideal" for e in args.examples.split(",") if e]
        rows, fmt, title, head = settings(), row, "one setting changed", HEAD
    jobs = [(n, label, ov, args.duration, args.max_wall) for n in names for label, ov in rows]
    with ProcessPoolExecutor(max(1, args.workers), mp_context=get_context("spawn")) as pool:
        current = None
        for s in pool.map(run_one, jobs):  # in order: one table per example
            if s["scenario"] != current:
                current = s["scenario"]
                print(f"\n### {current}.yaml, continuous: {title}\n\n{head}")
            print(fmt(s), flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
