"""Two checkouts' ROS loops alternated, A B A B …, the ratio A/B taken pair by pair (a
before/after claim about the nodes' cost on a shared, noisy box).

    python bench/ab_loop.py A_DIR B_DIR [--pairs 4] [--mode lockstep|realtime]
        [--duration 10] [--layout composed|processes] [--scenario config/scenarios/X.yaml]

Each checkout runs one ``bench/ros_loop.py`` run (``run_once``) in its own ``.venv`` per
turn, with the scenario at the same relative path. Lockstep: the realtime factor (control
periods per second / 1000). Realtime: the plant process's CPU share (the composed process
holds both nodes), the periods on time under the declared timing, the sensor→effort latency
p50. Prints one line per run, then ``ratio_<measure>_median`` / ``_min`` / ``_max``.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
from pathlib import Path

ONE_RUN = """
import json, sys
from pathlib import Path
sys.path.insert(0, "bench")
import ros_loop
r = ros_loop.run_once(sys.argv[1], "events", float(sys.argv[2]), layout=sys.argv[3],
                      scenario=Path(sys.argv[4]))
p = r["plant"]
print(json.dumps({"realtime_factor": p.get("realtime_factor"),
                  "cpu_pct": 100.0 * p.get("cpu_s", 0.0) / (p.get("wall_time_s") or 1.0),
                  "on_time_pct": p.get("deadline_met_pct"),
                  "latency_p50_us": (p.get("latency_us") or {}).get("p50")}))
"""


def one(checkout: Path, args: argparse.Namespace) -> dict:
    cmd = [str(checkout / ".venv" / "bin" / "python"), "-c", ONE_RUN, args.mode,
           str(args.duration), args.layout, args.scenario]
    out = subprocess.run(cmd, cwd=checkout, capture_output=True, text=True, env=os.environ,
                         timeout=args.duration * 5 + 120)
    if out.returncode != 0:
        sys.exit(f"ab_loop: {checkout}: exit {out.returncode}: {out.stderr.strip()[-300:]}")
    return json.loads(out.stdout.strip().splitlines()[-1])


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("a", type=Path)
    ap.add_argument("b", type=Path)
    ap.add_argument("--pairs", type=int, default=4)
    ap.add_argument("--mode", choices=("lockstep", "realtime"), default="lockstep")
    ap.add_argument("--duration", type=float, default=10.0, help="model (lockstep) or wall s")
    ap.add_argument("--layout", choices=("composed", "processes"), default="composed")
    ap.add_argument("--scenario", default="config/scenarios/example1.yaml")
    args = ap.parse_args()
    keys = (("realtime_factor",) if args.mode == "lockstep"
            else ("cpu_pct", "on_time_pct", "latency_p50_us"))
    ratios: dict[str, list[float]] = {k: [] for k in keys}
    for i in range(args.pairs):
        got = {}
        for name, checkout in (("A", args.a), ("B", args.b)):
            got[name] = one(checkout.resolve(), args)
            print(f"pair {i + 1} {name}: " + ", ".join(f"{k} {got[name][k]:.4g}" for k in keys),
                  flush=True)
        for k in keys:
            ratios[k].append(got["A"][k] / got["B"][k])
    for k in keys:
        r = ratios[k]
        print(f"ratio_{k}_median={statistics.median(r):.3f}")
        print(f"ratio_{k}_min={min(r):.3f}")
        print(f"ratio_{k}_max={max(r):.3f}")


if __name__ == "__main__":
    main()
