"""Tables for docs/reproduction.md: the published scenarios at several control rates, and
what each 1 kHz change buys (cumulative ablation from the published values to example*.yaml).

    .venv/bin/python tools/reproduce.py > out/reproduction_tables.md
"""

from __future__ import annotations

import sys
from dataclasses import replace
from pathlib import Path

from sliding_force.analysis.report import check_claims
from sliding_force.core.scenario import build_scenario, load_scenario
from sliding_force.core.simulation import simulate, summary

ROOT = Path(__file__).resolve().parents[1] / "config" / "scenarios"

ABLATION = {
    "paper_example1": [
        ("published values", {}),
        ("+ delta = 300 N/s", {"controller.delta": 300.0}),
        ("+ normalised estimator, gamma = 400 1/s", {"estimator.normalised": True,
                                                     "estimator.gamma": 400.0}),
        ("+ 1 s smooth ramp reference", {"reference.kind": "ramp", "reference.ramp_time": 1.0}),
        ("+ saturation, phi = 1000 N/s", {"controller.switching": "saturation",
                                          "controller.phi": (1000.0, 1000.0)}),
        ("+ epsilon = 1e-4 in eq. 18 (= example1.yaml)", {"controller.epsilon": 1e-4}),
    ],
    "paper_example2": [
        ("published values", {}),
        ("+ delta = 3000 N/s", {"controller.delta": 3000.0}),
        ("+ 1 s smooth ramp reference", {"reference.kind": "ramp", "reference.ramp_time": 1.0}),
        ("+ saturation, phi = 1000 N/s", {"controller.switching": "saturation",
                                          "controller.phi": (1000.0, 1000.0)}),
        ("+ epsilon = 1e-4 in eq. 18", {"controller.epsilon": 1e-4}),
        ("+ symmetric normalised estimator, gamma = 400 (= example2.yaml)",
         {"estimator.enabled": True, "estimator.normalised": True, "estimator.gamma": 400.0,
          "estimator.structure": "symmetric"}),
    ],
}


def row(label: str, s: dict, claims: dict) -> str:
    ax = s["axes"]

    def f(v: float | None, d: int = 3) -> str:
        return "—" if v is None else f"{v:.{d}g}"

    div = f"{s['diverged_at_s']:.3g} s" if s["diverged"] else "no"
    met = check_claims(s, claims)
    ok = "all" if met and all(met.values()) else ", ".join(k for k, v in met.items() if not v)
    k = f(s.get("stiffness_error_pct")) if s.get("estimator_enabled") else "—"
    dk = s.get("uncertainty_bound")
    dks = f"{dk[0][0]:.3g}, {dk[1][1]:.3g}" if dk and s.get("estimator_enabled") else "—"
    return (f"| {label} | {div} | {f(ax[0]['steady_state_error_pct'])} / "
            f"{f(ax[1]['steady_state_error_pct'])} | {f(ax[0]['settling_time_s'])} / "
            f"{f(ax[1]['settling_time_s'])} | {f(ax[0]['chattering_pp_N'])} / "
            f"{f(ax[1]['chattering_pp_N'])} | {k} | {dks} | {ok} |")


HEAD = ("| run | diverged | ss error % (x / y) | settling s (x / y) | chattering N (x / y) "
        "| K̂ error % | final D_k | claims not met |\n|---|---|---|---|---|---|---|---|")


def main() -> int:
    rates = [float(r) for r in (sys.argv[1:] or ["1000", "10000", "100000"])]
    for name in ("paper_example1", "paper_example2"):
        sc = load_scenario(ROOT / f"{name}.yaml")
        print(f"\n### {name}: published values at several control rates\n\n{HEAD}")
        for rate in rates:
            step = min(sc.integration_step, 0.5 / rate)
            r = simulate(replace(sc, integration_step=step), control_rate=rate)
            print(row(f"{rate:g} Hz", summary(r), sc.claims), flush=True)
        print(f"\n### {name}: what each change buys at 1 kHz (cumulative)\n\n{HEAD}")
        values = dict(sc.values)
        for label, change in ABLATION[name]:
            values.update(change)
            step_sc = build_scenario(values, name, name, claims=sc.claims)
            print(row(label, summary(simulate(step_sc)), sc.claims), flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
