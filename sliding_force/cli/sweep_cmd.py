"""`sliding-force sweep SPEC.yaml [--workers N | --dask ADDR] [--out DIR]`: a resumable sweep.

Writes OUT/points.jsonl (one line per finished point, appended as they finish), then
OUT/results.csv and OUT/maps/*.png. Rerunning with the same --out computes only the points
that are missing (docs/robustness.md). An existing --out that is not a sweep folder is
refused. Exit 0 when every point is computed: a point that diverges is a result of the
sweep, not a failure of the command (cli/exits.py). ``--dask local[:N]`` runs the points on
a Dask LocalCluster of N workers, ``--dask tcp://HOST:PORT`` on a running scheduler
(docs/sweeps.md).
"""

from __future__ import annotations

import argparse
import os
import sys
from pathlib import Path

from sliding_force.cli.exits import UsageError
from sliding_force.cli.flags import number_flag
from sliding_force.sweep import SweepSpecError, load_spec, run_sweep
from sliding_force.sweep.backends import make_backend, parse_dask
from sliding_force.sweep.progress import EventLog
from sliding_force.sweep.runner import POINTS_FILE, RESULTS_FILE


def dask_flag(text: str) -> str:
    """``--dask``: local, local:N or tcp://HOST:PORT."""
    try:
        parse_dask(text)
    except ValueError as exc:
        raise argparse.ArgumentTypeError(str(exc)) from None
    return text


def add_backend_args(p: argparse.ArgumentParser) -> None:
    """--workers / --dask / --batch / --quiet / --log-json, shared by sweep and tune."""
    where = p.add_mutually_exclusive_group()
    where.add_argument("--workers", type=number_flag("int", min=1), default=None,
                       help=f"local worker processes (default: all cores, {os.cpu_count()})")
    where.add_argument("--dask", metavar="ADDR", type=dask_flag, help="run on Dask: local[:N] "
                       "starts a LocalCluster of N workers, tcp://HOST:PORT uses a running "
                       "scheduler")
    p.add_argument("--batch", type=number_flag("int", min=1), default=None,
                   help="points per task (default: about a quarter of a worker's share, at "
                   "most 64)")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.add_argument("--log-json", metavar="FILE", help="append one JSON line per event")


def add_parser(sub: argparse._SubParsersAction) -> argparse.ArgumentParser:
    p = sub.add_parser("sweep", help="run a grid or random sample of scenarios on all cores "
                       "or a Dask cluster")
    p.add_argument("spec", help="sweep spec YAML (see sliding_force/sweep/spec.py)")
    p.add_argument("--out", help="output folder (default out/sweep_<spec name>); reuse it "
                   "to resume")
    p.add_argument("--no-maps", action="store_true", help="skip the PNG maps")
    add_backend_args(p)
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
    log = EventLog(args.log_json)
    with make_backend(args.workers, args.dask) as backend:
        print(f"{spec.name}: {len(spec.points)} points x {spec.duration:g} s on "
              f"{backend.description}, out {out}", file=sys.stderr)
        res = run_sweep(spec, out, progress=not args.quiet, batch_size=args.batch,
                        maps=not args.no_maps, backend=backend, log=log)
    log.close()
    print(f"computed {res.computed}, already done {res.skipped}; "
          f"{res.simulated_s:.0f} simulated s in {res.wall_s:.1f} s wall "
          f"({res.throughput:.0f} simulated s per wall s)")
    for kind, path in res.outputs.items():
        print(f"{kind}: {path}")
    return 0
