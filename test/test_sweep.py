"""Sweeps: points agree with single simulate runs, resume redoes nothing, bad specs are
refused naming the file and the key, and the worker count never changes a result."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from helpers import SCENARIOS
from sliding_force.cli.main import main as cli_main
from sliding_force.core.scenario import load_scenario
from sliding_force.core.simulation import simulate, summary
from sliding_force.sweep import SweepSpecError, load_spec, run_sweep
from sliding_force.sweep.runner import POINTS_FILE

SPEC = f"""\
base: {SCENARIOS / 'example1.yaml'}
duration: 1.0
window: 0.5
controllers:
  sliding: {{controller.type: sliding}}
  pi: {{controller.type: pi}}
grid:
  environment.stiffness: [1.0e3, 1.0e4]
"""


@pytest.fixture
def spec_file(tmp_path: Path) -> Path:
    p = tmp_path / "small.yaml"
    p.write_text(SPEC)
    return p


def test_each_point_agrees_with_a_single_simulate_run(spec_file: Path, tmp_path: Path):
    spec = load_spec(spec_file)
    assert len(spec.points) == 4
    res = run_sweep(spec, tmp_path / "out", workers=2, progress=False, maps=False)
    assert res.computed == 4 and res.skipped == 0
    for row in res.rows:
        ctrl = {"sliding": "sliding", "pi": "pi"}[row["controller"]]
        sc = load_scenario(SCENARIOS / "example1.yaml", {
            "controller.type": ctrl, "environment.stiffness": row["environment.stiffness"]})
        s = summary(simulate(sc, duration=1.0), window=0.5)
        for i, ax in enumerate(s["axes"]):
            a = "xy"[i]
            assert row[f"sse_{a}_pct"] == ax["steady_state_error_pct"]
            assert row[f"settling_{a}_s"] == ax["settling_time_s"]
            assert row[f"chattering_{a}_N"] == ax["chattering_pp_N"]
        assert row["diverged"] == s["diverged"]
    csv = (tmp_path / "out" / "results.csv").read_text().splitlines()
    assert len(csv) == 5 and csv[0].startswith("index,key,controller,environment.stiffness")


def test_resume_redoes_nothing_and_fills_only_the_gaps(spec_file: Path, tmp_path: Path):
    spec = load_spec(spec_file)
    out = tmp_path / "out"
    first = run_sweep(spec, out, workers=2, progress=False, maps=False)
    again = run_sweep(spec, out, workers=2, progress=False, maps=False)
    assert (again.computed, again.skipped) == (0, 4)
    assert again.rows == first.rows
    # an interrupted run: two points finished, the third torn mid-write
    lines = (out / POINTS_FILE).read_text().splitlines()
    (out / POINTS_FILE).write_text("\n".join(lines[:2]) + "\n" + lines[2][:40])
    seen: list[str] = []
    part = run_sweep(spec, out, workers=1, progress=False, maps=False,
                     on_result=lambda r: seen.append(r["key"]))
    assert (part.computed, part.skipped) == (2, 2)
    done_before = {json.loads(x)["key"] for x in lines[:2]}
    assert set(seen) == {p.key for p in spec.points} - done_before
    assert [r["sse_x_pct"] for r in part.rows] == [r["sse_x_pct"] for r in first.rows]


def test_point_keys_are_stable_and_distinct(spec_file: Path):
    a, b = load_spec(spec_file), load_spec(spec_file)
    assert [p.key for p in a.points] == [p.key for p in b.points]
    assert len({p.key for p in a.points}) == 4


@pytest.mark.parametrize("edit, message", [
    ("grid:\n", "gird:\n"),
    ("duration: 1.0", "durations: 1.0"),
    ("environment.stiffness: [1.0e3", "environment.stifness: [1.0e3"),
    ("{controller.type: pi}", "{controller.typ: pi}"),
    ("{controller.type: pi}", "{controller.type: pid}"),
    ("[1.0e3, 1.0e4]", "{log: [1.0e3, 1.0e4], m: 3}"),
    ("[1.0e3, 1.0e4]", "[-1.0e3, 1.0e4]"),
])
def test_bad_spec_is_rejected_naming_the_file_and_the_key(tmp_path: Path, edit: str,
                                                          message: str):
    p = tmp_path / "bad.yaml"
    p.write_text(SPEC.replace(edit, message))
    with pytest.raises(SweepSpecError) as exc:
        load_spec(p)
    text = str(exc.value)
    assert text.startswith(str(p)), text
    key = {"gird:\n": "gird", "durations: 1.0": "durations",
           "environment.stifness: [1.0e3": "grid.environment.stifness",
           "{controller.typ: pi}": "controllers.pi.controller.typ",
           "{controller.type: pid}": "controllers.pi.controller.type",
           "{log: [1.0e3, 1.0e4], m: 3}": "grid.environment.stiffness.m",
           "[-1.0e3, 1.0e4]": "environment"}[message]
    assert f": {key}" in text, text


def test_cli_reports_a_bad_spec(tmp_path: Path, capsys):
    p = tmp_path / "bad.yaml"
    p.write_text(SPEC + "extra: 1\n")
    assert cli_main(["sweep", str(p)]) == 2
    err = capsys.readouterr().err
    assert "bad.yaml: extra: unknown key" in err


def test_cli_sweep_writes_table_and_maps(tmp_path: Path, capsys):
    p = tmp_path / "s.yaml"
    p.write_text(SPEC.replace("duration: 1.0", "duration: 0.6"))
    out = tmp_path / "o"
    assert cli_main(["sweep", str(p), "--workers", "2", "--out", str(out)]) == 0
    assert (out / "results.csv").exists()
    assert {x.name for x in (out / "maps").iterdir()} == {
        "steady_state_error.png", "settling_time.png", "chattering.png", "stability.png"}
    assert "computed 4" in capsys.readouterr().out


def test_random_sample_is_seeded(tmp_path: Path):
    p = tmp_path / "r.yaml"
    p.write_text(f"base: {SCENARIOS / 'example1.yaml'}\nduration: 1.0\nrandom:\n  n: 5\n"
                 "  seed: 3\n  params:\n    environment.stiffness: {log_uniform: [1.0e2, 1.0e5]}\n"
                 "    controller.type: {choice: [pi, admittance]}\n")
    a, b = load_spec(p), load_spec(p)
    assert [pt.swept for pt in a.points] == [pt.swept for pt in b.points]
    assert {pt.controller for pt in a.points} <= {"pi", "admittance"}
    assert all(1e2 <= pt.swept["environment.stiffness"] <= 1e5 for pt in a.points)


def test_one_and_two_workers_give_the_same_rows(spec_file: Path, tmp_path: Path):
    """Workers change only where and when a point runs, never its result."""
    spec = load_spec(spec_file)
    a = run_sweep(spec, tmp_path / "a", workers=1, progress=False, maps=False)
    b = run_sweep(spec, tmp_path / "b", workers=2, progress=False, maps=False, batch_size=1)
    for ra, rb in zip(a.rows, b.rows, strict=True):
        assert {k: v for k, v in ra.items() if k != "wall_time_s"} == \
            {k: v for k, v in rb.items() if k != "wall_time_s"}


def test_cli_refuses_an_out_folder_that_is_not_a_sweeps(tmp_path: Path, capsys):
    """Issue 15: a folder holding someone's results.csv is not resumed into."""
    p = tmp_path / "s.yaml"
    p.write_text(SPEC)
    out = tmp_path / "theirs"
    out.mkdir()
    (out / "results.csv").write_text("the user's own table\n")
    assert cli_main(["sweep", str(p), "--out", str(out)]) == 2
    assert "is not a sweep output folder" in capsys.readouterr().err
    assert [x.name for x in out.iterdir()] == ["results.csv"]
    assert (out / "results.csv").read_text() == "the user's own table\n"
