"""Our plant against MuJoCo: agreement per case, convergence, and a longer run's speed
(issue 24, item 5).

    .venv/bin/python bench/engines.py [SCENARIO] [--duration S] [--repeat N]

1. The test's cases (test/test_mujoco_crosscheck.py, defined in test/tools/engine_runs.py),
   1 s each: open-loop steps and sines, and the efforts 1 s closed loops applied; the max
   angle and contact-force differences between core/plant.Plant and MuJoCo
   (test/tools/mujoco_plant.py).
2. Example 1's open loop at steps h, h/2, h/4: each engine's distance to our plant at h/32
   and the engines' distance to each other.
3. What the comparison sees when MuJoCo's model is off: each of example 1's masses, link 2's
   length, K_s, H_e, K_e by 1 %, and the point masses' inertia (MuJoCo needs one) larger.
4. SCENARIO's closed loop over ``--duration`` s (``simulate``), its applied efforts (the
   declared actuation delay included) replayed through both engines, MuJoCo's sensor spring
   as a zero-length tendon (where K_s is isotropic) and as the passive-force callback. Each
   engine is the same Python loop: advance one control period with the effort held, read q
   and F_s. Prints each engine's real-time factor (simulated s per wall s; the median of
   ``--repeat`` runs, the engines one after the other in this process, construction
   included; also for the integration alone), the max differences from our plant, and our
   RK4's own error at its step (against a 16 times finer step).
The last line is ``max_force_diff_N=<number>``: the largest force difference of 1 and 4.
"""

from __future__ import annotations

import argparse
import math
import os
import platform
import statistics
import sys
import time
from collections.abc import Callable
from pathlib import Path

import mujoco
import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "test" / "tools"))

from engine_runs import (  # noqa: E402
    CLOSED_LOOP_CASES,
    ONE_PERCENT_OFF,
    OPEN_LOOP_CASES,
    Run,
    applied_efforts,
    case_run,
    convergence,
    differences,
    example,
    max_differences,
    open_loop,
    recorded,
    run_mujoco,
    run_ours,
)
from mujoco_plant import POINT_INERTIA, MujocoPlant, default_spring  # noqa: E402
from sliding_force.core.arm import Arm  # noqa: E402
from sliding_force.core.plant import Plant  # noqa: E402
from sliding_force.core.scenario import Scenario, load_scenario  # noqa: E402
from sliding_force.core.sensor import Sensor  # noqa: E402
from sliding_force.core.simulation import simulate  # noqa: E402

DEFAULT = ROOT / "config" / "scenarios" / "example1_real_sensor.yaml"


def cpu_model() -> str:
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or platform.machine()


def cases() -> float:
    """Part 1; returns the largest force difference, N."""
    worst = 0.0
    print(f"{'case (1 s)':40s} {'spring':9s} max_angle_diff_rad  max_force_diff_N")
    for closed, table in ((False, OPEN_LOOP_CASES), (True, CLOSED_LOOP_CASES)):
        for name, case in table.items():
            sc, efforts, _ = case_run(case, closed, 1.0)
            mj = MujocoPlant(sc, case[2])
            dq, dF = max_differences(run_ours(sc, efforts), run_mujoco(mj, efforts, sc.period))
            worst = max(worst, dF)
            kind = "closed loop" if closed else "open loop"
            print(f"{kind + ' ' + name:40s} {mj.spring:9s} {dq:<19.3g} {dF:.3g}")
    return worst


def orders() -> None:
    """Part 2."""
    sc = example("example1")
    rows = convergence(sc, open_loop(sc, 1.0))
    print("step_s     ours-fine dq, dF        mujoco-fine dq, dF      ours-mujoco dq, dF")
    for h, e_ours, e_mj, e_both in rows:
        cells = "  ".join(f"{a:.3g}, {b:.3g}".ljust(22) for a, b in (e_ours, e_mj, e_both))
        print(f"{h:<10.3g} {cells}")
    for engine, column in (("ours", 1), ("mujoco", 2)):
        p = [f"{math.log2(a[column][1] / b[column][1]):.2f}" for a, b in zip(rows, rows[1:],
                                                                              strict=False)]
        print(f"{engine}: force error order per halving {', '.join(p)}")


def sensitivity() -> None:
    """Part 3: what the comparison sees when MuJoCo's model is off (example 1, open loop)."""
    sc = example("example1")
    efforts = open_loop(sc, 1.0)
    print(f"{'MuJoCo model changed (1 s open loop)':40s} max_angle_diff_rad  max_force_diff_N")
    for what, overrides in ONE_PERCENT_OFF.items():
        dq, dF = differences(sc, efforts, mj_sc=example("example1", overrides))
        print(f"{what + ' x1.01':40s} {dq:<19.3g} {dF:.3g}")
    for inertia in (POINT_INERTIA, 1e6 * POINT_INERTIA, 1e7 * POINT_INERTIA):
        dq, dF = differences(sc, efforts, point_inertia=inertia)
        print(f"{f'point-mass inertia {inertia:g} kg m^2':40s} {dq:<19.3g} {dF:.3g}")


def advance_ours(sc: Scenario, efforts: np.ndarray) -> None:
    """The integration alone: Plant.advance over every period, nothing read."""
    plant = Plant(Arm(sc.arm), Sensor(sc.sensor), sc.environment, sc.limits)
    x, T, h = plant.initial_state(), sc.period, sc.integration_step
    for tau in efforts:
        x = plant.advance(x, (tau[0], tau[1]), T, h)


def advance_mujoco(sc: Scenario, spring: str, efforts: np.ndarray) -> None:
    """The integration alone: MujocoPlant.advance over every period, nothing read."""
    plant = MujocoPlant(sc, spring)
    for tau in efforts:
        plant.advance((tau[0], tau[1]), sc.period)


def timed(jobs: dict[str, Callable[[], object]], repeat: int
          ) -> tuple[dict[str, float], dict[str, object]]:
    """Median wall time (s) of each job over ``repeat`` rounds, the jobs one after the other
    in each round, and each job's last result."""
    walls: dict[str, list[float]] = {name: [] for name in jobs}
    last: dict[str, object] = {}
    for _ in range(repeat):
        for name, job in jobs.items():
            t0 = time.perf_counter()
            last[name] = job()
            walls[name].append(time.perf_counter() - t0)
    return {name: statistics.median(w) for name, w in walls.items()}, last


def long_run(sc: Scenario, duration: float, repeat: int) -> float:
    """Part 4; returns the largest force difference, N."""
    result = simulate(sc, duration=duration)
    efforts = applied_efforts(result)
    springs = ["tendon", "callback"] if default_spring(sc) == "tendon" else ["callback"]
    compare: dict[str, Callable[[], object]] = {"ours": lambda: run_ours(sc, efforts)}
    advance: dict[str, Callable[[], object]] = {"ours": lambda: advance_ours(sc, efforts)}
    for s in springs:
        compare[f"mujoco-{s}"] = lambda s=s: run_mujoco(MujocoPlant(sc, s), efforts, sc.period)
        advance[f"mujoco-{s}"] = lambda s=s: advance_mujoco(sc, s, efforts)
    walls, runs = timed(compare, repeat)
    advance_walls, _ = timed(advance, repeat)
    print(f"scenario: {sc.name}, {duration:g} s closed loop at {sc.control_rate:g} Hz, "
          f"actuation delay {sc.actuation_delay}, RK4 step {sc.integration_step:g} s; "
          f"median of {repeat} runs per engine")
    ours: Run = runs["ours"]  # type: ignore[assignment]
    dq, dF = max_differences(ours, recorded(result))
    print(f"ours replayed vs the closed loop: max |dq| {dq:.3g} rad, max |dF| {dF:.3g} N")
    dq, dF = max_differences(ours, run_ours(sc, efforts, step=sc.integration_step / 16))
    print(f"ours' RK4 error at its step (against step/16): max |dq| {dq:.3g} rad, "
          f"max |dF| {dF:.3g} N")
    worst = 0.0
    for name, wall in walls.items():
        line = (f"{name:16s} realtime_factor={duration / wall:.1f} "
                f"us_per_period={1e6 * wall / len(efforts):.1f} (advance only: "
                f"realtime_factor={duration / advance_walls[name]:.1f})")
        if name != "ours":
            dq, dF = max_differences(runs[name], ours)  # type: ignore[arg-type]
            worst = max(worst, dF)
            line += f" max_angle_diff_rad={dq:.3g} max_force_diff_N={dF:.3g}"
        print(line)
    return worst


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("scenario", nargs="?", default=str(DEFAULT))
    ap.add_argument("--duration", type=float, default=10.0, help="model time, s")
    ap.add_argument("--repeat", type=int, default=5)
    args = ap.parse_args()
    print(f"machine: {cpu_model()}, {os.cpu_count()} cores, load {os.getloadavg()[0]:.2f}; "
          f"python {platform.python_version()}, numpy {np.__version__}, "
          f"mujoco {mujoco.__version__}")
    worst = cases()
    orders()
    sensitivity()
    worst = max(worst, long_run(load_scenario(args.scenario), args.duration, args.repeat))
    print(f"max_force_diff_N={worst:.3g}")


if __name__ == "__main__":
    main()
