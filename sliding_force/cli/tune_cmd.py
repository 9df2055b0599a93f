"""`sliding-force tune SPEC.yaml [--workers N | --dask ADDR] [--out DIR]`: worst-case tuning.

Searches the spec's parameters within their bounds (CMA-ES) for the design whose worst cost
over the scenario set is least; writes OUT/tuned.yaml, OUT/report.md (and .json),
OUT/convergence.png, then runs the tuned scenario through the two ROS nodes in lockstep
(and, with --realtime-runs N, N one-minute realtime runs, composed). The report compares
the tuned and the hand design per cost term, on the set and on sensor seeds it was not
tuned on (the spec's validation.seeds), and names where the tuned one is worse.
Rerunning with the same --out goes on from the last finished generation (docs/sweeps.md).
An existing, non-empty --out that is not a tune folder is refused. Exit 0 when the tune and
its validation completed, 1 when the lockstep run failed or differs from ``simulate``, 2
for bad input.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from sliding_force.cli.exits import BAD_INPUT, ERROR, NOT_MET, OK, UsageError
from sliding_force.cli.flags import number_flag
from sliding_force.cli.sweep_cmd import add_backend_args
from sliding_force.sweep.backends import make_backend
from sliding_force.sweep.progress import EventLog
from sliding_force.sweep.runner import POINTS_FILE


def add_parser(sub: argparse._SubParsersAction) -> argparse.ArgumentParser:
    p = sub.add_parser("tune", help="tune gains for the worst case over a scenario set")
    p.add_argument("spec", help="tune spec YAML (see sliding_force/tune/spec.py)")
    p.add_argument("--out", help="output folder (default out/tune_<spec name>); reuse it "
                   "to resume")
    p.add_argument("--generations", type=number_flag("int", min=1),
                   help="override the spec's optimizer.generations")
    p.add_argument("--no-validate", action="store_true", help="skip the lockstep ROS run")
    p.add_argument("--realtime-runs", type=number_flag("int", min=0), default=0,
                   help="also run the tuned design N times through the nodes in realtime, "
                   "composed, one minute each (default 0)")
    add_backend_args(p)
    return p


def main(args: argparse.Namespace) -> int:
    from sliding_force.tune import load_tune_spec, tune
    from sliding_force.tune.report import (
        convergence_plot,
        validate_lockstep,
        validate_realtime,
        write_report,
        write_tuned_yaml,
    )
    from sliding_force.tune.runner import STATE_FILE

    spec = load_tune_spec(args.spec)   # a SweepSpecError is bad input (cli/main.py)
    out = Path(args.out) if args.out else Path("out") / f"tune_{spec.name}"
    if out.exists() and (not out.is_dir() or (
            any(out.iterdir()) and not (out / STATE_FILE).exists()
            and not (out / POINTS_FILE).exists())):
        raise UsageError(f"{out} exists and is not a tune output folder (no {STATE_FILE}); "
                         "refusing to write into it (choose another --out)")
    log = EventLog(args.log_json)
    with make_backend(args.workers, args.dask) as backend:
        print(f"{spec.name}: {len(spec.params)} parameters over {len(spec.scenarios)} "
              f"scenarios x {spec.duration:g} s on {backend.description}, out {out}",
              file=sys.stderr)
        try:
            res = tune(spec, out, backend, args.generations, progress=not args.quiet, log=log,
                       batch_size=args.batch)
        except ValueError as exc:   # an --out holding another spec's tune
            print(f"error: {exc}", file=sys.stderr)
            return BAD_INPUT
    tuned = write_tuned_yaml(res)
    validation = None
    if not args.no_validate:
        validation = validate_lockstep(tuned, spec.duration)
        log("validation", **validation)
    if args.realtime_runs:
        validation = dict(validation or {})
        validation["realtime"] = validate_realtime(tuned, args.realtime_runs)
        log("realtime", **validation["realtime"])
    report, _ = write_report(res, validation)
    plot = convergence_plot(res)
    log.close()
    print(f"worst-case cost: tuned {res.best.worst:.4g}, hand {res.hand.worst:.4g}; "
          f"{res.evaluations} evaluations in {res.wall_s:.1f} s")
    for name, path in (("tuned", tuned), ("report", report), ("plot", plot)):
        print(f"{name}: {path}")
    # run exits 3 when the scenario's claims are not met over the tune's duration: still a
    # completed run; what validates the design is that it ran and equals simulate
    if validation is not None and not (validation["exit_code"] in (OK, NOT_MET)
                                       and validation.get("equal")):
        print("error: the lockstep validation run failed or differs from simulate "
              f"(see {report})", file=sys.stderr)
        return ERROR
    return OK
