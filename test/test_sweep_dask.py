"""Sweeps on a real Dask LocalCluster: the same rows as the local run, resumed from the same
folder, every point exactly once when a worker is killed mid-sweep; margins by bisection."""

from __future__ import annotations

import csv
import json
import os
import signal
from pathlib import Path

import pytest

from helpers import SCENARIOS
from sliding_force.cli.main import main as cli_main
from sliding_force.core.scenario import load_scenario
from sliding_force.core.simulation import simulate
from sliding_force.sweep import load_spec, run_sweep
from sliding_force.sweep.backends import DaskBackend, parse_dask
from sliding_force.sweep.runner import POINTS_FILE


def _spec(tmp_path: Path, stiffness: list[float], duration: float, extra: str = "") -> Path:
    p = tmp_path / "spec.yaml"
    p.write_text(f"base: {SCENARIOS / 'example1.yaml'}\nduration: {duration}\nwindow: 0.5\n"
                 "controllers:\n  sliding: {controller.type: sliding}\n"
                 "  pi: {controller.type: pi}\n"
                 f"grid:\n  environment.stiffness: {stiffness}\n"
                 "  environment.damping: [0.0, 20.0]\n" + extra)
    return p


def _without_wall(rows: list[dict]) -> list[dict]:
    return [{k: v for k, v in r.items() if k != "wall_time_s"} for r in rows]


def _keys_in(out: Path) -> list[str]:
    return [json.loads(x)["key"] for x in (out / POINTS_FILE).read_text().splitlines() if x]


def test_dask_rows_equal_the_local_run_and_resume_from_its_folder(tmp_path: Path):
    spec = load_spec(_spec(tmp_path, [1.0e3, 1.0e4], 1.0))
    local = run_sweep(spec, tmp_path / "local", workers=2, progress=False, maps=False)
    out = tmp_path / "dask"
    out.mkdir()
    lines = (tmp_path / "local" / POINTS_FILE).read_text().splitlines()
    (out / POINTS_FILE).write_text("\n".join(lines[:3]) + "\n")   # a sweep stopped after 3
    with DaskBackend("local:2") as backend:
        assert backend.workers == 2
        res = run_sweep(spec, out, progress=False, maps=False, backend=backend, batch_size=1)
    assert (res.computed, res.skipped) == (len(spec.points) - 3, 3)
    assert _without_wall(res.rows) == _without_wall(local.rows)
    assert sorted(_keys_in(out)) == sorted(p.key for p in spec.points)


def test_a_worker_killed_mid_sweep_leaves_every_point_exactly_once(tmp_path: Path):
    spec = load_spec(_spec(tmp_path, [3.0e2, 1.0e3, 3.0e3, 1.0e4, 3.0e4, 1.0e5], 4.0))
    out = tmp_path / "out"
    killed: list[tuple[int, int]] = []
    with DaskBackend("local:2") as backend:
        client = backend.client
        pids = client.run(os.getpid)

        def kill_one(_row: dict) -> None:
            if killed:
                return
            busy = [a for a, keys in client.processing().items() if keys and a in pids]
            if busy:
                killed.append((pids[busy[0]], len(client.processing()[busy[0]])))
                os.kill(pids[busy[0]], signal.SIGKILL)

        res = run_sweep(spec, out, progress=False, maps=False, backend=backend,
                        batch_size=1, on_result=kill_one)
    assert killed and killed[0][1] >= 1, "no worker was busy when the first point came back"
    with pytest.raises(ProcessLookupError):
        os.kill(killed[0][0], 0)
    keys = _keys_in(out)
    assert len(keys) == len(set(keys)) == len(spec.points) == res.computed
    assert all(r["stability"] for r in res.rows)


def test_cli_dask_local_with_json_log(tmp_path: Path, capsys):
    spec = _spec(tmp_path, [1.0e3], 0.5)
    log = tmp_path / "events.jsonl"
    code = cli_main(["sweep", str(spec), "--dask", "local:1", "--out", str(tmp_path / "o"),
                     "--quiet", "--no-maps", "--log-json", str(log)])
    assert code == 0
    events = [json.loads(x) for x in log.read_text().splitlines()]
    kinds = [e["event"] for e in events]
    assert kinds[0] == "start" and kinds[-1] == "done" and kinds.count("point") == 4
    assert "Dask LocalCluster tcp://127.0.0.1:" in events[0]["backend"]
    assert "computed 4" in capsys.readouterr().out


@pytest.mark.parametrize("bad", ["local:0", "local:x", "udp://a:1", "tcp://nohost"])
def test_bad_dask_addresses_are_refused(bad: str, tmp_path: Path, capsys):
    with pytest.raises(ValueError):
        parse_dask(bad)
    assert cli_main(["sweep", str(_spec(tmp_path, [1.0e3], 0.5)), "--dask", bad]) == 2
    assert "--dask" in capsys.readouterr().err


def test_margin_is_the_last_stable_factor_of_a_bisection(tmp_path: Path):
    extra = "margin: {key: estimator.gamma, bracket: [0.1, 100.0], steps: 4}\n"
    p = tmp_path / "m.yaml"
    p.write_text(f"base: {SCENARIOS / 'example1.yaml'}\nduration: 1.0\nwindow: 0.5\n"
                 "grid:\n  environment.stiffness: [1.0e3, 3.0e3]\n" + extra)
    spec = load_spec(p)
    res = run_sweep(spec, tmp_path / "out", workers=1, progress=False)
    step = 100.0 ** (1 / 2 ** 4)   # the bracket after four bisections
    for row in res.rows:
        up = float(row["margin_up"])
        assert 1.0 <= up < 100.0 and float(row["margin_down"]) == 0.1
        gamma = 400.0   # example1.yaml
        ok = load_scenario(SCENARIOS / "example1.yaml", {
            "environment.stiffness": row["environment.stiffness"], "estimator.gamma": gamma * up})
        bad = load_scenario(SCENARIOS / "example1.yaml", {
            "environment.stiffness": row["environment.stiffness"],
            "estimator.gamma": gamma * up * step * 1.0001})
        assert not simulate(ok, duration=1.0).diverged
        assert simulate(bad, duration=1.0).diverged
    header = (tmp_path / "out" / "results.csv").read_text().splitlines()[0].split(",")
    assert header[-2:] == ["margin_down", "margin_up"]
    assert (tmp_path / "out" / "maps" / "margin_up.png").exists()
    with (tmp_path / "out" / "results.csv").open() as fh:
        assert len(list(csv.DictReader(fh))) == 2
