"""The tables of docs/robustness.md from a sweep's results.csv, per controller, the median
over any further grid dimension (sensor seeds); "div" where a point diverged in any.

- ``--x`` × ``--y`` (by default stiffness × damping, "Realistic sensor"): steady-state error
  over the last second, % of F_d, worse axis;
- ``--contact`` stiffness × surface position ("Contact"): peak force after the first contact
  over |F_d| (%) / bounces / first contact to the 2 % band (s, "–": not within the run) /
  steady-state error (%); "miss" where no contact was made.

    .venv/bin/python tools/sweep_table.py out/sweep_real_sensor/results.csv [--label "0.05 N"]
    .venv/bin/python tools/sweep_table.py out/sweep_model_drive/results.csv \
        --x drive.coulomb --y drive.lag_ms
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

X, Y = "environment.stiffness", "environment.damping"


def load(path: Path, x: str = X, y: str = Y) -> dict[tuple[str, float, float], str]:
    """(controller, x value, y value) → the cell's text."""
    vals: dict[tuple[str, float, float], list[float]] = defaultdict(list)
    with path.open() as f:
        for row in csv.DictReader(f):
            key = (row["controller"], _scalar(row[x]), _scalar(row[y]))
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


def _scalar(text: str) -> float:
    """A swept value as one number (a vec2 or mat2 swept as a scalar is written as such)."""
    return float(text.strip("[]").split(",")[0])


def ratios(cells: dict[tuple[str, float, float], str], a: str, b: str,
           names: tuple[str, str] = ("k_e", "C_e")) -> list[str]:
    """Cells where controller a's error exceeds twice b's (both bounded)."""
    bad = []
    for (c, k, d), v in sorted(cells.items()):
        w = cells.get((b, k, d))
        if c != a or v == "div" or w is None or w == "div":
            continue
        if float(v) > 2.0 * float(w):
            bad.append(f"{names[0]}={k:.3g}, {names[1]}={d:g}: {v} vs {w} "
                       f"({float(v) / float(w):.1f}x)")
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
    ap.add_argument("--x", default=X, help="the swept name of the columns")
    ap.add_argument("--y", default=Y, help="the swept name of the rows")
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
    default = (args.x, args.y) == (X, Y)
    names = ("k_e", "C_e") if default else (args.x, args.y)
    cells = load(args.results, args.x, args.y)
    ctrls = list(dict.fromkeys(c for c, _, _ in cells))
    ks = sorted({k for _, k, _ in cells})
    ds = sorted({d for _, _, d in cells})
    by: dict[float, dict[str, str]] = defaultdict(dict)
    for d in ds:
        for c in ctrls:
            by[d][c] = " ".join(cells.get((c, k, d), "–") for k in ks)
    head = "C_e N·s/m" if default else args.y
    print(f"| {args.label} | {head} | " + " | ".join(ctrls) + " |")
    print("|---|---|" + "---|" * len(ctrls))
    for d in ds:
        print(f"| | {d:g} | " + " | ".join(by[d][c] for c in ctrls) + " |")
    for ctrl in (c for c in ctrls if c.startswith("sliding")):
        if "pi" in ctrls:
            print(f"\n{ctrl} > 2x pi:", "; ".join(ratios(cells, ctrl, "pi", names)) or "none")
        worst = [(float(v), k, d) for (c, k, d), v in cells.items() if c == ctrl and v != "div"]
        if worst:
            v, k, d = max(worst)
            print(f"{ctrl} worst: {v:.3g} % at {names[0]}={k:.3g}, {names[1]}={d:g}; diverged: "
                  f"{sum(1 for (c, _, _), x in cells.items() if c == ctrl and x == 'div')}")


if __name__ == "__main__":
    main()
