"""The worst-case tuner: seeded and reproducible, resumes from its last generation, ranks
divergence last, writes a loadable tuned scenario, and validates it through the nodes."""

from __future__ import annotations

import json
import math
import subprocess
import sys
import time
from pathlib import Path
from types import SimpleNamespace

import pytest

from helpers import SCENARIOS
from sliding_force.cli.main import main as cli_main
from sliding_force.core.scenario import load_scenario
from sliding_force.sweep import SweepSpecError
from sliding_force.sweep.backends import LocalBackend
from sliding_force.tune import load_tune_spec, tune
from sliding_force.tune.runner import DIVERGED_RANK, Evaluation, scenario_cost

SPEC = f"""\
name: small
base: {SCENARIOS / 'example1.yaml'}
duration: 1.0
window: 0.5
fixed: {{sensor.noise_std: 0.01}}
scenarios:
  environment.stiffness: [1.0e3, 3.0e3]
params:
  controller.delta: {{bounds: [30.0, 3000.0]}}
  estimator.gamma: {{bounds: [40.0, 4000.0], scale: log}}
optimizer: {{popsize: 4, generations: 2, sigma0: 0.3, seed: 3}}
margin: {{bracket: [0.5, 2.0], steps: 1}}
"""


@pytest.fixture
def spec_file(tmp_path: Path) -> Path:
    p = tmp_path / "tune.yaml"
    p.write_text(SPEC)
    return p


def _history(out: Path) -> list[dict]:
    return [json.loads(x) for x in (out / "history.jsonl").read_text().splitlines()]


def test_a_tune_is_reproducible_and_resumes_from_its_last_generation(spec_file: Path,
                                                                     tmp_path: Path):
    spec = load_tune_spec(spec_file)
    with LocalBackend(1) as b:
        full = tune(spec, tmp_path / "a", b, progress=False)
        again = tune(spec, tmp_path / "b", b, progress=False)
        tune(spec, tmp_path / "c", b, generations=1, progress=False)   # "killed" after gen 1
        resumed = tune(spec, tmp_path / "c", b, progress=False)
    assert len(full.history) == 2
    for other in (again, resumed):
        assert [h["best_design"] for h in other.history] == [h["best_design"]
                                                              for h in full.history]
        assert other.best.design == full.best.design and other.best.costs == full.best.costs
    assert _history(tmp_path / "c") == _history(tmp_path / "a")
    # the tuned design is no worse than the hand design on the set, and inside the bounds
    assert full.best.worst <= full.hand.worst
    for p in spec.params:
        assert p.lo <= full.best.design[p.name] <= p.hi
        m = full.margins[p.name]
        assert 0.5 <= m["margin_down"] <= 1.0 <= m["margin_up"] <= 2.0


def test_divergence_is_an_infinite_cost_ranked_behind_every_finite_one():
    ok = {"diverged": False, "sse_x_pct": 0.5, "sse_y_pct": 0.2, "settling_x_s": None,
          "settling_y_s": 1.0, "chattering_x_N": 0.1, "chattering_y_N": 0.3}
    w = {"steady_state_error_pct": 1.0, "settling_time_s": 2.0, "chattering_N": 10.0}
    assert scenario_cost(ok, w, duration=4.0) == pytest.approx(0.5 + 2 * 4.0 + 10 * 0.3)
    bad = {"diverged": True, "diverged_at_s": 0.5}
    assert scenario_cost(bad, w, 4.0) == math.inf
    finite = Evaluation({}, [1e8, 3.0], [ok, ok])
    one = Evaluation({}, [math.inf, 3.0], [bad, ok])
    two = Evaluation({}, [math.inf, math.inf], [bad, bad])
    assert finite.rank(4.0) < DIVERGED_RANK < one.rank(4.0) < two.rank(4.0)
    assert one.worst == math.inf and one.diverged == 1


@pytest.mark.parametrize("edit, key", [
    ("  nosuch.name: {bounds: [1, 2]}\n", "params.nosuch.name"),
    ("  controller.type: {bounds: [1, 2]}\n", "params.controller.type"),
    ("  estimator.mu: {bounds: [2.0, 1.0]}\n", "params.estimator.mu.bounds"),
    ("  environment.stiffness: {bounds: [1.0, 2.0]}\n", "params.environment.stiffness"),
])
def test_bad_tune_spec_names_the_file_and_the_key(tmp_path: Path, edit: str, key: str):
    p = tmp_path / "bad.yaml"
    p.write_text(SPEC.replace("params:\n", "params:\n" + edit))
    with pytest.raises(SweepSpecError) as exc:
        load_tune_spec(p)
    assert str(p) in str(exc.value) and key in str(exc.value)


def test_cli_tune_on_dask_writes_a_loadable_tuned_scenario_and_validates_it_in_lockstep(
        spec_file: Path, tmp_path: Path, capsys):
    out = tmp_path / "out"
    log = tmp_path / "events.jsonl"
    code = cli_main(["tune", str(spec_file), "--out", str(out), "--dask", "local:2",
                     "--generations", "1", "--quiet", "--log-json", str(log)])
    assert code == 0, capsys.readouterr().err
    text = (out / "tuned.yaml").read_text()
    assert "# tuned (hand 300" in text and "# Tuned: controller.delta, estimator.gamma" in text
    report = json.loads((out / "report.json").read_text())
    sc = load_scenario(out / "tuned.yaml")
    tuned = {p["name"]: p["tuned"] for p in report["params"]}
    assert sc.values["controller.delta"] == tuned["controller.delta"]
    assert sc.values["estimator.gamma"] == tuned["estimator.gamma"]
    v = report["validation"]
    assert v["exit_code"] in (0, 3) and v["equal"] is True   # 3: example 1's claims need > 1 s
    assert (out / "convergence.png").stat().st_size > 0
    assert "margin down" in (out / "report.md").read_text()
    events = [json.loads(x)["event"] for x in log.read_text().splitlines()]
    assert events == ["start", "generation", "done", "validation"]


def test_cli_tune_refuses_a_folder_that_is_not_a_tunes(spec_file: Path, tmp_path: Path, capsys):
    out = tmp_path / "theirs"
    out.mkdir()
    (out / "report.md").write_text("the user's own notes\n")
    assert cli_main(["tune", str(spec_file), "--out", str(out), "--quiet"]) == 2
    assert "is not a tune output folder" in capsys.readouterr().err
    assert [x.name for x in out.iterdir()] == ["report.md"]


def test_a_tune_killed_mid_run_goes_on_from_its_last_generation(spec_file: Path,
                                                               tmp_path: Path):
    spec = load_tune_spec(spec_file)
    with LocalBackend(1) as b:
        ref = tune(spec, tmp_path / "ref", b, generations=6, progress=False)
    out = tmp_path / "killed"
    proc = subprocess.Popen([sys.executable, "-m", "sliding_force.cli.main", "tune",
                             str(spec_file), "--out", str(out), "--workers", "1",
                             "--generations", "6", "--no-validate", "--quiet"],
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    hist = out / "history.jsonl"
    deadline = time.monotonic() + 120
    while proc.poll() is None and time.monotonic() < deadline and not (
            hist.exists() and hist.read_text().count("\n") >= 1):
        time.sleep(0.01)
    proc.kill()
    proc.wait()
    done_at_kill = hist.read_text().count("\n")
    assert 1 <= done_at_kill < 6, "the tune was not killed between generations 1 and 6"
    assert cli_main(["tune", str(spec_file), "--out", str(out), "--workers", "1",
                     "--generations", "6", "--no-validate", "--quiet"]) == 0
    assert _history(out) == _history(tmp_path / "ref")
    report = json.loads((out / "report.json").read_text())
    assert {p["name"]: p["tuned"] for p in report["params"]} == ref.best.design


def test_constraints_rank_an_infeasible_design_after_every_feasible_one() -> None:
    """A design that breaks a constraint in one scenario ranks past any feasible design,
    and before any diverging one; the bound ``hand`` is the hand design's own value."""
    from sliding_force.tune.runner import INFEASIBLE_RANK, violation

    row = {"diverged": False, "effort_pp_1_Nm": 0.5, "effort_pp_2_Nm": 2.0}
    assert violation(row, {"effort_pp_Nm": 1.0}, 1.0) == pytest.approx(1.0)  # (2 − 1)/1
    assert violation(row, {"effort_pp_Nm": 2.0}, 1.0) == 0.0
    ok = Evaluation({}, [5.0], [row], [0.0])
    bad = Evaluation({}, [0.1], [row], [0.3])
    gone = Evaluation({}, [math.inf], [{"diverged": True, "diverged_at_s": 0.5}], [0.0])
    assert ok.rank(1.0) < INFEASIBLE_RANK < bad.rank(1.0) < DIVERGED_RANK < gone.rank(1.0)


def test_where_the_hand_design_diverged_its_largest_value_elsewhere_bounds() -> None:
    """A constraint ``hand`` in a cell where the hand design diverged is not vacuous: it is
    the hand design's largest value over the cells where it ran (times the factor)."""
    from sliding_force.tune.runner import constraint_bounds

    spec = SimpleNamespace(constraints={"effort_pp_Nm": ("hand", 2.0),
                                        "environment_velocity_pp": ("abs", 1e-3)},
                           duration=1.0)
    rows = [{"diverged": False, "effort_pp_1_Nm": 0.5, "effort_pp_2_Nm": 0.1},
            {"diverged": True, "diverged_at_s": 0.2},
            {"diverged": False, "effort_pp_1_Nm": 0.2, "effort_pp_2_Nm": 0.3}]
    b = constraint_bounds(spec, rows)
    assert [x["effort_pp_Nm"] for x in b] == pytest.approx([1.0, 1.0, 0.6])
    assert {x["environment_velocity_pp"] for x in b} == {1e-3}


def test_a_tune_keeps_its_winner_within_the_hand_designs_effort(spec_file: Path,
                                                               tmp_path: Path) -> None:
    """With the default constraints (effort and ẋ_e peak-to-peak no worse than the hand
    design's in every scenario) the winner is feasible, nowhere worse than the hand design
    in either, and checked on the validation seeds."""
    spec = load_tune_spec(spec_file)
    assert spec.constraints == {"effort_pp_Nm": ("hand", 1.0),
                                "environment_velocity_pp": ("hand", 1.0)}
    with LocalBackend(1) as b:
        res = tune(spec, tmp_path / "c", b, progress=False)
    assert res.best.feasible
    from sliding_force.tune.runner import worse_than_hand

    worse = worse_than_hand(res.hand, res.best, spec.duration)
    assert "effort_pp_Nm" not in worse and "environment_velocity_pp" not in worse
    hand_u, best_u = res.unseen
    assert len(best_u.rows) == 2 * len(spec.validation_seeds)
    assert {r["key"] for r in best_u.rows}.isdisjoint({r["key"] for r in res.best.rows})
