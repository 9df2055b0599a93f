"""`sliding-force plot BAG [-o FILE]`: the paper-style figure and the metrics table from any
bag of the suite (a headless `simulate --out` run or a recorded `run`)."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from sliding_force.analysis.figures import paper_figure
from sliding_force.analysis.report import format_table
from sliding_force.bag import BagError
from sliding_force.bag.suite import load_run
from sliding_force.core.simulation import COLUMNS, SimResult, summary


def add_parser(sub: argparse._SubParsersAction) -> argparse.ArgumentParser:
    p = sub.add_parser("plot", help="paper-style figures and metrics from a bag")
    p.add_argument("bag", help="bag folder or .mcap file")
    p.add_argument("-o", "--output", help="image file (default <bag>/figure.png; .pdf/.svg "
                   "work too)")
    return p


def main(args: argparse.Namespace) -> int:
    try:
        data, scenario = load_run(args.bag)
    except BagError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    if len(data) == 0:
        print(f"error: {args.bag}: the bag holds no samples", file=sys.stderr)
        return 2
    series = {c: data[:, i] for i, c in enumerate(COLUMNS)}
    name = scenario.name if scenario else Path(args.bag).name
    out = Path(args.output) if args.output else Path(args.bag) / "figure.png"
    if out.suffix == "" and Path(args.bag).is_file():
        out = Path(args.bag).with_suffix(".png")
    path = paper_figure(series, f"{name} (from {Path(args.bag).name})", out)
    if scenario is not None:
        print(format_table(summary(SimResult(scenario, data)), scenario.claims))
    else:
        print("(the bag carries no /sliding_force/scenario message: metrics skipped)")
    print(f"figure: {path}")
    return 0
