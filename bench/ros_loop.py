"""The ROS loop's timing per layout: two node processes over DDS, or both nodes composed in
one process on one executor (``sliding_force_composed``); nothing else subscribed.

    python bench/ros_loop.py [--duration 60] [--lockstep-duration 10]
        [--layout both|processes|composed] [--executor events|single|both]
        [--scenario config/scenarios/example1_real_sensor.yaml] [--deadline-periods 0]
        [--thread-priority 0] [--cpu-affinity 0,1 | 0/1]
        [--reliability reliable|best_effort|both] [--repeat 1]

Realtime (wall-clock 1 kHz): efforts on time under the loop's declared timing (the plant's
``deadline_periods``, by default the scenario's declared timing: sample k answered before
tick k + 1, or k + 2 when it declares a one-period actuation delay, as the real-sensor
designs do), effort period jitter |Δt − T| p50/p99/max, sensor→effort
latency p50/p99 (plant: sample published → the effort answering it), CPU % per process,
controller compute p50/p99 (law + effort publish). Lockstep: control periods per second and
the realtime factor. ``--thread-priority`` / ``--cpu-affinity`` set the nodes' scheduling
parameters (``0/1``: plant on CPU 0, controller on CPU 1). ``--reliability`` chooses the
sensor streams' QoS (the nodes' ``sensor_reliability``; ``both`` alternates the two, run by
run, ``--repeat`` times); the realtime line also gives the age of the wrench's stamp at the
controller against its ROS clock (p50/p99). The last lines are
``<layout>.<measure>=<value>`` of the first executor (medians over the repeats).
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import statistics
import sys
import tempfile
import time
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from sliding_force.cli.launcher import NodeProcess  # noqa: E402
from sliding_force.core.scenario import build_scenario, load_scenario  # noqa: E402
from sliding_force.core.schema import CONTROLLER, PLANT  # noqa: E402
from sliding_force.nodes.export import params_document  # noqa: E402
from sliding_force.nodes.params import NODE_BY_NAME  # noqa: E402

# the launch file's scenario (config/example1_real_sensor.yaml): the design shipped for
# a wall clock
SCENARIO = ROOT / "config" / "scenarios" / "example1_real_sensor.yaml"
NAN = float("nan")


def run_once(mode: str, executor: str, duration: float, layout: str = "processes",
             node_values: dict | None = None, per_node: dict | None = None,
             scenario: Path = SCENARIO) -> dict:
    """One run; ``per_node`` = {node: {parameter: value}} overrides ``node_values``."""
    sc = load_scenario(scenario)
    sc = build_scenario(dict(sc.values, **{"simulation.duration": duration}), sc.name)
    with tempfile.TemporaryDirectory() as tmp:
        f = Path(tmp) / "p.yaml"
        doc = params_document(sc.values, {"mode": mode, "executor": executor,
                                          **(node_values or {})})
        doc = json.loads(json.dumps(doc))  # no shared objects: rcl refuses YAML aliases
        for node, values in (per_node or {}).items():
            doc[node]["ros__parameters"].update(values)
        f.write_text(yaml.safe_dump(doc, sort_keys=False))
        args = ["--params-file", str(f)]
        if layout == "composed":
            plant = ctrl = NodeProcess("sliding_force_composed", args)
        else:
            ctrl = NodeProcess(CONTROLLER, args)
            plant = NodeProcess(PLANT, args)
        t0 = time.monotonic()
        try:
            while plant.poll() is None and time.monotonic() - t0 < duration * 5 + 60:
                time.sleep(0.1)
        finally:
            plant.stop()
            ctrl.stop()
    p, c = plant.summaries.get(PLANT) or {}, ctrl.summaries.get(CONTROLLER) or {}
    wall = p.get("wall_time_s") or NAN
    reliability = (node_values or {}).get("sensor_reliability", "reliable")
    return {"mode": mode, "executor": executor, "layout": layout, "plant": p, "controller": c,
            "reliability": reliability,
            "plant_cpu_pct": 100.0 * p.get("cpu_s", NAN) / wall,
            "controller_cpu_pct": (NAN if ctrl is plant
                                   else 100.0 * c.get("cpu_s", NAN) / wall),
            "exit": plant.proc.returncode, "tail": list(plant.tail)[-3:]}


def fmt(d: dict | None, key: str) -> str:
    return "n/a" if not d else f"{d[key]:.0f}"


def _cpu(r: dict) -> str:
    if r["layout"] == "composed":
        return f"CPU {r['plant_cpu_pct']:.0f} %"
    return f"CPU plant {r['plant_cpu_pct']:.0f} % controller {r['controller_cpu_pct']:.0f} %"


def _compute(r: dict) -> str:
    c = r["controller"].get("compute_us")
    return f"controller compute p50/p99 {fmt(c, 'p50')}/{fmt(c, 'p99')} us"


def realtime_line(r: dict, duration: float) -> str:
    p = r["plant"]
    d = p.get("deadline_periods") or 1
    jit, lat = p.get("effort_period_jitter_us"), p.get("latency_us")
    age = r["controller"].get("stamp_age_us")
    line = (f"{r['layout']:9s} realtime {r['reliability']:11s} {r['executor']:6s} "
            f"{duration:g} s: on time within "
            f"{d} period{'s' if d > 1 else ''} {p.get('deadline_met_pct', NAN):.2f} % "
            f"({p.get('deadline_misses')} misses of {p.get('samples')}), effort period "
            f"jitter p50/p99/max {fmt(jit, 'p50')}/{fmt(jit, 'p99')}/{fmt(jit, 'max')} us, "
            f"latency p50/p99 {fmt(lat, 'p50')}/{fmt(lat, 'p99')} us, {_cpu(r)}, "
            f"{_compute(r)}, stamp age p50/p99 {fmt(age, 'p50')}/{fmt(age, 'p99')} us "
            f"(first answer {p.get('first_answer_us') or NAN:.0f} us), "
            f"skipped samples {r['controller'].get('skipped')}")
    if r["exit"] != 0:
        why = [ln for ln in r["tail"] if "diverged" in ln][-1:]
        line += f"  [plant exit {r['exit']}: {why}]"
    return line


def lockstep_line(r: dict, duration: float) -> str:
    rf = r["plant"].get("realtime_factor") or NAN
    return (f"{r['layout']:9s} lockstep {r['executor']:6s} {duration:g} s model: "
            f"{rf * 1000:.0f} periods/s (realtime factor {rf:.2f}), {_cpu(r)}, {_compute(r)}")


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--duration", type=float, default=60.0, help="realtime run (s)")
    ap.add_argument("--lockstep-duration", type=float, default=10.0, help="model time (s)")
    ap.add_argument("--layout", choices=("both", "processes", "composed"), default="both")
    ap.add_argument("--executor", choices=("events", "single", "both"), default="events")
    ap.add_argument("--scenario", type=Path, default=SCENARIO, help="scenario YAML")
    ap.add_argument("--deadline-periods", type=int, default=0,
                    help="the plant's deadline_periods (0: the scenario's declared timing)")
    ap.add_argument("--thread-priority", type=int, default=0, help="SCHED_FIFO priority of "
                    "the nodes (0: off)")
    ap.add_argument("--cpu-affinity", default="", help="CPU indices, e.g. 0,1 (empty: off)")
    ap.add_argument("--reliability", choices=("reliable", "best_effort", "both"),
                    default="reliable", help="QoS of the sensor streams (sensor_reliability)")
    ap.add_argument("--repeat", type=int, default=1, help="realtime runs per setting")
    a = ap.parse_args()
    kinds = ("reliable", "best_effort") if a.reliability == "both" else (a.reliability,)
    os.environ.setdefault("AMENT_PREFIX_PATH", sys.prefix)
    os.environ.setdefault("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
    layouts = ("processes", "composed") if a.layout == "both" else (a.layout,)
    executors = ("events", "single") if a.executor == "both" else (a.executor,)
    per_node = None
    if "/" in a.cpu_affinity:  # plant/controller
        pc, cc = ([int(c) for c in part.split(",") if c.strip()]
                  for part in a.cpu_affinity.split("/", 1))
        for c in (pc, cc):
            NODE_BY_NAME["cpu_affinity"].validate(c)
        cpus: list[int] | str = a.cpu_affinity
        per_node = {PLANT: {"cpu_affinity": pc}, CONTROLLER: {"cpu_affinity": cc}}
    else:
        cpus = [int(c) for c in a.cpu_affinity.split(",") if c.strip()]
    nv = {"deadline_periods": a.deadline_periods, "thread_priority": a.thread_priority,
          "cpu_affinity": cpus if per_node is None else []}
    print(f"machine: {platform.processor() or platform.machine()}, {os.cpu_count()} cores, "
          f"load {os.getloadavg()[0]:.2f}, Python {platform.python_version()}, "
          f"RMW {os.environ.get('RMW_IMPLEMENTATION', 'rmw_fastrtps_cpp (default)')}; "
          f"thread_priority {a.thread_priority}, cpu_affinity {cpus}; {a.scenario.name}",
          flush=True)
    results: dict = {}
    on_time: dict = {}
    for layout in layouts:
        for executor in executors:
            for _ in range(a.repeat):
                for kind in kinds:  # alternated, so both see the same box
                    r = run_once("realtime", executor, a.duration, layout,
                                 {**nv, "sensor_reliability": kind}, per_node, a.scenario)
                    print(realtime_line(r, a.duration), flush=True)
                    results.setdefault((layout, "realtime", executor), r)
                    on_time.setdefault((layout, executor, kind), []).append(
                        (r["plant"].get("deadline_met_pct", NAN),
                         (r["controller"].get("stamp_age_us") or {}).get("p50", NAN)))
        for executor in executors:
            r = run_once("lockstep", executor, a.lockstep_duration, layout, nv, per_node,
                         a.scenario)
            print(lockstep_line(r, a.lockstep_duration), flush=True)
            results[(layout, "lockstep", executor)] = r
    for layout in layouts:
        rt = results[(layout, "realtime", executors[0])]["plant"]
        ls = results[(layout, "lockstep", executors[0])]["plant"]
        print(f"{layout}.deadline_periods={rt.get('deadline_periods')}")
        for kind in kinds:
            got = on_time[(layout, executors[0], kind)]
            print(f"{layout}.{kind}.deadline_met_pct_median="
                  f"{statistics.median(g[0] for g in got):.2f}")
            print(f"{layout}.{kind}.stamp_age_p50_us_median="
                  f"{statistics.median(g[1] for g in got):.0f}")
        print(f"{layout}.latency_p99_us={fmt(rt.get('latency_us'), 'p99')}")
        print(f"{layout}.lockstep_realtime_factor={(ls.get('realtime_factor') or NAN):.2f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
