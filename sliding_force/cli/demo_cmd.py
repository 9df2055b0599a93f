"""`sliding-force demo`: example 1 headless, then through the two ROS nodes if available."""

from __future__ import annotations

import argparse
import importlib.util
from pathlib import Path

from sliding_force.cli import simulate_cmd

EXAMPLE = Path(__file__).resolve().parents[2] / "config" / "scenarios" / "example1.yaml"


def add_parser(sub: argparse._SubParsersAction) -> argparse.ArgumentParser:
    p = sub.add_parser("demo", help="run example 1 and print the metrics and the figure path")
    p.add_argument("--scenario", default=str(EXAMPLE), help="scenario file (default example 1)")
    p.add_argument("--headless-only", action="store_true", help="skip the ROS nodes")
    return p


def main(args: argparse.Namespace) -> int:
    print(f"== headless simulation of {args.scenario}")
    sim_args = argparse.Namespace(scenario=args.scenario, duration=None, control_rate=None,
                                  control="sampled", json=False, out="out/demo_headless",
                                  no_figure=False, no_bag=False)
    rc = simulate_cmd.main(sim_args)
    if rc or args.headless_only or importlib.util.find_spec("sliding_force.cli.run_cmd") is None:
        return rc
    from sliding_force.cli import run_cmd

    print("\n== the same scenario through plant_sim and sliding_force_controller (lockstep)")
    parser = argparse.ArgumentParser()
    sub = parser.add_subparsers()
    run_cmd.add_parser(sub)
    run_args = parser.parse_args(["run", "--scenario", args.scenario, "--mode", "lockstep"])
    return run_cmd.main(run_args)
