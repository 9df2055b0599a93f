"""The stiffness × damping tables of docs/robustness.md ("Realistic sensor") from a sweep's
results.csv: steady-state error over the last second, % of F_d, worse axis, per controller;
the median over any further grid dimension (sensor seeds); "div" where a point diverged.

    .venv/bin/python tools/sweep_table.py out/sweep_real_sensor/results.csv [--label "0.05 N"]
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


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("results", type=Path)
    ap.add_argument("--label", default="")
    args = ap.parse_args()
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
