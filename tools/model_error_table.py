"""The real-sensor design against the model errors of issue 24 (docs/real_sensor.md, "Model
error"): every row is one stated error of the truth against what the controller believes,
headless, true force, the scenario's sensor and timing, median over noise seeds.

    .venv/bin/python tools/model_error_table.py [--scenario FILE] [--seeds 1 2 3]
        [--set KEY=VALUE ...] [--cases nominal he2 ...] [--pi]

Errors (the controller's model stays the scenario's: ``controller.H_e``, ``arm.*``):
- ``he<f>``: the true tool inertia ``environment.inertia`` is f × the model's;
- ``mass<f>``: the true link masses are f × the model's (``arm.masses`` × f and
  ``model.link_masses_scale`` 1/f, so the controller keeps the nominal masses);
- ``payload<kg>``: a payload at the tool the controller does not know (``model.payload_scale`` 0);
- ``friction``: Coulomb 1 N·m and viscous 0.5 N·m·s/rad per joint, unmodelled;
- ``lag<ms>``: a first-order torque lag per joint, unmodelled;
- ``all_<he>_<mass>_<payload>``: all of them at once (friction and a 2 ms lag included).
Cells: steady-state error % / true-force peak-to-peak % of F_d / 2 % settling s / ẋ_e
peak-to-peak mm/s / K̂_e error % (max over the last second) / τ: effort peak-to-peak N·m
(the larger joint), each the worse axis; "never" where a seed did not settle within the run.
"""

from __future__ import annotations

import argparse
import statistics
from pathlib import Path
from typing import Any

import yaml

from sliding_force.core.scenario import load_scenario
from sliding_force.core.simulation import simulate, summary

ROOT = Path(__file__).resolve().parents[1]
SCENARIO = ROOT / "config" / "scenarios" / "example1_real_sensor.yaml"

FRICTION = {"drive.coulomb": [1.0, 1.0], "drive.viscous": [0.5, 0.5]}
CORNERS = [f"all_{h}_{m}_{p}" for h in ("0.5", "2", "3") for m in ("0.8", "1.2")
           for p in ("0", "2")]
DEFAULT_CASES = (["nominal", "he0.5", "he0.75", "he1.5", "he1.75", "he2", "he3",
                  "mass0.8", "mass1.2", "payload1", "payload2", "mass0.8_payload2",
                  "mass1.2_payload2", "friction", "lag2", "lag5"] + CORNERS)


def _he(f: float, base: Any) -> dict[str, Any]:
    h = base.controller.H_e
    return {"environment.inertia": [[f * h[0], f * h[1]], [f * h[2], f * h[3]]]}


def _mass(f: float, base: Any) -> dict[str, Any]:
    m = base.arm.masses
    return {"arm.masses": [f * m[0], f * m[1]], "model.link_masses_scale": [1.0 / f, 1.0 / f]}


def _payload(kg: float) -> dict[str, Any]:
    return {"arm.payload": kg, "model.payload_scale": 0.0}


def case_overrides(case: str, base: Any) -> dict[str, Any]:
    """The scenario overrides of one named error (module docstring)."""
    out: dict[str, Any] = {}
    if case == "nominal":
        return out
    if case.startswith("all_"):
        he, mass, payload = (float(v) for v in case[4:].split("_"))
        return {**_he(he, base), **_mass(mass, base), **_payload(payload), **FRICTION,
                "drive.lag_ms": [2.0, 2.0]}
    for part in case.split("_"):
        if part.startswith("he"):
            out.update(_he(float(part[2:]), base))
        elif part.startswith("mass"):
            out.update(_mass(float(part[4:]), base))
        elif part.startswith("payload"):
            out.update(_payload(float(part[7:])))
        elif part == "friction":
            out.update(FRICTION)
        elif part.startswith("lag"):
            out["drive.lag_ms"] = [float(part[3:])] * 2
        else:
            raise SystemExit(f"unknown case part {part!r} in {case!r}")
    return out


def measure(path: Path, over: dict[str, Any]) -> dict[str, Any]:
    """One run's figures (module docstring), or {"diverged": t}."""
    s = summary(simulate(load_scenario(path, over)))
    if s["diverged"]:
        return {"diverged": s["diverged_at_s"]}
    ax = s["axes"]
    settle = [a["settling_time_s"] for a in ax]
    return {
        "sse": max(a["steady_state_error_pct"] for a in ax),
        "pp": max(100.0 * a["chattering_pp_N"] / abs(a["desired_N"]) for a in ax),
        "settle": None if None in settle else max(settle),
        "vpp": 1e3 * max(o["velocity_pp_mps"] for o in s["environment_oscillation"]),
        "kerr": s.get("stiffness_error_max_pct") if s["stiffness_true"] else None,
        "tpp": max(s["effort_pp_Nm"]),
    }


def cell(results: list[dict[str, Any]]) -> str:
    """The median over seeds as the table's text."""
    div = [r["diverged"] for r in results if "diverged" in r]
    if div:
        return f"diverges at {min(div):.2f} s ({len(div)}/{len(results)})"

    def med(k: str) -> float | None:
        v = [r[k] for r in results]
        return None if any(x is None for x in v) else statistics.median(v)

    settle = med("settle")
    kerr = med("kerr")
    return (f"{med('sse'):.4f} / {med('pp'):.3f} / "
            + ("never" if settle is None else f"{settle:.2f}")
            + f" / {med('vpp'):.3f}" + ("" if kerr is None else f" / {kerr:.3f}")
            + f" / τ {med('tpp'):.3g}")


def _value(text: str) -> Any:
    """A --set value: a number as Python reads it (1e-4 too), else YAML."""
    for kind in (int, float):
        try:
            return kind(text)
        except ValueError:
            pass
    return yaml.safe_load(text)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scenario", type=Path, default=SCENARIO)
    ap.add_argument("--seeds", type=int, nargs="+", default=[1, 2, 3])
    ap.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                    help="an override of the design (YAML value), e.g. observer.dob=true")
    ap.add_argument("--cases", nargs="+", default=DEFAULT_CASES)
    ap.add_argument("--pi", action="store_true", help="a PI column with the same errors")
    args = ap.parse_args()
    design = {k: _value(v) for k, v in (s.split("=", 1) for s in args.set)}
    base = load_scenario(args.scenario, design)
    laws = [("design", design)] + ([("pi", {"controller.type": "pi"})] if args.pi else [])
    print(f"{args.scenario.name}, overrides {design or 'none'}; median over seeds "
          f"{args.seeds}\n")
    print("| error | " + " | ".join(n for n, _ in laws) + " |")
    print("|---|" + "---|" * len(laws))
    for case in args.cases:
        over = case_overrides(case, base)
        cells = [cell([measure(args.scenario, {**law, **over, "sensor.seed": s})
                       for s in args.seeds]) for _, law in laws]
        print(f"| {case} | " + " | ".join(cells) + " |", flush=True)


if __name__ == "__main__":
    main()
