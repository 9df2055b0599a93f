"""What each change of the real-sensor design buys (docs/real_sensor.md): every row is
example{1,2}_real_sensor.yaml with one change undone, headless, 10 s, true force.

    .venv/bin/python tools/real_sensor_table.py [--seeds 1 2 3] [--delays 1+1 1 2+1]
        [--tables setpoint tracking]

A delay case "d" is a sensor transport delay of d periods, "d+a" adds a declared actuation
delay of a periods ("1+1" is the designs as shipped: the realtime loop's timing); the
observer's prediction horizon is d + a in every row but the one that removes it. "d+a+x"
applies x more periods of actuation delay than declared (every effort late: what a held
effort does to the design, sustained). Figures are the worse axis and the median over the
seeds' noise realisations; a row that diverges for any seed says so. An override given per
example ({1: value, 2: value}) leaves the other example's design as it is.

The tracking table (issue 23) runs the shipped timing only: the RMS error over the last 5 s
of a 2 N sine on 10 N at 0.5 / 1 / 2 Hz (% of the amplitude), and a press and release
0 → 10 → 0 N (1 s ramps, 3 s hold): the largest error over the hold and over its last 2.5 s
(% of the press), and the smallest force on the release while F_d > 0.01 N (the force's
own ripple) and over the 5 s at rest after it (N).
"""

from __future__ import annotations

import argparse
import math
import statistics
from pathlib import Path
from typing import Any

import numpy as np

from sliding_force.core.scenario import load_scenario
from sliding_force.core.simulation import simulate, summary

ROOT = Path(__file__).resolve().parents[1]
SC = ROOT / "config" / "scenarios"
# the switches of docs/real_sensor.md steps 11–14 off
BEFORE_TRACKING = {"observer.input_ramp": False, "observer.model_change_variance": False,
                   "observer.reference_model": False, "observer.reference_absorption": False}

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
    ("− steps 11–14 (the design before issue 23)", "example{ex}_real_sensor", BEFORE_TRACKING),
    ("− reference model (step 11: F_d − B ẋ_e)", "example{ex}_real_sensor",
     {"observer.reference_model": False, "observer.reference_absorption": False}),
    ("− its damping of its free motion (b = 3 N·s/m, Ĉ_e included → 0)",
     "example{ex}_real_sensor", {"observer.reference_damping": 0.0}),
    ("− its K̂_e lag (0.1 s → 0)", "example{ex}_real_sensor",
     {"observer.reference_stiffness_time": 0.0}),
    ("− reference-relative absorption (step 12: eq. 18 as printed)", "example{ex}_real_sensor",
     {"observer.reference_absorption": False}),
    ("− input ramp (step 13: x_r's mean held)", "example{ex}_real_sensor",
     {"observer.input_ramp": False}),
    ("− model-change variance (step 14)", "example{ex}_real_sensor",
     {"observer.model_change_variance": False}),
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
# tracking rows beyond the changes: what limits the press's hold
TRACK_ROWS = ROWS[1:2] + ROWS[-7:] + [
    ("− damping injection (B = 0)", "example{ex}_real_sensor", {"observer.damping": 0.0}),
    ("+ K̂_e(0) = K_e (no starting uncertainty; example 1)", "example{ex}_real_sensor",
     {"controller.K_e_hat": {1: [[1000.0, 0.0], [0.0, 1000.0]]}}),
    ("+ a noise-free sensor", "example{ex}_real_sensor",
     {"sensor.noise_std": 0.0, "sensor.quantum": 0.0}),
    ("+ a 0.02 N sensor (the observer told so)", "example{ex}_real_sensor",
     {"sensor.noise_std": 0.02, "observer.force_noise": 0.0205}),
]
SINE = {"reference.kind": "sine", "reference.value": [10.0, 10.0],
        "reference.amplitude": [2.0, 2.0]}
PRESS = {"reference.kind": "trapezoid", "reference.value": [10.0, 10.0],
         "reference.ramp_time": 1.0, "reference.hold_time": 3.0, "reference.release_time": 1.0}
FREQS = (0.5, 1.0, 2.0)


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


def _overrides(over: dict[str, Any], ex: int, extra: dict[str, Any]) -> dict[str, Any]:
    """A row's overrides for example ``ex`` on top of ``extra`` (a delay case, a reference):
    per-example values resolved, "base" Λ from example{ex}.yaml."""
    o = {**extra, **{k: v.get(ex) if isinstance(v, dict) else v for k, v in over.items()}}
    o = {k: v for k, v in o.items() if v is not None}
    if o.get("controller.Lambda") == "base":
        o["controller.Lambda"] = list(load_scenario(SC / f"example{ex}.yaml").controller.lam)
    return o


def setpoint_table(seeds: list[int], delays: list[str]) -> None:
    print("Cells: steady-state error % / true-force peak-to-peak % of F_d / 2 % settling s / "
          "ẋ_e peak-to-peak mm/s / K̂_e error % (max over the last second; example 1) / "
          "τ: effort peak-to-peak N·m (the larger joint, last second); "
          f"median over sensor seeds {seeds}.\n")
    cols = [(ex, dl) for ex in (1, 2) for dl in delays]
    print("| change | " + " | ".join(f"example {ex}, {_heading(dl)}" for ex, dl in cols)
          + " |")
    print("|---|" + "---|" * len(cols))
    for label, stem, over in ROWS:
        cells = []
        for ex, dl in cols:
            o = _overrides(over, ex, _delay(dl))
            if stem == "example{ex}":  # the old design knows nothing of the delay
                o = {k: v for k, v in o.items() if not k.startswith("observer.")}
            cells.append(cell([measure(stem.format(ex=ex), {**o, "sensor.seed": s})
                               for s in seeds]))
        print(f"| {label.format(ex='1/2')} | " + " | ".join(cells) + " |", flush=True)


def tracking_rms(stem: str, over: dict[str, Any], hz: float) -> float | str:
    """RMS of F − F_d over the last 5 s of the sine at ``hz``, % of its amplitude (worse
    axis)."""
    s = summary(simulate(load_scenario(SC / f"{stem}.yaml", {
        **over, **SINE, "reference.frequency_hz": hz})), 5.0)
    if s["diverged"]:
        return f"diverges at {s['diverged_at_s']:.3f} s"
    return max(a["tracking_rms_pct"] for a in s["axes"])


def press(stem: str, over: dict[str, Any]) -> tuple[float, float, float, float] | str:
    """The press and release: max |F − F_d| over the hold [1, 4] s and over [1.5, 4] s
    (% of the press), the least F on the release (4, 5] s while F_d > 0.01 N and the least
    F after it (N)."""
    r = simulate(load_scenario(SC / f"{stem}.yaml", {**over, **PRESS}))
    if r.diverged:
        return f"diverges at {r.diverged_at:.3f} s"
    t = r.col("t")
    hold, late = (t >= 1.0) & (t <= 4.0), (t >= 1.5) & (t <= 4.0)
    release, after = (t > 4.0) & (t <= 5.0), t > 5.0
    out = [0.0, 0.0, math.inf, math.inf]
    for ax in "xy":
        F, Fd = r.col("F_" + ax), r.col("Fd_" + ax)
        e = 100.0 * np.abs(F - Fd) / abs(PRESS["reference.value"][0])
        out = [max(out[0], float(e[hold].max())), max(out[1], float(e[late].max())),
               min(out[2], float(F[release & (Fd > 0.01)].min())),
               min(out[3], float(F[after].min()))]
    return out[0], out[1], out[2], out[3]


def _median_cell(values: list[float | str], fmt: str) -> str:
    bad = [v for v in values if isinstance(v, str)]
    return bad[0] if bad else format(statistics.median(values), fmt)


def tracking_table(seeds: list[int]) -> None:
    print("Cells: sine RMS error % of the amplitude at 0.5 / 1 / 2 Hz (last 5 s); press: max "
          "error % of the press over the hold / over its last 2.5 s, least F on the release "
          "while F_d > 0.01 N (after: over the 5 s at rest; N, the least over the seeds); "
          f"median over seeds {seeds}; the shipped timing (delay 1+1).\n")
    print("| change | example 1, sine | example 1, press | example 2, sine | example 2, press |")
    print("|---|---|---|---|---|")
    for label, stem, over in TRACK_ROWS:
        cells = []
        for ex in (1, 2):
            name = stem.format(ex=ex)
            o = _overrides(over, ex, {})
            rms = [_median_cell([tracking_rms(name, {**o, "sensor.seed": s}, hz)
                                 for s in seeds], ".3g") for hz in FREQS]
            cells.append(" / ".join(rms))
            runs = [press(name, {**o, "sensor.seed": s}) for s in seeds]
            bad = [r for r in runs if isinstance(r, str)]
            cells.append(bad[0] if bad else (
                f"{statistics.median(r[0] for r in runs):.3g} / "
                f"{statistics.median(r[1] for r in runs):.3g} / "
                f"F ≥ {min(r[2] for r in runs):.3g} (after: {min(r[3] for r in runs):.3g})"))
        print(f"| {label.format(ex='1/2')} | " + " | ".join(cells) + " |", flush=True)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, nargs="+", default=[1, 2, 3])
    ap.add_argument("--delays", nargs="+", default=["1+1", "1", "2+1", "1+1+1"])
    ap.add_argument("--tables", nargs="+", choices=("setpoint", "tracking"),
                    default=["setpoint", "tracking"])
    args = ap.parse_args()
    if "setpoint" in args.tables:
        setpoint_table(args.seeds, args.delays)
    if "tracking" in args.tables:
        if "setpoint" in args.tables:
            print()
        tracking_table(args.seeds)


if __name__ == "__main__":
    main()
