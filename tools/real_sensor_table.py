"""What each change of the real-sensor design buys (docs/real_sensor.md): every row is
example{1,2}_real_sensor.yaml with one change undone, headless, 10 s, true force.

    .venv/bin/python tools/real_sensor_table.py [--seeds 1 2 3] [--delays 1+1 1 2+1]

A delay case "d" is a sensor transport delay of d periods, "d+a" adds a declared actuation
delay of a periods ("1+1" is the designs as shipped: the realtime loop's timing); the
observer's prediction horizon is d + a in every row but the one that removes it. "d+a+x"
applies x more periods of actuation delay than declared (every effort late: what a held
effort does to the design, sustained). Figures are the worse axis and the median over the
seeds' noise realisations; a row that diverges for any seed says so. An override given per
example ({1: value, 2: value}) leaves the other example's design as it is.
"""

from __future__ import annotations

import argparse
import statistics
from pathlib import Path
from typing import Any

from sliding_force.core.scenario import load_scenario
from sliding_force.core.simulation import simulate, summary

ROOT = Path(__file__).resolve().parents[1]
SC = ROOT / "config" / "scenarios"

# (label, scenario file stem, overrides); "{ex}" is 1 or 2
ROWS: list[tuple[str, str, dict[str, Any]]] = [
    ("the 1 kHz design of example{ex}.yaml on this sensor", "example{ex}",
     {"sensor.noise_std": 0.05, "sensor.quantum": 0.01}),
    ("**real-sensor design**", "example{ex}_real_sensor", {}),
    ("− observer (and with it prediction, damping, eq. 5's observed term)",
     "example{ex}_real_sensor", {"observer.enabled": False}),
    ("− damping injection (B = 0)", "example{ex}_real_sensor", {"observer.damping": 0.0}),
    ("− filtered regressors (the observer's â_e; no Ĉ_e either)", "example{ex}_real_sensor",
     {"estimator.filter_bandwidth": 0.0, "estimator.damping": False}),
    ("− damping estimate (Ĉ_e = C_e_hat's diagonal, as the paper's estimator)",
     "example{ex}_real_sensor", {"estimator.damping": False}),
    ("− prediction", "example{ex}_real_sensor", {"observer.delay_periods": 0}),
    ("− layer from the robust term (phi_rate 0)", "example{ex}_real_sensor",
     {"controller.phi_rate": 0.0}),
    ("− δ = 3000 N/s, K_s N T/δ = 1/6 (example 1's 300 N/s: 1.67)", "example{ex}_real_sensor",
     {"controller.delta": {1: 300.0}}),
    ("− Λ = 5/s (example 1's published 1.5/s)", "example{ex}_real_sensor",
     {"controller.Lambda": "base"}),
    ("− observer force drift 3e-5 (1e-4 N²/s)", "example{ex}_real_sensor",
     {"observer.force_drift": 1.0e-4}),
    ("− μ = 1e-8 (1e-6)", "example{ex}_real_sensor", {"estimator.mu": 1.0e-6}),
    ("− projection", "example{ex}_real_sensor", {"estimator.projection": False}),
    # issue 24 (model error): what each switch of example1_real_sensor_robust.yaml costs with
    # model = truth (what it buys under model error: tools/model_error_table.py)
    ("+ tool inertia estimate (estimator.inertia)", "example{ex}_real_sensor",
     {"estimator.inertia": True}),
    ("+ joints' disturbance observer (observer.disturbance_bandwidth 30 rad/s, no deadband)",
     "example{ex}_real_sensor", {"observer.disturbance_bandwidth": 30.0}),
    ("+ joints' disturbance observer with a 0.01 N·m deadband", "example{ex}_real_sensor",
     {"observer.disturbance_bandwidth": 30.0, "observer.disturbance_deadband": 0.01}),
    ("+ both (example1_real_sensor_robust.yaml's design)", "example{ex}_real_sensor",
     {"estimator.inertia": True, "observer.disturbance_bandwidth": 30.0,
      "observer.disturbance_deadband": 0.01}),
]


def _periods(case: str) -> tuple[int, int, int]:
    """A delay case "d[+a[+x]]" as (sensor d, declared actuation a, undeclared x)."""
    d, a, x = ([int(v) for v in case.split("+")] + [0, 0])[:3]
    return d, a, x


def _heading(case: str) -> str:
    d, a, x = _periods(case)
    return f"delay {d}+{a}" + (f", {x} more undeclared" if x else "") if a else f"delay {d}"


def _delay(case: str) -> dict[str, Any]:
    d, a, x = _periods(case)
    return {"sensor.delay_periods": d, "simulation.actuation_delay_periods": a + x,
            "observer.delay_periods": d + a}


def measure(stem: str, over: dict[str, Any]) -> dict[str, float] | str:
    sc = load_scenario(SC / f"{stem}.yaml", over)
    s = summary(simulate(sc))
    if s["diverged"]:
        return f"diverges at {s['diverged_at_s']:.3f} s"
    ax = s["axes"]
    settle = [a["settling_time_s"] for a in ax]
    return {
        "sse": max(a["steady_state_error_pct"] for a in ax),
        "pp": max(100.0 * a["chattering_pp_N"] / abs(a["desired_N"]) for a in ax),
        "settle": max(99.0 if v is None else v for v in settle),
        "vpp": 1e3 * max(o["velocity_pp_mps"] for o in s["environment_oscillation"]),
        "kerr": s.get("stiffness_error_max_pct") if s["stiffness_true"] else None,
        "tpp": max(s["effort_pp_Nm"]),
    }


def cell(results: list[dict[str, float] | str]) -> str:
    bad = [r for r in results if isinstance(r, str)]
    if bad:
        return bad[0]
    med = {k: statistics.median(r[k] for r in results) if results[0][k] is not None else None
           for k in results[0]}
    text = (f"{med['sse']:.4f} / {med['pp']:.3f} / {med['settle']:.2f} / {med['vpp']:.3f}")
    return (text + (f" / {med['kerr']:.3f}" if med["kerr"] is not None else "")
            + f" / τ {med['tpp']:.3g}")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, nargs="+", default=[1, 2, 3])
    ap.add_argument("--delays", nargs="+", default=["1+1", "1", "2+1", "1+1+1"])
    args = ap.parse_args()
    print("Cells: steady-state error % / true-force peak-to-peak % of F_d / 2 % settling s / "
          "ẋ_e peak-to-peak mm/s / K̂_e error % (max over the last second; example 1) / "
          "τ: effort peak-to-peak N·m (the larger joint, last second); "
          f"median over sensor seeds {args.seeds}.\n")
    cols = [(ex, dl) for ex in (1, 2) for dl in args.delays]
    print("| change | " + " | ".join(f"example {ex}, {_heading(dl)}" for ex, dl in cols)
          + " |")
    print("|---|" + "---|" * len(cols))
    for label, stem, over in ROWS:
        cells = []
        for ex, dl in cols:
            o = {**_delay(dl), **{k: v.get(ex) if isinstance(v, dict) else v
                                  for k, v in over.items()}}
            o = {k: v for k, v in o.items() if v is not None}
            base = load_scenario(SC / f"example{ex}.yaml")
            if o.get("controller.Lambda") == "base":
                o["controller.Lambda"] = list(base.controller.lam)
            if stem == "example{ex}":  # the old design knows nothing of the delay
                o = {k: v for k, v in o.items() if not k.startswith("observer.")}
            cells.append(cell([measure(stem.format(ex=ex), {**o, "sensor.seed": s})
                               for s in args.seeds]))
        print(f"| {label.format(ex='1/2')} | " + " | ".join(cells) + " |", flush=True)


if __name__ == "__main__":
    main()
