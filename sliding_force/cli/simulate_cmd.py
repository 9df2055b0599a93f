"""`sliding-force simulate SCENARIO`: the closed loop headless, metrics next to the claims."""

from __future__ import annotations

import argparse
import json
import shutil
import sys
from pathlib import Path

import numpy as np

from sliding_force.analysis.report import check_claims, format_table
from sliding_force.core.scenario import ScenarioError, load_scenario
from sliding_force.core.simulation import COLUMNS, SimResult, simulate, summary


def add_parser(sub: argparse._SubParsersAction) -> argparse.ArgumentParser:
    p = sub.add_parser("simulate", help="run a scenario headless and print its metrics")
    p.add_argument("scenario", help="scenario YAML file (see docs/scenarios.md)")
    p.add_argument("--duration", type=float, help="model time to run (s)")
    p.add_argument("--control-rate", type=float, help="controller sample rate (Hz)")
    p.add_argument("--control", choices=("sampled", "continuous"), default="sampled",
                   help="sampled law with zero-order hold (default) or the law inside the "
                   "integrator (docs/continuous.md)")
    p.add_argument("--json", action="store_true", help="print one JSON object instead")
    p.add_argument("--out", help="folder for the time series, figure and bag "
                   "(default out/simulate_<scenario>)")
    p.add_argument("--no-figure", action="store_true", help="skip the PNG")
    p.add_argument("--no-bag", action="store_true", help="skip the rosbag2 bag")
    return p


def write_outputs(result: SimResult, out: Path, figure: bool = True,
                  bag: bool = True) -> dict[str, str]:
    """Time series as CSV, the paper-style PNG and, if available, a rosbag2 bag."""
    out.mkdir(parents=True, exist_ok=True)
    written: dict[str, str] = {}
    csv = out / "timeseries.csv"
    np.savetxt(csv, result.data, delimiter=",", header=",".join(COLUMNS), comments="")
    written["timeseries"] = str(csv)
    if figure:
        from sliding_force.analysis.figures import paper_figure

        series = {c: result.col(c) for c in COLUMNS}
        title = f"{result.scenario.name} at {result.scenario.control_rate:g} Hz"
        written["figure"] = str(paper_figure(series, title, out / "figure.png"))
    if bag:
        from sliding_force.bag.suite import write_result_bag

        target = out / "bag"
        if target.exists():
            shutil.rmtree(target)
        written["bag"] = str(write_result_bag(result, target))
    return written


def run_scenario(args: argparse.Namespace) -> SimResult:
    scenario = load_scenario(args.scenario)
    if args.control == "continuous":
        from sliding_force.core.continuous import simulate_continuous

        if args.control_rate:
            from dataclasses import replace

            scenario = replace(scenario, control_rate=args.control_rate)
        return simulate_continuous(scenario, duration=args.duration)
    return simulate(scenario, duration=args.duration, control_rate=args.control_rate)


def main(args: argparse.Namespace) -> int:
    try:
        result = run_scenario(args)
    except ScenarioError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    summ = summary(result)
    claims = result.scenario.claims
    suffix = "_continuous" if args.control == "continuous" else ""
    out = Path(args.out) if args.out else Path("out") / f"simulate_{result.scenario.name}{suffix}"
    written = write_outputs(result, out, figure=not args.no_figure,
                            bag=not getattr(args, "no_bag", False))
    if args.json:
        summ["claims"] = claims
        summ["claims_met"] = check_claims(summ, claims)
        summ["outputs"] = written
        print(json.dumps(summ))
    else:
        print(format_table(summ, claims))
        solver = summ.get("solver")
        if solver:
            print(f"solver: {solver['method']}, {solver['steps']} steps, "
                  f"{solver['rejected_steps']} rejected, {solver['nfev']} RHS evaluations, "
                  f"{solver['status']}")
        for kind, path in written.items():
            print(f"{kind}: {path}")
    return 0
