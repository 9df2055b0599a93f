"""`sliding-force simulate SCENARIO`: the closed loop headless, metrics next to the claims.

Outputs go into ``--out`` (default ``out/simulate_<scenario>``): ``timeseries.csv``,
``figure.png`` and ``bag/``. An existing one is replaced only if it is this project's own
output and ``--force`` is given (or the folder is the default one); see cli/outputs.py.
Exit codes: cli/exits.py.
"""

from __future__ import annotations

import argparse
import json
from dataclasses import replace
from pathlib import Path

import numpy as np

from sliding_force.analysis.report import check_claims, format_table
from sliding_force.cli import outputs
from sliding_force.cli.exits import verdict
from sliding_force.cli.flags import scenario_flag
from sliding_force.core.scenario import Scenario, load_scenario
from sliding_force.core.simulation import COLUMNS, SimResult, simulate, summary


def add_parser(sub: argparse._SubParsersAction) -> argparse.ArgumentParser:
    p = sub.add_parser("simulate", help="run a scenario headless and print its metrics")
    p.add_argument("scenario", help="scenario YAML file (see docs/scenarios.md)")
    p.add_argument("--duration", type=scenario_flag("simulation.duration"),
                   help="model time to run (s, > 0)")
    p.add_argument("--control-rate", type=scenario_flag("simulation.control_rate"),
                   help="controller sample rate (Hz, 1..1e6)")
    p.add_argument("--control", choices=("sampled", "continuous"), default="sampled",
                   help="sampled law with zero-order hold (default) or the law inside the "
                   "integrator (docs/continuous.md)")
    p.add_argument("--json", action="store_true", help="print one JSON object instead")
    p.add_argument("--out", help="folder for the time series, figure and bag "
                   "(default out/simulate_<scenario>)")
    p.add_argument("--force", action="store_true", help="replace this project's earlier "
                   "outputs in --out (never anything else)")
    p.add_argument("--no-figure", action="store_true", help="skip the PNG")
    p.add_argument("--no-bag", action="store_true", help="skip the rosbag2 bag")
    return p


def output_targets(out: Path, figure: bool = True, bag: bool = True) -> dict[str, Path]:
    targets = {"timeseries": out / "timeseries.csv"}
    if figure:
        targets["figure"] = out / "figure.png"
    if bag:
        targets["bag"] = out / "bag"
    return targets


def write_outputs(result: SimResult, out: Path, figure: bool = True,
                  bag: bool = True) -> dict[str, str]:
    """Time series as CSV, the paper-style PNG and a rosbag2 bag, each written under a
    temporary name and renamed into place (check them first with outputs.check_targets)."""
    targets = output_targets(out, figure, bag)
    with outputs.atomic_file(targets["timeseries"]) as tmp:
        np.savetxt(tmp, result.data, delimiter=",", header=",".join(COLUMNS), comments="")
    written = {"timeseries": str(targets["timeseries"])}
    if figure:
        from sliding_force.analysis.figures import paper_figure

        series = {c: result.col(c) for c in COLUMNS}
        title = f"{result.scenario.name} at {result.scenario.control_rate:g} Hz"
        with outputs.atomic_file(targets["figure"]) as tmp:
            paper_figure(series, title, tmp, result.scenario.reference.scale())
        written["figure"] = str(targets["figure"])
    if bag:
        from sliding_force.bag.headless import write_result_bag

        with outputs.atomic_dir(targets["bag"]) as tmp:
            write_result_bag(result, tmp)
        written["bag"] = str(targets["bag"])
    return written


def run_scenario(scenario: Scenario, args: argparse.Namespace) -> SimResult:
    if args.control == "continuous":
        from sliding_force.core.continuous import simulate_continuous

        if args.control_rate:
            scenario = replace(scenario, control_rate=args.control_rate)
        return simulate_continuous(scenario, duration=args.duration)
    return simulate(scenario, duration=args.duration, control_rate=args.control_rate)


def main(args: argparse.Namespace) -> int:
    scenario = load_scenario(args.scenario)  # ScenarioError: one line, exit 2 (cli/main.py)
    suffix = "_continuous" if args.control == "continuous" else ""
    out = Path(args.out) if args.out else Path("out") / f"simulate_{scenario.name}{suffix}"
    figure, bag = not args.no_figure, not getattr(args, "no_bag", False)
    outputs.check_targets(output_targets(out, figure, bag).values(),
                          replace=getattr(args, "force", False) or not args.out)
    result = run_scenario(scenario, args)
    summ = summary(result)
    claims = result.scenario.claims
    written = write_outputs(result, out, figure=figure, bag=bag)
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
    return verdict(summ, claims)
