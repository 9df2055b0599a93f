"""Plant-side fault injection with real node processes (issue 5, docs/reliability.md).

(a) a 100 ms sensor dropout: no sensor message stamped inside the window, data resumes;
(b) a NaN wrench sample is published and the plant keeps running to the end;
    fault parameters are settable live and validated;
(c) environment stiffness ×10 mid-run through `sliding-force run --mode lockstep`;
(d) a lockstep soak (SLIDING_FORCE_SOAK_S of model time: 12 in `make test`, 600 in
    `make soak`): node memory does not grow (and, from 300 s on, per-sample cost neither);
    `run` stays under 300 MB.
"""

from __future__ import annotations

import json
import math
import os
import subprocess
import sys
import threading
import time
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import pytest

from ros_helpers import (
    DDS_TIMING,
    EXAMPLE1,
    ROOT,
    alive,
    children,
    cli,
    interrupt_all,
    kill_all,
    next_domain,
    ros_env,
    start_cli,
    start_node,
    wait_for_line,
)
from sliding_force.cli.launcher import SUMMARY
from sliding_force.core.scenario import build_scenario, load_scenario, read_yaml
from sliding_force.nodes.export import params_yaml

pytestmark = DDS_TIMING

SOAK_S = float(os.environ.get("SLIDING_FORCE_SOAK_S", "12"))  # `make soak`: 600
# CPU per model second is judged from this long a soak on: over fifths of a short one the
# shared box's load, not the run, sets it (docs/reliability.md, "Soak")
COST_SOAK_S = 300.0
# Memory and cost are judged after the warm-up (the first minute of model time, or the first
# quarter of a shorter soak), sampled every 10 s (every 1 s for a short soak).
WARMUP_S = min(60.0, SOAK_S / 4)
SAMPLE_EVERY_S = 10.0 if SOAK_S >= 300 else 1.0
RUN_RSS_MAX_MB = 300.0  # `run` itself (issue 10: it streams, nothing grows with the run)


def _scenario(duration: float, **values):
    sc = load_scenario(EXAMPLE1)
    return build_scenario(dict(sc.values, **{"simulation.duration": duration}, **values),
                          sc.name)


def _summary(out: str) -> dict:
    """The plant's end-of-run summary, logged as `[INFO] [...] [plant_sim]: summary: {...}`."""
    return json.loads(next(m[2] for m in map(SUMMARY.search, out.splitlines())
                           if m and m[1] == "plant_sim"))


def _lockstep_with_listener(tmp_path: Path, duration: float, before=None, **values):
    """Plant + controller (lockstep) and a listener process; returns (listener JSON, plant
    exit code, plant output). The plant starts paused; ``before(domain)``, if given, runs
    (live parameter sets), and the plant is un-paused once the listener knows its writers
    (a run of a second could otherwise end before the listener has matched it)."""
    d = next_domain()
    pfile = tmp_path / "p.yaml"
    pfile.write_text(params_yaml(_scenario(duration, **values), node_values={
        "mode": "lockstep", "paused": True}))
    last_k = int(round(duration * 1000))
    listener = subprocess.Popen([sys.executable, str(ROOT / "test" / "stamp_listener.py"),
                                 str(last_k), "150"], env=ros_env(d), stdout=subprocess.PIPE,
                                stderr=subprocess.PIPE, text=True, cwd=ROOT)
    procs = [listener]
    try:
        wait_for_line(listener.stderr, "listening", 30)
        ctrl = start_node("sliding_force_controller", pfile, d)
        procs.append(ctrl)
        plant = start_node("plant_sim", pfile, d)
        procs.append(plant)
        head = wait_for_line(plant.stdout, "waiting for the controller", 30)
        if before is not None:
            before(d)
        wait_for_line(listener.stderr, "matched", 30)
        r = cli(d, "param", "set", "plant_sim", "paused", "false")
        assert r.returncode == 0, r.stderr
        plant_out, _ = plant.communicate(timeout=60)
        plant_out = "".join(head) + plant_out
        got = json.loads(listener.communicate(timeout=160)[0])
        return got, plant.returncode, plant_out
    finally:
        interrupt_all(procs)


@pytest.fixture(scope="module")
def nan_then_dropout(tmp_path_factory) -> tuple[dict, int, str]:
    """One 1.5 s lockstep run (one node pair) with a NaN wrench at 0.5 s and a 100 ms sensor
    dropout at 1.0 s: (listener JSON, plant exit code, plant output)."""
    return _lockstep_with_listener(
        tmp_path_factory.mktemp("faults"), 1.5, **{
            "fault.nan_time": 0.5, "fault.dropout_start": 1.0, "fault.dropout_duration": 0.1})


def test_dropout_100ms_publishes_nothing_in_the_window(nan_then_dropout):
    got, code, out = nan_then_dropout
    assert code == 0, out
    window = set(range(1000, 1100))
    want = [k for k in range(1501) if k not in window]
    assert sorted(got["js"]) == want, "joint states inside the dropout or missing outside"
    assert sorted(k for k, _, _ in got["wrench"]) == want
    assert got["gt"][-1] == 1500  # the model ran through the dropout
    assert "fault dropout started at t=1.0000 s" in out and "until t=1.1000 s" in out
    assert "fault dropout ended at t=1.1000 s" in out
    assert _summary(out)["faults"]["dropped"] == 100


def test_nan_wrench_is_published_and_the_plant_keeps_running(nan_then_dropout):
    got, code, out = nan_then_dropout
    assert code == 0, out  # ran to the end: no divergence, no crash
    w = {k: (fx, fy) for k, fx, fy in got["wrench"]}
    assert sorted(w) == [k for k in range(1501) if not 1000 <= k < 1100]  # the dropout
    assert all(math.isnan(v) for v in w[500])
    assert all(math.isfinite(v) for k, f in w.items() if k != 500 for v in f)
    assert "fault nan started at t=0.5000 s" in out
    summary = _summary(out)
    assert summary["faults"]["nan"] == 1 and summary["samples"] == 1501


# slow: live sets through the parameter services, refusals included, run in the default suite
# (test_nodes_params.py::test_live_sets_through_the_param_command, real processes); this adds
# five concurrent clients and a live dropout's effect (a 12-s test)
@pytest.mark.slow
def test_fault_parameters_are_live_and_validated(tmp_path):
    """Fault parameters set through the parameter service (invalid ones refused, nothing
    changed); a dropout set live takes effect."""

    def good(d: int, name: str, value: str) -> None:
        ok = cli(d, "param", "set", "plant_sim", name, value)
        assert (ok.returncode, ok.stdout.strip()) == (0, "Set parameter successful"), ok.stderr

    def bad(d: int, name: str, value: str) -> None:
        r = cli(d, "param", "set", "plant_sim", name, value)
        assert r.returncode == 1 and "out of range" in r.stderr, r.stderr

    def tune(d: int) -> None:
        # five independent clients at once (each a process that discovers the graph); a
        # refused -1 beside the accepted 0.05, in either order, leaves 0.05
        with ThreadPoolExecutor(5) as pool:
            jobs = [pool.submit(good, d, "fault.dropout_start", "0.25"),
                    pool.submit(good, d, "fault.dropout_duration", "0.05"),
                    *(pool.submit(bad, d, name, value) for name, value in (
                        ("fault.nan_count", "0"), ("fault.stiffness_step_factor", "0"),
                        ("fault.dropout_duration", "-1")))]
            for job in jobs:
                job.result()
        got = cli(d, "param", "get", "plant_sim", "fault.dropout_duration").stdout.strip()
        assert got == "Double value is: 0.05"

    got, code, out = _lockstep_with_listener(tmp_path, 0.5, before=tune)
    assert code == 0, out
    assert sorted(got["js"]) == [k for k in range(501) if not 250 <= k < 300]
    assert "parameters changed: fault.dropout_start" in out


# -- (c) stiffness step ---------------------------------------------------------------------
def _step_scenario(tmp_path: Path, damping: float) -> Path:
    doc = read_yaml(EXAMPLE1.read_text())
    doc.pop("claims")
    doc["environment"]["damping"] = [[damping, 0.0], [0.0, damping]]
    doc["fault"] = {"stiffness_step_time": 2.0, "stiffness_step_factor": 10.0}
    path = tmp_path / f"step_c{damping:g}.yaml"
    path.write_text(json.dumps(doc))  # JSON is YAML
    return path


def _headless_step(path: Path, duration: float) -> dict:
    """``simulate``'s summary: it honours the fault section (lockstep equals it)."""
    from sliding_force.core.simulation import simulate, summary

    return summary(simulate(load_scenario(path, {"simulation.duration": duration})))


def test_stiffness_step_x10_reconverges_headless(tmp_path):
    """The same step headless (the loop the nodes run, test_nodes_agreement.py): damped 1 %
    of critical, K̂_e is within 1 % of the stepped 10⁴ N/m by 8 s; undamped it stays bounded
    within 40 % at 12 s."""
    for damping, duration, within in ((2.0, 8.0, 0.01), (0.0, 12.0, 0.4)):
        got = _headless_step(_step_scenario(tmp_path, damping), duration)
        assert not got["diverged"]
        k_hat = [got["stiffness_estimate"][0][0], got["stiffness_estimate"][1][1]]
        assert all(abs(k / 1.0e4 - 1.0) < within for k in k_hat), (damping, k_hat)


# slow, both: a stiffness step through the two nodes equal to simulate runs in the default
# suite (test_nodes_agreement.py, faults_sliding), and its re-convergence headless (above);
# these are the long lockstep runs of the same (12 s and 8 s)
@pytest.mark.slow
@pytest.mark.parametrize("damping, duration", [(0.0, 12.0), (2.0, 8.0)])
def test_stiffness_step_x10_mid_run(tmp_path, damping, duration):
    """Example 1, K_e 1000 → 10⁴ N/m at t = 2 s. The loop stays stable in both cases. With
    the published undamped environment (C_e = 0, 12 s of model time) the step puts 0.45 J
    into the environment's own mass-spring mode (1 kg, 16 Hz), which force control leaves
    nearly undamped: K̂_e keeps wandering about 10⁴ (headless, t = 4..30 s: 0.76..1.36·10⁴,
    F_s 2.2..11.0 N; 1.6 % / 1.3 % off at t = 12 s). With C_e = 2 N·s/m (1 % of critical)
    it re-converges within 1 %: 8 s of model time, as headless K̂_e is within 1 % from
    t = 5.72 s on (0.019 % at 8 s, 0.0003 % at 12 s)."""
    path = _step_scenario(tmp_path, damping)
    r = cli(next_domain(), "run", "--scenario", str(path), "--mode", "lockstep",
            "--duration", f"{duration:g}", "--json", timeout=120)
    assert r.returncode == 0, r.stderr
    got = json.loads(r.stdout)
    assert not got["diverged"]
    assert "fault stiffness started at t=2.0000 s" in r.stderr
    k_hat = [got["stiffness_estimate"][0][0], got["stiffness_estimate"][1][1]]
    if damping == 0.0:
        assert all(abs(k / 1.0e4 - 1.0) < 0.4 for k in k_hat), k_hat  # bounded, not 1 %
    else:
        assert all(abs(k / 1.0e4 - 1.0) < 0.01 for k in k_hat), k_hat
    # lockstep equals the headless loop with the same step (stated tolerance 1e-9)
    want = _headless_step(path, duration)
    assert k_hat == pytest.approx([want["stiffness_estimate"][0][0],
                                   want["stiffness_estimate"][1][1]], rel=1e-9)
    # K̂_e's error is against the stepped truth, in both (the run does not record: its
    # monitor takes K_e from the plant because the scenario has a step)
    assert got["stiffness_true"] == want["stiffness_true"] == [[1.0e4, 0.0], [0.0, 1.0e4]]
    for key in ("stiffness_error_pct", "stiffness_error_mean_pct", "stiffness_error_max_pct"):
        assert got[key] == pytest.approx(want[key], rel=1e-9), key
        if damping > 0.0:
            assert want[key] < 1.0, (key, want[key])


# -- (d) soak -------------------------------------------------------------------------------
def _rss_mb(pid: int) -> float:
    for line in Path(f"/proc/{pid}/status").read_text().splitlines():
        if line.startswith("VmRSS:"):
            return int(line.split()[1]) / 1024.0
    raise AssertionError(f"no VmRSS for {pid}")


def _cpu_s(pid: int) -> float:
    fields = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


def _slope(points: list[tuple[float, float]]) -> float:
    n = len(points)
    mx = sum(p[0] for p in points) / n
    my = sum(p[1] for p in points) / n
    sxx = sum((p[0] - mx) ** 2 for p in points)
    return sum((p[0] - mx) * (p[1] - my) for p in points) / sxx


def _cmdline(pid: int) -> str:
    return Path(f"/proc/{pid}/cmdline").read_bytes().replace(b"\0", b" ").decode()


@pytest.mark.skipif(SOAK_S <= 0, reason="SLIDING_FORCE_SOAK_S=0")
def test_lockstep_soak_no_growth_in_memory_or_cost():
    """RSS of each node sampled every SAMPLE_EVERY_S: after WARMUP_S of model time the slope
    is < 1 MB per minute (of model time) and the growth first→last sample < 5 MB; from
    COST_SOAK_S on, node CPU time per model second and the model-time rate in the last fifth
    within 25 % of the second fifth (the first holds start-up); `run`'s own RSS stays under
    RUN_RSS_MAX_MB."""
    d = next_domain()
    run = start_cli(d, "run", "--scenario", str(EXAMPLE1), "--mode", "lockstep",
                    "--duration", f"{SOAK_S:g}", "--json")
    progress: list[tuple[float, float]] = []  # (wall s, model s) from `run: t = …`
    err_lines: list[str] = []

    def read_err() -> None:
        for line in run.stderr:
            err_lines.append(line)
            if line.startswith("run: t ="):
                progress.append((time.monotonic(), float(line.split()[3])))

    kids: list[int] = []
    try:
        wait_for_line(run.stderr, "loop closed", 60)
        threading.Thread(target=read_err, daemon=True).start()
        kids = children(run.pid)
        names = {p: ("plant" if " plant_sim " in _cmdline(p) else "controller") for p in kids}
        t0 = time.monotonic()
        # (model min, MB) and (wall min, model s, CPU s) per node
        rss: dict[str, list[tuple[float, float]]] = {n: [] for n in names.values()}
        cpu: dict[str, list[tuple[float, float, float]]] = {n: [] for n in names.values()}
        run_rss: list[float] = []
        while run.poll() is None:
            now = (time.monotonic() - t0) / 60.0
            model = progress[-1][1] if progress else 0.0
            for pid, name in names.items():
                if alive(pid):
                    try:
                        rss[name].append((model / 60.0, _rss_mb(pid)))
                        cpu[name].append((now, model, _cpu_s(pid)))
                    except (OSError, AssertionError):
                        pass
            try:
                run_rss.append(_rss_mb(run.pid))
            except (OSError, AssertionError):
                pass
            try:  # the next sample, or at once when the run ends
                run.wait(SAMPLE_EVERY_S)
            except subprocess.TimeoutExpired:
                pass
        out = run.stdout.read()
        assert run.returncode == 0, "".join(err_lines[-20:])
        report = {"wall_min": (time.monotonic() - t0) / 60.0, "soak_s": SOAK_S,
                  "run_rss_first_mb": run_rss[0], "run_rss_max_mb": max(run_rss),
                  "run_rss_last_mb": run_rss[-1]}
        for name in rss:
            pts = [p for p in rss[name] if p[0] >= WARMUP_S / 60.0] or rss[name]
            slope = _slope(pts) if len(pts) > 2 else 0.0
            grow = pts[-1][1] - pts[0][1]
            report[name] = {"rss_first_mb": rss[name][0][1], "rss_last_mb": rss[name][-1][1],
                            "slope_mb_per_min": slope, "growth_after_warmup_mb": grow}
            c = cpu[name]
            fifth = max(1, len(c) // 5)
            a, b = c[fifth], c[2 * fifth]
            y, z = c[-fifth - 1], c[-1]
            early = (b[2] - a[2]) / max(1e-9, b[1] - a[1])
            late = (z[2] - y[2]) / max(1e-9, z[1] - y[1])
            report[name]["cpu_per_model_s_early"] = early
            report[name]["cpu_per_model_s_late"] = late
            report[name]["cpu_late_over_early"] = late / early  # goal <= 1.02 (issue 27)
        fifth = max(1, len(progress) // 5)
        pa, pb = progress[fifth], progress[2 * fifth]
        py, pz = progress[-fifth - 1], progress[-1]
        report["rate_early"] = (pb[1] - pa[1]) / (pb[0] - pa[0])
        report["rate_late"] = (pz[1] - py[1]) / (pz[0] - py[0])
        report["rate_late_over_early"] = report["rate_late"] / report["rate_early"]
        got = json.loads(out)
        report["plant_latency_us"] = got["ros"]["latency_us"]
        report["run_buffered_max"] = got["ros"]["buffered_max"]
        print("soak:", json.dumps(report))
        for name in ("plant", "controller"):
            r = report[name]
            assert r["slope_mb_per_min"] < 1.0, report
            assert r["growth_after_warmup_mb"] < 5.0, report
            if SOAK_S >= COST_SOAK_S:
                assert r["cpu_per_model_s_late"] < 1.25 * r["cpu_per_model_s_early"], report
        if SOAK_S >= COST_SOAK_S:
            assert report["rate_late"] > 0.75 * report["rate_early"], report
        assert report["run_rss_max_mb"] < RUN_RSS_MAX_MB, report
    finally:
        if run.poll() is None:
            run.kill()
        kill_all(kids)
