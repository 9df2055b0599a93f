"""Realtime runs in a row: does the loop hold on this box's clock? (issue 11;
docs/benchmarks_earlier.md, "Realtime runs in a row").

    ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST ROS_DOMAIN_ID=93 .venv/bin/python \\
        bench/realtime_runs.py config/scenarios/example1_real_sensor.yaml \\
        [--runs 10] [--duration 60] [--composed] [--busy-core] [--thread-priority 50]

Each run is ``sliding-force run --mode realtime --json`` as a whole process; ``--busy-core``
keeps one core busy with another process (a Python spin loop) for the whole batch. Prints one
line per run (finished or diverged, worse-axis steady-state error, its excess over the
headless run's ``sse_minus_headless`` in percentage points, periods on time) and the summary;
the last lines are ``finished=<n>/<runs>``, ``within=<n>/<runs>`` (error under ``--goal``,
0.2 % unless given) and ``max_sse_pct=<number>``. ``late_ticks`` / ``caught_up`` count the
plant's ticks that came a period or more late and the periods they integrated with the
held effort (the world does not wait). This is where
realtime accuracy is measured: it depends on the box's load, so no test asserts it.
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
SPIN = "while True: pass"


def headless_sse(scenario: str, duration: float) -> float:
    """Worse-axis steady-state error (%) of ``simulate`` over the same duration."""
    from sliding_force.core.scenario import load_scenario
    from sliding_force.core.simulation import simulate, summary

    s = summary(simulate(load_scenario(scenario), duration=duration))
    return max(a["steady_state_error_pct"] for a in s["axes"])


def one_run(scenario: str, duration: float, composed: bool, priority: int = 0) -> dict:
    cmd = [sys.executable, "-m", "sliding_force.cli.main", "run", "--scenario", scenario,
           "--mode", "realtime", "--duration", str(duration), "--json"]
    if composed:
        cmd.append("--composed")
    if priority:
        cmd += ["--thread-priority", str(priority)]
    r = subprocess.run(cmd, capture_output=True, text=True, cwd=ROOT,
                       timeout=duration * 10 + 120)
    try:
        out = json.loads(r.stdout)
    except json.JSONDecodeError:
        return {"exit": r.returncode, "error": (r.stderr.strip().splitlines() or ["?"])[-1]}
    sse = [a["steady_state_error_pct"] for a in out["axes"]]
    ros = out.get("ros", {})
    return {"exit": r.returncode, "diverged": out["diverged"],
            "sse": None if None in sse else max(sse), "on_time": ros.get("deadline_met_pct"),
            "p99_us": (ros.get("latency_us") or {}).get("p99"),
            "max_latency_ms": ((ros.get("latency_us") or {}).get("max") or 0.0) / 1e3,
            "claims_missed": [k for k, ok in (out.get("claims_met") or {}).items()
                              if ok is False],
            "late_ticks": ros.get("late_ticks"), "caught_up": ros.get("caught_up_periods"),
            "controller": {k: v for k, v in (ros.get("controller") or {}).items()
                           if k in ("skipped", "safe_events", "watchdog_stalls")}}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("scenario")
    ap.add_argument("--runs", type=int, default=10)
    ap.add_argument("--duration", type=float, default=60.0)
    ap.add_argument("--composed", action="store_true", help="both nodes in one process")
    ap.add_argument("--busy-core", action="store_true", help="keep one core busy meanwhile")
    ap.add_argument("--goal", type=float, default=0.2, help="steady-state error (%%) a run "
                    "must stay under to count in within=")
    ap.add_argument("--thread-priority", type=int, default=0, help="run --thread-priority "
                    "(SCHED_FIFO for the nodes; 0: the normal scheduler)")
    args = ap.parse_args()
    spin = subprocess.Popen([sys.executable, "-c", SPIN]) if args.busy_core else None
    results = []
    ref = headless_sse(args.scenario, args.duration)
    try:
        for i in range(args.runs):
            res = one_run(args.scenario, args.duration, args.composed, args.thread_priority)
            if res.get("sse") is not None:
                res["sse_minus_headless"] = res["sse"] - ref
            results.append(res)
            print(f"run {i + 1}: {json.dumps(res)}", flush=True)
    finally:
        if spin:
            spin.kill()
    done = [r for r in results if "diverged" in r and not r["diverged"]]
    sse = [r["sse"] for r in done if r["sse"] is not None]
    print(f"layout={'composed' if args.composed else 'two processes'} "
          f"busy_core={args.busy_core} thread_priority={args.thread_priority} "
          f"duration_s={args.duration:g} headless_sse_pct={ref:.4f}")
    print(f"finished={len(done)}/{len(results)}")
    print(f"within={sum(v < args.goal for v in sse)}/{len(results)} (sse < {args.goal:g} %)")
    print(f"max_sse_pct={max(sse) if sse else float('nan'):.4f}")


if __name__ == "__main__":
    main()
