"""`sliding-force demo`: example 1's design for a real sensor (example1_real_sensor.yaml: a
noisy, quantised, delayed sensor, the design the README recommends) through plant_sim and
sliding_force_controller in lockstep, recorded to bags/, plotted; prints the metrics and
where the bag and figure are."""

from __future__ import annotations

import argparse
import time
from pathlib import Path

from sliding_force.cli import plot_cmd, simulate_cmd
from sliding_force.cli.exits import NOT_MET, OK

ROOT = Path(__file__).resolve().parents[2]
EXAMPLE = ROOT / "config" / "scenarios" / "example1_real_sensor.yaml"


def add_parser(sub: argparse._SubParsersAction) -> argparse.ArgumentParser:
    p = sub.add_parser("demo", help="run example 1's real-sensor design through the "
                       "ROS nodes, record and plot it")
    p.add_argument("--scenario", default=str(EXAMPLE), help="scenario file (default "
                   "config/scenarios/example1_real_sensor.yaml)")
    p.add_argument("--headless", action="store_true",
                   help="no ROS: the same scenario with `simulate`")
    p.add_argument("--bag", help="bag folder (default bags/demo_<scenario>_<time>)")
    return p


def main(args: argparse.Namespace) -> int:
    if args.headless:
        return simulate_cmd.main(argparse.Namespace(
            scenario=args.scenario, duration=None, control_rate=None, control="sampled",
            json=False, out="out/demo_headless", force=True, no_figure=False, no_bag=False))
    from sliding_force.cli import run_cmd

    stamp = time.strftime("%Y%m%d_%H%M%S")
    bag = Path(args.bag) if args.bag else Path("bags") / f"demo_{Path(args.scenario).stem}_{stamp}"
    print(f"== {args.scenario} through plant_sim and sliding_force_controller (lockstep), "
          f"recorded to {bag}")
    parser = argparse.ArgumentParser()
    run_cmd.add_parser(parser.add_subparsers())
    rc = run_cmd.main(parser.parse_args(["run", "--scenario", args.scenario, "--mode",
                                         "lockstep", "--record", str(bag)]))
    if rc not in (OK, NOT_MET):  # no bag worth plotting
        return rc
    print(f"\n== plot of the recorded bag\nbag: {bag}")
    return max(rc, plot_cmd.main(argparse.Namespace(bag=str(bag), output=None, force=False,
                                                    json=False)))
