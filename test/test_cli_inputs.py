"""Issue 15, one test per row: no command loses a user's file, reports a wrong result as a
success, lets a bad flag through or shows a traceback (docs/reliability.md, "Bad input").

Everything runs in-process through the CLI's ``main(argv)``; nothing starts ROS nodes.
"""

from __future__ import annotations

import json
import os
import shutil
from pathlib import Path

import numpy as np
import pytest

from helpers import SCENARIOS
from sliding_force.bag import BagWriter, read_messages
from sliding_force.bag.headless import write_result_bag
from sliding_force.bag.suite import SCENARIO_TOPIC
from sliding_force.cli.main import main as cli
from sliding_force.core.scenario import load_scenario
from sliding_force.core.simulation import SimResult, simulate, summary

EXAMPLE1 = SCENARIOS / "example1.yaml"
PAPER1 = SCENARIOS / "paper_example1.yaml"  # leaves physical bounds at t ≈ 0.38 s


def tree(root: Path) -> dict[str, tuple[int, int]]:
    """(size, mtime ns) of every file and folder under ``root``: what a refusal must keep."""
    return {str(p.relative_to(root)): (p.stat().st_size if p.is_file() else 0,
                                       p.stat().st_mtime_ns)
            for p in sorted(root.rglob("*"))}


def one_line_error(err: str) -> str:
    lines = [ln for ln in err.splitlines() if ln.strip()]
    assert len(lines) == 1, err
    assert "Traceback" not in err
    return lines[0]


@pytest.fixture(scope="module")
def short_bag(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """0.5 s of example 1 written by simulate's bag writer in 32 KiB chunks (several)."""
    r = simulate(load_scenario(EXAMPLE1), duration=0.5)
    return write_result_bag(r, tmp_path_factory.mktemp("bags") / "ex1", chunk_size=1 << 15)


# -- 1. data loss ----------------------------------------------------------------------------

def test_simulate_refuses_to_replace_a_foreign_bag_folder(tmp_path: Path, capsys) -> None:
    out = tmp_path / "results"
    (out / "bag").mkdir(parents=True)
    (out / "bag" / "notes.txt").write_text("the user's own notes")
    before = tree(tmp_path)
    for extra in ([], ["--force"]):  # --force replaces only this project's own outputs
        assert cli(["simulate", str(EXAMPLE1), "--duration", "0.05", "--out", str(out),
                    *extra]) == 2
        line = one_line_error(capsys.readouterr().err)
        assert f"{out / 'bag'} exists and is not a sliding_force output" in line
        assert tree(tmp_path) == before


def test_simulate_replaces_its_own_outputs_only_with_force(tmp_path: Path, capsys) -> None:
    out = tmp_path / "o"
    argv = ["simulate", str(EXAMPLE1), "--duration", "0.05", "--out", str(out)]
    assert cli(argv) == 3  # 0.05 s cannot meet example 1's claims
    first = tree(tmp_path)
    assert cli(argv) == 2
    assert "pass --force to replace it" in one_line_error(capsys.readouterr().err)
    assert tree(tmp_path) == first
    assert cli([*argv, "--force"]) == 3
    assert sorted(p.name for p in out.iterdir()) == ["bag", "figure.png", "timeseries.csv"]
    assert sorted(p.name for p in (out / "bag").iterdir()) == ["bag_0.mcap", "metadata.yaml"]


def test_plot_writes_beside_the_bag_never_into_it(short_bag: Path, tmp_path: Path,
                                                  capsys) -> None:
    bag = tmp_path / "ex1"
    shutil.copytree(short_bag, bag)
    inside = tree(bag)
    assert cli(["plot", str(bag)]) == 3  # complete, but 0.5 s cannot meet the claims
    assert tree(bag) == inside
    assert (tmp_path / "ex1.png").is_file()
    cap = capsys.readouterr()
    assert f"figure: {tmp_path / 'ex1.png'}" in cap.out and "NOT met" in cap.out
    assert "WARNING" not in cap.err  # the bag states its outcome: nothing is missing


def test_run_record_into_an_existing_bag_is_refused_before_anything_starts(
        short_bag: Path, capsys) -> None:
    before = tree(short_bag)
    assert cli(["run", "--scenario", str(EXAMPLE1), "--record", str(short_bag)]) == 2
    assert "refusing to overwrite" in one_line_error(capsys.readouterr().err)
    assert tree(short_bag) == before


# -- 2. wrong results reported as success ----------------------------------------------------

def test_plot_of_a_truncated_bag_says_so_and_meets_no_claim(short_bag: Path, tmp_path: Path,
                                                            capsys) -> None:
    bag = tmp_path / "cut"
    bag.mkdir()
    data = (short_bag / "ex1_0.mcap").read_bytes()
    (bag / "cut_0.mcap").write_bytes(data[: len(data) // 2])
    assert cli(["plot", str(bag), "--json", "-o", str(tmp_path / "f.png")]) == 3
    cap = capsys.readouterr()
    assert "WARNING:" in cap.err and "truncated" in cap.err and "Traceback" not in cap.err
    got = json.loads(cap.out)
    assert any(p.startswith("truncated:") for p in got["incomplete"])
    assert set(got["claims_met"].values()) == {None}
    assert cli(["plot", str(bag), "-o", str(tmp_path / "g.png")]) == 3
    text = capsys.readouterr().out
    assert "INCOMPLETE DATA, claims unverified" in text and "unverified" in text
    assert " met" not in text.replace("unverified", "")


def test_plot_of_a_bag_without_a_wrench_topic_is_incomplete(short_bag: Path, tmp_path: Path,
                                                            capsys) -> None:
    bag = tmp_path / "js_only"
    keep = (SCENARIO_TOPIC, "/joint_states")
    with BagWriter(bag) as w:
        w.add_topic(SCENARIO_TOPIC, "std_msgs/msg/String")
        w.add_topic("/joint_states", "sensor_msgs/msg/JointState")
        for m in read_messages(short_bag, topics=list(keep), decode=False):
            w.write(m.topic, m.data, m.log_time_ns)
    assert cli(["plot", str(bag), "--json", "-o", str(tmp_path / "f.png")]) == 3
    cap = capsys.readouterr()
    assert "no /plant_sim/ground_truth/wrench or /ft_sensor/wrench messages: no force " \
           "metrics" in cap.err
    got = json.loads(cap.out)
    assert got["incomplete"] and got["axes"][0]["steady_state_error_pct"] is None
    assert cli(["bag", "info", str(bag)]) == 0
    assert "no force metrics" in capsys.readouterr().err


def test_a_diverged_simulate_exits_3(tmp_path: Path, capsys) -> None:
    assert cli(["simulate", str(PAPER1), "--out", str(tmp_path / "o"), "--no-bag",
                "--no-figure"]) == 3
    assert "DIVERGED at t = 0.377 s" in capsys.readouterr().out


@pytest.mark.parametrize("scenario, code", [(PAPER1, 3), (EXAMPLE1, 0)])
def test_run_exit_code_says_diverged_or_claims_met(monkeypatch, capsys, scenario: Path,
                                                   code: int) -> None:
    """`run` maps a finished session's result like `simulate` (the nodes replaced by the
    headless loop they equal bit for bit, test_nodes_loop.py)."""
    import sliding_force.cli.session as session

    class Headless:
        def __init__(self, sc, *_a, **_k) -> None:
            self.sc = sc

        def run(self) -> tuple[int, SimResult]:
            return 0, simulate(self.sc)

    monkeypatch.setattr(session, "Session", Headless)
    assert cli(["run", "--scenario", str(scenario), "--json"]) == code
    got = json.loads(capsys.readouterr().out)
    assert got["diverged"] is (code == 3)


# -- 3. flags skip validation ----------------------------------------------------------------

@pytest.mark.parametrize("argv, message", [
    (["--duration", "0"], "argument --duration: 0 is out of range (> 0)"),
    (["--duration", "-1"], "argument --duration: -1 is out of range (> 0)"),
    (["--duration", "nan"], "argument --duration: must be finite, got nan"),
    (["--duration", "inf"], "argument --duration: must be finite, got inf"),
    (["--control-rate", "0"], "argument --control-rate: 0 is out of range (>= 1, <= 1e+06)"),
    (["--control-rate", "-5"], "argument --control-rate: -5 is out of range"),
    (["--control-rate", "nan"], "argument --control-rate: must be finite, got nan"),
])
def test_simulate_flags_are_validated_like_the_scenario(tmp_path: Path, capsys, argv,
                                                        message: str) -> None:
    assert cli(["simulate", str(EXAMPLE1), "--out", str(tmp_path / "o"), *argv]) == 2
    assert message in one_line_error(capsys.readouterr().err)
    assert not (tmp_path / "o").exists()


@pytest.mark.parametrize("argv", [
    ["run", "--duration", "nan"], ["compare", str(EXAMPLE1), "--rates", "1000,0"],
    ["compare", str(EXAMPLE1), "--duration", "-1"], ["replay", "x", "--rate", "nan"],
    ["replay", "x", "--wait", "-1"], ["record", "x", "--duration", "0"],
    ["sweep", "x", "--workers", "0"], ["sweep", "x", "--batch", "1.5"],
    ["sweep", "x", "--dask", "local:0"], ["tune", "x", "--generations", "0"],
    ["tune", "x", "--dask", "udp://h:1"],
])
def test_every_command_validates_its_flags(capsys, argv: list[str]) -> None:
    assert cli(argv) == 2
    assert "error: argument" in one_line_error(capsys.readouterr().err)


# -- 4. tracebacks instead of messages -------------------------------------------------------

def test_simulate_into_an_unwritable_folder_is_refused_before_running(
        tmp_path: Path, capsys, monkeypatch) -> None:
    locked = tmp_path / "locked"
    locked.mkdir()
    real_access = os.access
    monkeypatch.setattr(os, "access", lambda p, mode: Path(p) != locked and real_access(p, mode))
    assert cli(["simulate", str(EXAMPLE1), "--out", str(locked / "o")]) == 2
    assert "cannot write there (permission denied" in one_line_error(capsys.readouterr().err)
    assert list(locked.iterdir()) == []
    (tmp_path / "file").write_text("x")
    assert cli(["simulate", str(EXAMPLE1), "--out", str(tmp_path / "file" / "o")]) == 2
    assert "is not a folder" in one_line_error(capsys.readouterr().err)


def test_plot_to_an_unknown_format_is_refused(short_bag: Path, tmp_path: Path, capsys) -> None:
    assert cli(["plot", str(short_bag), "-o", str(tmp_path / "x.xyz")]) == 2
    assert "unsupported figure format '.xyz'" in one_line_error(capsys.readouterr().err)
    assert list(tmp_path.iterdir()) == []


def test_an_unexpected_error_is_one_line_with_a_pointer_to_debug(monkeypatch, capsys) -> None:
    import sliding_force.cli.simulate_cmd as simulate_cmd

    def boom(*_a, **_k):
        raise RuntimeError("something nobody expected")

    monkeypatch.setattr(simulate_cmd, "load_scenario", boom)
    assert cli(["simulate", str(EXAMPLE1)]) == 1
    line = one_line_error(capsys.readouterr().err)
    assert "unexpected RuntimeError: something nobody expected" in line and "--debug" in line
    with pytest.raises(RuntimeError):
        cli(["--debug", "simulate", str(EXAMPLE1)])


# -- 5. metrics that see what the figure shows -----------------------------------------------

def test_the_undamped_environment_oscillation_and_the_effort_are_reported() -> None:
    """Example 1 (C_e = 0): the demo's 5.0 Hz oscillation of the environment mass and the
    2.6 N·m of effort peak-to-peak that "chattering 0.001 N" does not show."""
    s = summary(simulate(load_scenario(EXAMPLE1)))
    assert max(a["chattering_pp_N"] for a in s["axes"]) < 0.002
    for env in s["environment_oscillation"]:
        assert env["frequency_hz"] == pytest.approx(5.0, abs=0.1)
        assert env["velocity_pp_mps"] > 3e-3
    assert s["effort_pp_Nm"][0] == pytest.approx(2.6, abs=0.1)


def test_stiffness_error_is_the_mean_and_max_of_the_last_second() -> None:
    """With 0.01 N of sensor noise K̂_e wanders (measured: last sample 7.7 %, mean 5.1 %,
    worst 13.9 % over the last second); the claim is checked against the worst, so a
    threshold the last sample meets is not met."""
    from sliding_force.analysis.report import check_claims

    sc = load_scenario(EXAMPLE1, {"sensor.noise_std": 0.01})
    s = summary(simulate(sc))
    last, mean, worst = (s[f"stiffness_error{k}_pct"] for k in ("", "_mean", "_max"))
    assert last <= worst and mean <= worst
    assert worst > 1.5 * mean
    between = (last + worst) / 2
    assert check_claims(s, {"stiffness_error_pct": between})["stiffness_error_pct"] is False


# -- 6. smaller ------------------------------------------------------------------------------

def test_repair_of_an_intact_bag_says_so_and_writes_nothing(short_bag: Path, capsys) -> None:
    before = tree(short_bag)
    assert cli(["bag", "repair", str(short_bag)]) == 0
    assert "intact, nothing to repair" in capsys.readouterr().out
    assert tree(short_bag) == before


def test_repair_accepts_a_mcap_path_and_plot_then_says_repaired(
        short_bag: Path, tmp_path: Path, capsys) -> None:
    bag = tmp_path / "ex1"
    shutil.copytree(short_bag, bag)
    mcap = bag / "ex1_0.mcap"
    mcap.write_bytes(mcap.read_bytes()[: mcap.stat().st_size * 2 // 3])
    assert cli(["bag", "repair", str(mcap)]) == 0
    assert f"repaired {bag}" in capsys.readouterr().out
    assert cli(["bag", "info", str(bag)]) == 0
    cap = capsys.readouterr()
    assert "REPAIRED" in cap.out and "REPAIRED" in cap.err
    assert cli(["plot", str(bag), "-o", str(tmp_path / "f.png")]) == 3
    assert "repaired after its writer died" in capsys.readouterr().err


def test_replay_truncation_warning_is_one_clean_line(short_bag: Path, tmp_path: Path,
                                                     capsys) -> None:
    bag = tmp_path / "cut"
    bag.mkdir()
    data = (short_bag / "ex1_0.mcap").read_bytes()
    (bag / "cut_0.mcap").write_bytes(data[: len(data) // 2])
    # a topic the bag does not hold: the bag is read (and warned about), nothing published
    assert cli(["replay", str(bag), "--topics", "/none"]) == 2
    lines = capsys.readouterr().err.splitlines()
    assert lines[0].startswith(f"warning: {bag / 'cut_0.mcap'}: truncated") and len(lines) == 2
    assert "warnings.warn" not in lines[0] and "BagTruncatedWarning" not in lines[0]


def test_simulate_bags_show_model_time_not_1970(short_bag: Path, capsys) -> None:
    assert cli(["bag", "info", str(short_bag)]) == 0
    text = capsys.readouterr().out
    assert "Start:             0.000 s of model time" in text and "1970" not in text


def test_writes_are_atomic_no_partial_file_is_left(tmp_path: Path, monkeypatch) -> None:
    """A failure while the figure is written leaves the CSV complete and no figure, no
    temporary file."""
    import sliding_force.analysis.figures as figures

    def fail(*_a, **_k):
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(figures, "paper_figure", fail)
    out = tmp_path / "o"
    assert cli(["simulate", str(EXAMPLE1), "--duration", "0.05", "--out", str(out)]) == 1
    assert sorted(p.name for p in out.iterdir()) == ["timeseries.csv"]
    rows = np.loadtxt(out / "timeseries.csv", delimiter=",", skiprows=1)
    assert rows.shape[0] == 51
