"""`sliding-force plot BAG [-o FILE] [--animate OUT.gif]`: the paper-style figure and the
metrics table from any bag of the suite (a headless `simulate --out` run or a recorded
`run`); with ``--animate`` also a GIF of the arm and the force (analysis/animate.py).

The figure goes beside the bag (``<bag>.png``), never into it: a bag folder is the
recorder's. Data that are incomplete (a truncated or repaired bag, a topic the metrics need
missing, samples ending early) are said loudly on stderr, marked in the table and the JSON
(``incomplete``), and no claim is reported met (exit 3).
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from sliding_force.analysis.animate import animate_run
from sliding_force.analysis.figures import paper_figure
from sliding_force.analysis.report import check_claims, format_table
from sliding_force.bag.suite import read_run
from sliding_force.cli import outputs
from sliding_force.cli.exits import BAD_INPUT, NOT_MET, OK, UsageError, verdict
from sliding_force.core.arm import Arm
from sliding_force.core.scene import drawn_surface
from sliding_force.core.simulation import COLUMNS, summary


def add_parser(sub: argparse._SubParsersAction) -> argparse.ArgumentParser:
    p = sub.add_parser("plot", help="paper-style figures and metrics from a bag")
    p.add_argument("bag", help="bag folder or .mcap file")
    p.add_argument("-o", "--output", help="image file, .png, .pdf or .svg (default "
                   "<bag>.png beside the bag)")
    p.add_argument("--force", action="store_true", help="replace an earlier figure of this "
                   "project at -o (never anything else)")
    p.add_argument("--json", action="store_true", help="print one JSON object instead")
    p.add_argument("--animate", metavar="OUT.gif", help="also write a GIF of the arm and the "
                   "force over time (20 frames per second of model time, at most 300)")
    return p


def default_output(bag: Path) -> Path:
    return bag.with_suffix(".png") if bag.is_file() else bag.parent / f"{bag.name}.png"


def main(args: argparse.Namespace) -> int:
    bag = Path(args.bag)
    out = Path(args.output) if args.output else default_output(bag)
    outputs.check_figure_name(out)
    outputs.check_targets([out], replace=getattr(args, "force", False) or not args.output,
                          flag="-o")
    gif = Path(args.animate) if getattr(args, "animate", None) else None
    if gif is not None:
        if gif.suffix.lower() != ".gif":
            raise UsageError(f"--animate {gif}: the animation is a GIF; name it *.gif")
        outputs.check_targets([gif], replace=args.force, flag="--animate")
    run = read_run(bag)  # BagError: one line, exit 2 (cli/main.py)
    if len(run.data) == 0:
        print(f"error: {bag}: the bag holds no samples", file=sys.stderr)
        return BAD_INPUT
    if gif is not None and run.scenario is None:
        print(f"error: {bag}: no /sliding_force/scenario message, so no arm to draw "
              "(--animate)", file=sys.stderr)
        return BAD_INPUT
    for problem in run.problems:
        print(f"WARNING: {bag}: incomplete data: {problem}", file=sys.stderr)
    series = {c: run.data[:, i] for i, c in enumerate(COLUMNS)}
    name = run.scenario.name if run.scenario else bag.name
    with outputs.atomic_file(out) as tmp:
        paper_figure(series, f"{name} (from {bag.name})", tmp,
                     run.scenario.reference.scale() if run.scenario else None)
    if gif is not None:
        with outputs.atomic_file(gif) as tmp:
            frames = animate_run(series, Arm(run.scenario.arm), tmp, f"{name} (from {bag.name})",
                                 surface=drawn_surface(run.scenario.environment))
        print(f"animation: {gif} ({frames} frames)", file=sys.stderr)
    if run.scenario is None:
        note = "the bag carries no /sliding_force/scenario message: metrics skipped"
        if args.json:
            print(json.dumps({"bag": str(bag), "metrics": None, "note": note,
                              "incomplete": run.problems or None, "figure": str(out)}))
        else:
            print(f"({note})\nfigure: {out}")
        return NOT_MET if run.problems else OK
    summ = summary(run.result())
    summ["incomplete"] = run.problems or None
    claims = run.scenario.claims
    if args.json:
        summ["claims"] = claims
        summ["claims_met"] = check_claims(summ, claims)
        summ["figure"] = str(out)
        print(json.dumps(summ))
    else:
        print(format_table(summ, claims))
        print(f"figure: {out}")
    return verdict(summ, claims)
