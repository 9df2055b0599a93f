"""The ROS loop's timing: both nodes as processes over DDS, nothing else subscribed.

    python bench/ros_loop.py [--duration 60] [--lockstep-duration 10]

Realtime (wall-clock 1 kHz): deadline-miss rate, effort period jitter |Δt − T| p50/p99/max,
sensor→effort latency p50/p99 (plant: sample published → first effort after it), CPU % per
node. Lockstep: control periods per second and the realtime factor. Each with the
SingleThreadedExecutor and the EventsExecutor (``executor`` node parameter). The last three
lines are the EventsExecutor's: deadline_met_pct, latency_p99_us, lockstep_realtime_factor.
"""

from __future__ import annotations

import argparse
import os
import platform
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from sliding_force.cli.launcher import NodeProcess  # noqa: E402
from sliding_force.core.scenario import build_scenario, load_scenario  # noqa: E402
from sliding_force.nodes.export import params_yaml  # noqa: E402

SCENARIO = ROOT / "config" / "scenarios" / "example1.yaml"


def run_once(mode: str, executor: str, duration: float) -> dict:
    sc = load_scenario(SCENARIO)
    sc = build_scenario(dict(sc.values, **{"simulation.duration": duration}), sc.name)
    with tempfile.TemporaryDirectory() as tmp:
        f = Path(tmp) / "p.yaml"
        f.write_text(params_yaml(sc, node_values={"mode": mode, "executor": executor}))
        args = ["--params-file", str(f)]
        ctrl = NodeProcess("sliding_force_controller", args)
        plant = NodeProcess("plant_sim", args)
        t0 = time.monotonic()
        try:
            while plant.poll() is None and time.monotonic() - t0 < duration * 5 + 60:
                time.sleep(0.1)
        finally:
            plant.stop()
            ctrl.stop()
    p, c = plant.summary or {}, ctrl.summary or {}
    wall = p.get("wall_time_s") or float("nan")
    return {"mode": mode, "executor": executor, "plant": p, "controller": c,
            "plant_cpu_pct": 100.0 * p.get("cpu_s", float("nan")) / wall,
            "controller_cpu_pct": 100.0 * c.get("cpu_s", float("nan")) / wall,
            "exit": plant.proc.returncode, "tail": list(plant.tail)[-3:]}


def fmt(d: dict | None, key: str) -> str:
    return "n/a" if not d else f"{d[key]:.0f}"


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--duration", type=float, default=60.0, help="realtime run (s)")
    ap.add_argument("--lockstep-duration", type=float, default=10.0, help="model time (s)")
    a = ap.parse_args()
    os.environ.setdefault("AMENT_PREFIX_PATH", sys.prefix)
    os.environ.setdefault("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
    print(f"machine: {platform.processor() or platform.machine()}, {os.cpu_count()} cores, "
          f"load {os.getloadavg()[0]:.2f}, Python {platform.python_version()}, "
          f"RMW {os.environ.get('RMW_IMPLEMENTATION', 'rmw_fastrtps_cpp (default)')}")
    results = {}
    for executor in ("single", "events"):
        r = run_once("realtime", executor, a.duration)
        p = r["plant"]
        print(f"realtime {executor:6s} {a.duration:g} s: deadline met "
              f"{p.get('deadline_met_pct', float('nan')):.2f} % ({p.get('deadline_misses')} "
              f"misses of {p.get('samples')}), effort period jitter p50/p99/max "
              f"{fmt(p.get('effort_period_jitter_us'), 'p50')}/"
              f"{fmt(p.get('effort_period_jitter_us'), 'p99')}/"
              f"{fmt(p.get('effort_period_jitter_us'), 'max')} us, latency p50/p99 "
              f"{fmt(p.get('latency_us'), 'p50')}/{fmt(p.get('latency_us'), 'p99')} us, "
              f"CPU plant {r['plant_cpu_pct']:.0f} % controller {r['controller_cpu_pct']:.0f} %, "
              f"controller compute p50/p99 {fmt(r['controller'].get('compute_us'), 'p50')}/"
              f"{fmt(r['controller'].get('compute_us'), 'p99')} us, skipped samples "
              f"{r['controller'].get('skipped')}"
              + ("" if r["exit"] == 0 else f"  [plant exit {r['exit']}: "
                                           f"{[ln for ln in r['tail'] if 'diverged' in ln][-1:]}]"))
        results[("realtime", executor)] = r
    for executor in ("single", "events"):
        r = run_once("lockstep", executor, a.lockstep_duration)
        p = r["plant"]
        rf = p.get("realtime_factor") or float("nan")
        print(f"lockstep {executor:6s} {a.lockstep_duration:g} s model: {rf * 1000:.0f} "
              f"periods/s (realtime factor {rf:.2f}), CPU plant {r['plant_cpu_pct']:.0f} % "
              f"controller {r['controller_cpu_pct']:.0f} %")
        results[("lockstep", executor)] = r
    rt = results[("realtime", "events")]["plant"]
    ls = results[("lockstep", "events")]["plant"]
    print(f"deadline_met_pct={rt.get('deadline_met_pct', float('nan')):.2f}")
    print(f"latency_p99_us={fmt(rt.get('latency_us'), 'p99')}")
    print(f"lockstep_realtime_factor={(ls.get('realtime_factor') or float('nan')):.2f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
