"""The tables of docs/robustness.md from a sweep's results.csv, per controller, the median
over any further grid dimension (sensor seeds); "div" where a point diverged in any.

- stiffness × damping ("Realistic sensor"): steady-state error over the last second, % of
  F_d, worse axis;
- ``--contact`` stiffness × surface position ("Contact"): peak force after the first contact
  over |F_d| (%) / bounces / first contact to the 2 % band (s, "–": not within the run) /
  steady-state error (%); "miss" where no contact was made.

    .venv/bin/python tools/sweep_table.py out/sweep_real_sensor/results.csv [--label "0.05 N"]
    .venv/bin/python tools/sweep_table.py out/sweep_contact_20/results.csv --contact \
        [--compare sliding sliding_eq18]
"""

from __future__ import annotations

import argparse
import csv
import math
import statistics
from collections import defaultdict
from pathlib import Path


def load(path: Path) -> dict[tuple[str, float, float], str]:
    """(controller, stiffness, damping) → the cell's text."""
    vals: dict[tuple[str, float, float], list[float]] = defaultdict(list)
    with path.open() as f:
        for row in csv.DictReader(f):
            key = (row["controller"], float(row["environment.stiffness"]),
                   float(row["environment.damping"]))
            vals[key].append(math.inf if row["diverged"] == "True"
                             else max(float(row["sse_x_pct"]), float(row["sse_y_pct"])))
    out: dict[tuple[str, float, float], str] = {}
    for key, v in vals.items():
        if math.inf in v:
            out[key] = "div"
        else:
            m = statistics.median(v)
            out[key] = f"{m:.3g}" if m < 100 else f"{m:.0f}"
    return out


def ratios(cells: dict[tuple[str, float, float], str], a: str, b: str) -> list[str]:
    """Cells where controller a's error exceeds twice b's (both bounded)."""
    bad = []
    for (c, k, d), v in sorted(cells.items()):
        w = cells.get((b, k, d))
        if c != a or v == "div" or w is None or w == "div":
            continue
        if float(v) > 2.0 * float(w):
            bad.append(f"k_e={k:.3g}, C_e={d:g}: {v} vs {w} ({float(v) / float(w):.1f}x)")
    return bad


def _f(v: str) -> float:
    return math.nan if v in ("", "None") else float(v)


def contact_cells(path: Path) -> dict[tuple[str, float, float], str]:
    """(controller, stiffness, surface) → "overshoot / bounces / settling / sse"."""
    vals: dict[tuple[str, float, float], list[dict[str, str]]] = defaultdict(list)
    with path.open() as f:
        for row in csv.DictReader(f):
            key = (row["controller"], float(row["environment.stiffness"]),
                   float(row["environment.surface"]))
            vals[key].append(row)
    out: dict[tuple[str, float, float], str] = {}
    for key, rows in vals.items():
        if any(r["diverged"] == "True" for r in rows):
            out[key] = "div"
            continue
        if any(math.isnan(_f(r["first_contact_s"])) for r in rows):
            out[key] = "miss"
            continue
        med = {c: statistics.median(_f(r[c]) for r in rows) for c in
               ("contact_overshoot_pct", "contact_bounces", "contact_settling_s")}
        sse = statistics.median(max(_f(r["sse_x_pct"]), _f(r["sse_y_pct"])) for r in rows)
        settle = med["contact_settling_s"]
        out[key] = (f"{med['contact_overshoot_pct']:.3g} / {med['contact_bounces']:.0f} / "
                    + ("–" if math.isnan(settle) else f"{settle:.2f}")
                    + f" / {sse:.2g}")
    return out


def contact_table(path: Path, nominal: float) -> None:
    """The --contact table: rows the surface's error from ``nominal`` (m), columns k_e."""
    cells = contact_cells(path)
    ctrls = list(dict.fromkeys(c for c, _, _ in cells))
    ks = sorted({k for _, k, _ in cells})
    zs = sorted({z for _, _, z in cells})
    print("| law | error mm | " + " | ".join(f"k_e {k:.0e}" for k in ks) + " |")
    print("|---|---|" + "---|" * len(ks))
    for c in ctrls:
        for z in zs:
            print(f"| {c} | {1e3 * (z - nominal):+.1f} | "
                  + " | ".join(cells.get((c, k, z), "–") for k in ks) + " |")


def compare(path: Path, a: str, b: str) -> None:
    """--contact --compare A B: per point (same stiffness, surface, seed) B's overshoot less
    A's (percentage points) and both laws' impact effort rate (N·m/s), over the sweep."""
    pts: dict[tuple[str, ...], dict[str, dict[str, str]]] = defaultdict(dict)
    with path.open() as f:
        for row in csv.DictReader(f):
            key = (row["environment.stiffness"], row["environment.surface"], row["sensor.seed"])
            pts[key][row["controller"]] = row
    d, ra, rb = [], [], []
    for p in pts.values():
        if a in p and b in p and "" not in (p[a]["contact_overshoot_pct"],
                                           p[b]["contact_overshoot_pct"]):
            d.append(_f(p[b]["contact_overshoot_pct"]) - _f(p[a]["contact_overshoot_pct"]))
            ra.append(_f(p[a]["impact_effort_rate_max"]))
            rb.append(_f(p[b]["impact_effort_rate_max"]))
    print(f"{len(d)} points: {b} − {a} overshoot {min(d):+.2f} … {max(d):+.2f} points "
          f"(median {statistics.median(d):+.3f}); impact effort rate max N·m/s, median / max: "
          f"{a} {statistics.median(ra):.0f} / {max(ra):.0f}, "
          f"{b} {statistics.median(rb):.0f} / {max(rb):.0f}")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("results", type=Path)
    ap.add_argument("--label", default="")
    ap.add_argument("--contact", action="store_true",
                    help="stiffness × surface position: the contact's metrics")
    ap.add_argument("--compare", nargs=2, metavar=("A", "B"),
                    help="--contact: B's overshoot less A's and both impact effort rates")
    ap.add_argument("--nominal", type=float, default=0.015,
                    help="--contact: where the controller is told the surface is (m)")
    args = ap.parse_args()
    if args.contact:
        contact_table(args.results, args.nominal)
        if args.compare:
            print()
            compare(args.results, *args.compare)
        return
    cells = load(args.results)
    ctrls = list(dict.fromkeys(c for c, _, _ in cells))
    ks = sorted({k for _, k, _ in cells})
    ds = sorted({d for _, _, d in cells})
    by: dict[float, dict[str, str]] = defaultdict(dict)
    for d in ds:
        for c in ctrls:
            by[d][c] = " ".join(cells.get((c, k, d), "–") for k in ks)
    print(f"| {args.label} | C_e N·s/m | " + " | ".join(ctrls) + " |")
    print("|---|---|" + "---|" * len(ctrls))
    for d in ds:
        print(f"| | {d:g} | " + " | ".join(by[d][c] for c in ctrls) + " |")
    if "sliding" in ctrls and "pi" in ctrls:
        print("\nsliding > 2x pi:", "; ".join(ratios(cells, "sliding", "pi")) or "none")
    worst = [(float(v), c, k, d) for (c, k, d), v in cells.items() if c == "sliding" and v != "div"]
    if worst:
        v, _, k, d = max(worst)
        print(f"sliding worst: {v:.3g} % at k_e={k:.3g}, C_e={d:g}; diverged: "
              f"{sum(1 for (c, _, _), x in cells.items() if c == 'sliding' and x == 'div')}")


if __name__ == "__main__":
    main()
