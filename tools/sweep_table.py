"""The tables of docs/robustness.md from a sweep's results.csv: steady-state error over the
last second, % of F_d, worse axis, per controller; the median over any further grid
dimension (sensor seeds); "div" where a point diverged. Columns are the values of ``--x``,
rows those of ``--y`` (by default stiffness × damping, "Realistic sensor").

    .venv/bin/python tools/sweep_table.py out/sweep_real_sensor/results.csv [--label "0.05 N"]
    .venv/bin/python tools/sweep_table.py out/sweep_model_drive/results.csv \
        --x drive.coulomb --y drive.lag_ms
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


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("results", type=Path)
    ap.add_argument("--label", default="")
    ap.add_argument("--x", default=X, help="the swept name of the columns")
    ap.add_argument("--y", default=Y, help="the swept name of the rows")
    args = ap.parse_args()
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
