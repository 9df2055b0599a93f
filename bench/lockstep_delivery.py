"""Recorded lockstep runs side by side on a loaded box: does every published message arrive?
(issue 11; docs/reliability.md, "Lockstep delivery").

    ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST ROS_DOMAIN_ID=150 .venv/bin/python \\
        bench/lockstep_delivery.py [--scenario config/scenarios/example1.yaml] \\
        [--runs 60] [--parallel 3] [--duration 0.6] [--busy-core]

Each run is ``sliding-force run --mode lockstep --record BAG --json`` as a whole process,
``--parallel`` at a time, each on its own ROS domain (ROS_DOMAIN_ID, then the next ones);
``--busy-core`` keeps one core busy with a spin loop for the whole batch. Prints one line per
run: its exit code and ``undelivered`` (topic: [arrived, published], the nodes' own counts);
the last line is ``undelivered_runs=<n>/<runs>``. Lockstep is reliable end to end, so on an
idle box every count matches; what a starved box does to it depends on the load, so no test
asserts a rate.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
SPIN = "while True: pass"


def one_run(i: int, scenario: str, duration: float, tmp: Path, domain: int) -> dict:
    env = dict(os.environ, ROS_DOMAIN_ID=str(domain))
    cmd = [sys.executable, "-m", "sliding_force.cli.main", "run", "--scenario", scenario,
           "--mode", "lockstep", "--duration", str(duration), "--record", str(tmp / f"bag{i}"),
           "--json"]
    r = subprocess.run(cmd, capture_output=True, text=True, cwd=ROOT, env=env, timeout=300)
    try:
        ros = json.loads(r.stdout)["ros"]
    except (json.JSONDecodeError, KeyError):
        return {"exit": r.returncode, "error": (r.stderr.strip().splitlines() or ["?"])[-1]}
    return {"exit": r.returncode, "undelivered": ros["undelivered"]}


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scenario", default="config/scenarios/example1.yaml")
    ap.add_argument("--runs", type=int, default=60)
    ap.add_argument("--parallel", type=int, default=3)
    ap.add_argument("--duration", type=float, default=0.6, help="model seconds a run")
    ap.add_argument("--busy-core", action="store_true", help="keep one core busy meanwhile")
    args = ap.parse_args()
    base = int(os.environ.get("ROS_DOMAIN_ID", "150"))
    spin = subprocess.Popen([sys.executable, "-c", SPIN]) if args.busy_core else None
    short = 0
    try:
        with tempfile.TemporaryDirectory(prefix="lockstep_delivery_") as tmp, \
                ThreadPoolExecutor(args.parallel) as pool:
            runs = pool.map(lambda i: one_run(i, args.scenario, args.duration, Path(tmp),
                                              base + i % args.parallel), range(args.runs))
            for i, res in enumerate(runs):
                short += bool(res.get("undelivered") or "error" in res)
                print(f"run {i}: exit {res['exit']} "
                      f"{res.get('error') or res['undelivered'] or 'every message arrived'}",
                      flush=True)
    finally:
        if spin is not None:
            spin.kill()
    print(f"scenario={args.scenario} parallel={args.parallel} busy_core={args.busy_core}")
    print(f"undelivered_runs={short}/{args.runs}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
