"""The tables of docs/contact.md: the contact goals of issue 25 measured headless (true
force, medians over sensor seeds), what each change of the task buys, the physical bounds
of the impact beside them, and the lockstep check of the release.

    .venv/bin/python tools/contact_table.py                 # goals, changes, bounds
    .venv/bin/python tools/contact_table.py --lockstep      # + the release through the nodes

Cells of the goal and change tables are medians over ``--seeds`` (sensor.seed).
"""

from __future__ import annotations

import argparse
import math
import os
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path
from typing import Any

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from sliding_force.analysis.impact import (  # noqa: E402
    bounce_ratio,
    critical_damping,
    momentum_peak,
    reaction_force,
    tool_contact,
)
from sliding_force.analysis.report import claim_values  # noqa: E402
from sliding_force.core.scenario import load_scenario  # noqa: E402
from sliding_force.core.simulation import COLUMNS, simulate, summary  # noqa: E402

SCEN = ROOT / "config" / "scenarios"
APPROACH = SCEN / "approach_real_sensor.yaml"
RELEASE = SCEN / "press_release_real_sensor.yaml"
# 50 mm/s on 10⁵ N/m: 15 mm to the surface (where it is told), so that the approach cruises
# at 50 mm/s before it slows to the contact speed 4.5 mm before the told surface
STIFF = {"environment.stiffness": [[1.0e5, 0.0], [0.0, 1.0e5]], "approach.speed": 0.05,
         "environment.surface": [0.015, 0.015], "approach.surface": [0.015, 0.015],
         "simulation.duration": 12.0}
# the first design (commit 0f97a84): every later switch off
FIRST = {"approach.start_moving": False, "approach.handover_rate": False,
         "approach.seed_stiffness": False, "approach.refine_time": 0.0,
         "approach.release_level": 0.0, "approach.hold_estimate": 0.0,
         "approach.estimate_after": 0.0, "approach.contact_speed": 0.0,
         "approach.accel_time": 0.1, "approach.touch_on_arm": False,
         "controller.absorption": "squared"}
CHANGES: list[tuple[str, dict[str, Any]]] = [
    ("**the approach design** (approach_real_sensor.yaml)", {}),
    ("the first design (0f97a84's task, eq. 18 on)", FIRST),
    ("− start moving (observer and filters start at rest)", {"approach.start_moving": False}),
    ("− hand-over from the contact's rate (from rest)", {"approach.handover_rate": False}),
    ("− touch line against the arm (against the tool)", {"approach.touch_on_arm": False}),
    ("− K̂_e seeded from the touch (K̂_e(0) = 10⁴ N/m)", {"approach.seed_stiffness": False}),
    ("− refined surface (the touch's kept)", {"approach.refine_time": 0.0}),
    ("− adaptation held through the impact", {"approach.estimate_after": 0.0}),
    ("− contact speed (20 mm/s to the surface)", {"approach.contact_speed": 0.0}),
    ("− long speed ramps (accel_time 0.1 s)", {"approach.accel_time": 0.1}),
    ("+ eq. 18 (absorption: squared, ε = 10⁻⁴)", {"controller.absorption": "squared"}),
    ("+ eq. 18 as printed (absorption: paper, ‖w‖)", {"controller.absorption": "paper"}),
]
RELEASE_CHANGES: list[tuple[str, dict[str, Any]]] = [
    ("**the approach design** (press_release_real_sensor.yaml)", {}),
    ("the first design (0f97a84's task, eq. 18 on)", FIRST),
    ("− law in charge to release_level (retract at once)", {"approach.release_level": 0.0}),
    ("− adaptation held in the release", {"approach.hold_estimate": 0.0}),
]


def run(path: Path, over: dict[str, Any], seed: int) -> tuple[dict[str, Any], np.ndarray]:
    """The summary and rows of one headless run."""
    res = simulate(load_scenario(path, {**over, "sensor.seed": seed}))
    return summary(res), res.data


def khat_drift(rows: np.ndarray) -> float:
    """How far K̂_e's diagonal moved (% of its value) from the release's start (the task's
    F_d along n below half its largest) to the end: the estimator's drift in the release."""
    fd = (rows[:, COLUMNS.index("Fd_x")] + rows[:, COLUMNS.index("Fd_y")]) / math.sqrt(2)
    peak = np.fmax.accumulate(fd)
    start = int(np.flatnonzero((fd < 0.5 * peak) & (peak > 0))[0])
    out = 0.0
    for c in ("Khat_11", "Khat_22"):
        k = rows[start:, COLUMNS.index(c)]
        out = max(out, 100.0 * float(np.max(np.abs(k - k[0]))) / abs(float(k[0])))
    return out


def metrics(s: dict[str, Any], rows: np.ndarray) -> dict[str, float | None]:
    """The values the tables show: the claims' (core report) and the release's drift."""
    v = claim_values(s)
    c = s.get("contact") or {}
    v["first_contact_s"] = c.get("first_contact_s")
    v["diverged"] = float(bool(s["diverged"]))
    try:
        v["khat_drift_pct"] = khat_drift(rows)
    except IndexError:  # no release in the run
        v["khat_drift_pct"] = None
    return v


def medians(path: Path, over: dict[str, Any], seeds: list[int]) -> dict[str, Any]:
    """Per metric the median over the seeds (None if any seed has none), and the spread."""
    runs = [metrics(*run(path, over, s)) for s in seeds]
    out: dict[str, Any] = {}
    for k in runs[0]:
        vals = [r[k] for r in runs]
        out[k] = None if any(x is None for x in vals) else statistics.median(vals)
        out[k + "_range"] = (None if out[k] is None else (min(vals), max(vals)))
    return out


def fmt(v: float | None, digits: int = 3) -> str:
    if v is None:
        return "–"
    return f"{v:.{digits}g}" if abs(v) < 1e4 else f"{v:.3g}"


def goals(seeds: list[int]) -> None:
    a = medians(APPROACH, {}, seeds)
    st = medians(APPROACH, STIFF, seeds)
    st1 = medians(APPROACH, {**STIFF, "approach.contact_speed": 0.0}, seeds)
    r = medians(RELEASE, {}, seeds)
    print(f"Medians over sensor seeds {seeds} (min–max in brackets); headless, true force.\n")
    print("| goal | measured | met |\n|---|---|---|")

    def row(goal: str, m: dict[str, Any], key: str, limit: float, at_most: bool = False,
            unit: str = "") -> None:
        v, rng = m[key], m[key + "_range"]
        ok = v is not None and (v <= limit if at_most else v < limit)
        span = "" if rng is None else f" [{fmt(rng[0])}–{fmt(rng[1])}]"
        print(f"| {goal} | {fmt(v)}{unit}{span} | {'yes' if ok else '**no**'} |")

    row("approach: overshoot after first contact ≤ 20 %", a, "contact_overshoot_pct", 20.0,
        True, " %")
    row("approach: bounces 0", a, "contact_bounces", 0.0, True)
    row("approach: first contact → 2 % band ≤ 1.5 s", a, "contact_settling_s", 1.5, True, " s")
    row("then: steady-state error < 0.03 %", a, "steady_state_error_pct", 0.03, unit=" %")
    row("then: force p-p < 0.4 % of F_d", a, "chattering_pct", 0.4, unit=" %")
    row("then: ẋ_e p-p < 0.2 mm/s", {k: (None if v is None else (
        1e3 * v if not isinstance(v, tuple) else tuple(1e3 * x for x in v)))
        for k, v in a.items() if k.startswith("environment_velocity_pp")},
        "environment_velocity_pp", 0.2, unit=" mm/s")
    row("then: K̂_e error < 1 % (max over the last second)", a, "stiffness_error_pct", 1.0,
        unit=" %")
    row("50 mm/s, 10⁵ N/m: overshoot ≤ 50 %", st, "contact_overshoot_pct", 50.0, True, " %")
    row("50 mm/s, 10⁵ N/m: bounces 0", st, "contact_bounces", 0.0, True)
    row("50 mm/s, 10⁵ N/m: effort max < safety.max_effort (50 N·m)", st,
        "impact_effort_max_Nm", 50.0, unit=" N·m")
    row("… one speed, 50 mm/s into the surface: overshoot ≤ 50 %", st1,
        "contact_overshoot_pct", 50.0, True, " %")
    row("… one speed: bounces 0", st1, "contact_bounces", 0.0, True)
    row("release: undershoot ≥ −2 % of F_d", r, "release_undershoot_pct", 2.0, unit=" %")
    row("release: the tool left the surface (touching at the end 0)", r, "contact_at_end",
        0.0, True)
    row("release: K̂_e drift from the release's start (%)", r, "khat_drift_pct", 1.0,
        unit=" %")


def changes(seeds: list[int]) -> None:
    print(f"\nCells: overshoot % / bounces / first contact → 2 % band s / steady-state "
          f"error % / force p-p % / K̂_e error % / impact effort max N·m / impact effort "
          f"rate max N·m/s; median over seeds {seeds}; '–' none (not settled, no contact).\n")
    print("| change | approach_real_sensor.yaml | the same at 50 mm/s on 10⁵ N/m | … with one "
          "speed, 50 mm/s into the surface |")
    print("|---|---|---|---|")
    keys = ("contact_overshoot_pct", "contact_bounces", "contact_settling_s",
            "steady_state_error_pct", "chattering_pct", "stiffness_error_pct",
            "impact_effort_max_Nm", "impact_effort_rate_max")
    for name, over in CHANGES:
        cells = []
        for extra in ({}, STIFF, {**STIFF, "approach.contact_speed": 0.0}):
            m = medians(APPROACH, {**over, **extra}, seeds)
            cells.append("diverges" if m["diverged"] else " / ".join(fmt(m[k]) for k in keys))
        print(f"| {name} | " + " | ".join(cells) + " |")
    print("\nRelease (press_release_real_sensor.yaml): undershoot % of F_d / touching at the "
          "end / K̂_e drift in the release %\n")
    print("| change | release |\n|---|---|")
    for name, over in RELEASE_CHANGES:
        m = medians(RELEASE, over, seeds)
        print(f"| {name} | " + " / ".join(fmt(m[k]) for k in (
            "release_undershoot_pct", "contact_at_end", "khat_drift_pct")) + " |")


def hold(seeds: list[int]) -> None:
    """approach.estimate_after against the design's impacts and one-speed stiff ones."""
    cases = (("approach_real_sensor.yaml", {}), ("50 mm/s on 10⁵ N/m", STIFF),
             ("one speed 20 mm/s on 10⁵", {**STIFF, "approach.speed": 0.02,
                                           "approach.contact_speed": 0.0}),
             ("one speed 50 mm/s on 10⁵", {**STIFF, "approach.contact_speed": 0.0}))
    print(f"\napproach.estimate_after: overshoot % / bounces / first contact → 2 % band s; "
          f"median over seeds {seeds}\n")
    print("| estimate_after s | " + " | ".join(c for c, _ in cases) + " |")
    print("|---|" + "---|" * len(cases))
    for after in (0.0, 0.05, 0.1, 0.2, 0.3):
        cells = []
        for _, over in cases:
            m = medians(APPROACH, {**over, "approach.estimate_after": after}, seeds)
            cells.append("diverges" if m["diverged"] else " / ".join(fmt(m[k]) for k in (
                "contact_overshoot_pct", "contact_bounces", "contact_settling_s")))
        print(f"| {after:g} | " + " | ".join(cells) + " |")


def absorption(seeds: list[int]) -> None:
    """Eq. 18 in example1_real_sensor.yaml (bilateral, from rest): what it does without an
    impact, beside the approach's table rows."""
    print(f"\nEq. 18 on example1_real_sensor.yaml (bilateral, 10 s): 2 % settling s / "
          f"steady-state error % / effort rate max over the run N·m/s (larger joint); "
          f"median over seeds "
          f"{seeds}\n")
    print("| absorption | example1_real_sensor.yaml |\n|---|---|")
    for mode in ("squared", "paper", "off"):
        out = []
        for seed in seeds:
            s, rows = run(SCEN / "example1_real_sensor.yaml", {"controller.absorption": mode},
                          seed)
            v = claim_values(s)
            tau = rows[:, [COLUMNS.index("tau_1"), COLUMNS.index("tau_2")]]
            rate = float(np.abs(np.diff(tau, axis=0)).max()) / (rows[1, 0] - rows[0, 0])
            out.append((v["settling_time_s"], v["steady_state_error_pct"], rate))
        med = [statistics.median(x[i] for x in out) for i in range(3)]
        print(f"| {mode} | {fmt(med[0])} / {fmt(med[1])} / {fmt(med[2])} |")


def bounds() -> None:
    sc = load_scenario(APPROACH)
    ks, me = sc.sensor.k_so[0], 1.0  # N/m, kg (environment.inertia)
    print(f"\nImpact bounds (sliding_force/analysis/impact.py; k_s = {ks:g} N/m, m_e = {me:g} "
          f"kg, H_r = diag(10, 20) kg at the contact pose; v per axis = speed/√2):\n")
    print(f"- an undamped surface throws the tool off without preload iff k_e/k_s > "
          f"{bounce_ratio():.4f}, at any speed\n")
    print("| k_e N/m | speed mm/s | tool leaves | after ms | flies off µm | c_e that holds "
          "it N·s/m | peak force if the arm is stopped by the springs alone, x / y N |")
    print("|---|---|---|---|---|---|---|")
    for ke in (1.0e3, 1.0e4, 1.0e5):
        for speed in (0.005, 0.02, 0.05):
            v = speed / math.sqrt(2.0)
            r = tool_contact(ks, ke, me, v)
            cc = critical_damping(ks, ke, me, v) if r["left"] else 0.0
            fr = reaction_force(v, ks, ke, sc.approach.threshold / math.sqrt(2.0),
                                sc.approach.debounce + 2, sc.period)
            px, py = momentum_peak(v, 10.0, ks, ke, fr), momentum_peak(v, 20.0, ks, ke, fr)
            print(f"| {ke:.0e} | {1e3 * speed:g} | {'yes' if r['left'] else 'no'} | "
                  f"{fmt(None if r['t_leave'] is None else 1e3 * r['t_leave'])} | "
                  f"{fmt(1e6 * r['gap_max'])} | {fmt(cc)} | {px:.3g} / {py:.3g} |")


def lockstep() -> None:
    """press_release_real_sensor.yaml through the two nodes in lockstep, recorded; the bag's
    rows against simulate's, and the release's metrics from the bag."""
    from sliding_force.bag.suite import load_run
    from sliding_force.core.simulation import SimResult
    from sliding_force.core.summary import SummaryStream

    env = {**os.environ, "ROS_AUTOMATIC_DISCOVERY_RANGE": "LOCALHOST",
           "AMENT_PREFIX_PATH": str(Path(sys.prefix)), "RMW_IMPLEMENTATION": "rmw_fastrtps_cpp"}
    with tempfile.TemporaryDirectory() as tmp:
        bag = Path(tmp) / "bag"
        subprocess.run([str(Path(sys.prefix) / "bin" / "sliding-force"), "run", "--scenario",
                        str(RELEASE), "--mode", "lockstep", "--record", str(bag)], env=env,
                       check=False, capture_output=True)
        rows, _ = load_run(bag)
    sc = load_scenario(RELEASE)
    ref = simulate(sc).data
    plant = [c for c in COLUMNS if c.split("_")[0] in ("F", "Fm", "q", "dq", "xe", "dxe",
                                                        "contact", "Fd")]
    ctrl = [c for c in COLUMNS if c.split("_")[0] in ("tau", "task", "Khat", "Dk", "s", "e")]
    d = sc.sensor.delay_periods  # the controller's rows carry the sample they answer

    def equal(cols: list[str], shift: int) -> tuple[bool, int]:
        """Bit for bit where the bag has the value (and how many values it lacks)."""
        ok, missing = True, 0
        for col in cols:
            a = rows[:len(rows) - shift, COLUMNS.index(col)]
            b = ref[shift:, COLUMNS.index(col)]
            have = np.isfinite(a)
            missing += int((~have).sum())
            ok = ok and np.array_equal(a[have], b[have])
        return ok, missing

    same, miss = equal(plant, 0)
    same_c, miss_c = equal(ctrl, d)
    c = SummaryStream(sc).add(rows).summary(SimResult(sc, rows)).get("contact") or {}
    print(f"\nLockstep (sliding-force run --mode lockstep --record): plant columns equal "
          f"simulate's bit for bit: {same} ({miss} values not in the bag); controller "
          f"columns, {d} period(s) earlier (the sample they answer): {same_c} ({miss_c} not "
          f"in the bag); from the bag: release undershoot "
          f"{fmt(c.get('release_undershoot_pct'))} % of F_d, touching at the end "
          f"{c.get('touching_at_end')}, bounces {c.get('bounces')}")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, nargs="+", default=[1, 2, 3])
    ap.add_argument("--lockstep", action="store_true", help="also the release through the "
                    "nodes in lockstep (ROS 2, ~30 s)")
    ap.add_argument("--only", choices=("goals", "changes", "bounds", "none"),
                    help="one table (none: only --lockstep)")
    args = ap.parse_args()
    if args.only in (None, "goals"):
        goals(args.seeds)
    if args.only in (None, "changes"):
        changes(args.seeds)
    if args.only in (None, "changes"):
        hold(args.seeds)
        absorption(args.seeds)
    if args.only in (None, "bounds"):
        bounds()
    if args.lockstep:
        lockstep()


if __name__ == "__main__":
    main()
