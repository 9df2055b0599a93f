"""`sliding-force sweep SPEC.yaml [--workers N] [--out DIR]`: a resumable parallel sweep.

Writes OUT/points.jsonl (one line per finished point, appended as they finish), then
OUT/results.csv and OUT/maps/*.png. Rerunning with the same --out computes only the points
that are missing (docs/robustness.md). An existing --out that is not a sweep folder is
refused. Exit 0 when every point is computed: a point that diverges is a result of the
sweep, not a failure of the command (cli/exits.py).
"""

from __future__ import annotations

import argparse
import os
import sys
from pathlib import Path

from sliding_force.cli.exits import UsageError
from sliding_force.cli.flags import number_flag
from sliding_force.sweep import SweepSpecError, load_spec, run_sweep
from sliding_force.sweep.runner import POINTS_FILE, RESULTS_FILE


def add_parser(sub: argparse._SubParsersAction) -> argparse.ArgumentParser:
    p = sub.add_parser("sweep", help="run a grid or random sample of scenarios on all cores")
    p.add_argument("spec", help="sweep spec YAML (see sliding_force/sweep/spec.py)")
    p.add_argument("--workers", type=number_flag("int", min=1), default=None,
                   help=f"worker processes (default: all cores, {os.cpu_count()})")
    p.add_argument("--out", help="output folder (default out/sweep_<spec name>); reuse it "
                   "to resume")
    p.add_argument("--batch", type=number_flag("int", min=1), default=None,
                   help="points per worker task (default: about a quarter of a worker's "
                   "share, at most 64)")
    p.add_argument("--no-maps", action="store_true", help="skip the PNG maps")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    return p


def main(args: argparse.Namespace) -> int:
    try:
        spec = load_spec(args.spec)
    except SweepSpecError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    out = Path(args.out) if args.out else Path("out") / f"sweep_{spec.name}"
    if out.exists() and not (out / POINTS_FILE).exists() and (
            not out.is_dir() or (out / RESULTS_FILE).exists() or (out / "maps").exists()):
        raise UsageError(f"{out} exists and is not a sweep output folder (no {POINTS_FILE}); "
                         "refusing to write into it (choose another --out)")
    print(f"{spec.name}: {len(spec.points)} points x {spec.duration:g} s, "
          f"{args.workers or os.cpu_count()} workers, out {out}", file=sys.stderr)
    res = run_sweep(spec, out, workers=args.workers, progress=not args.quiet,
                    batch_size=args.batch, maps=not args.no_maps)
    print(f"computed {res.computed}, already done {res.skipped}; "
          f"{res.simulated_s:.0f} simulated s in {res.wall_s:.1f} s wall "
          f"({res.throughput:.0f} simulated s per wall s)")
    for kind, path in res.outputs.items():
        print(f"{kind}: {path}")
    return 0
