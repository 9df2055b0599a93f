"""Property-based: random scenario values, flag values and corrupted bag bytes fed to the
commands in-process (``main(argv)``). For every input: the exit code is a documented one
(cli/exits.py), stderr holds no traceback and no "unexpected" error, and no file outside the
command's output folder changed. Hypothesis runs derandomized (the same examples on every
run, so a failure is reproducible) with few examples, to keep the file under a minute.
"""

from __future__ import annotations

import contextlib
import io
import itertools
from pathlib import Path

import pytest
import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from helpers import SCENARIOS
from sliding_force.bag.headless import write_result_bag
from sliding_force.cli.exits import DOCUMENTED
from sliding_force.cli.main import main as cli
from sliding_force.core import schema
from sliding_force.core.scenario import load_scenario
from sliding_force.core.simulation import simulate

EXAMPLE1 = SCENARIOS / "example1.yaml"
FUZZ = settings(deadline=None, derandomize=True, database=None,
                suppress_health_check=[HealthCheck.too_slow,
                                       HealthCheck.function_scoped_fixture])
# simulation.* could ask for millions of RK4 steps: their ranges are checked by the flags
KEYS = sorted(n for n in schema.BY_NAME if not n.startswith("simulation."))
_n = itertools.count()


@pytest.fixture(scope="module")
def root(tmp_path_factory: pytest.TempPathFactory) -> Path:
    return tmp_path_factory.mktemp("fuzz")


@pytest.fixture(scope="module")
def bag_bytes(root: Path) -> bytes:
    """0.1 s of example 1 in 4 KiB chunks (many chunks to cut between)."""
    r = simulate(load_scenario(EXAMPLE1), duration=0.1)
    bag = write_result_bag(r, root / "src" / "b", chunk_size=4096)
    return (bag / "b_0.mcap").read_bytes()


def _snapshot(root: Path, allowed: Path) -> dict[str, tuple[int, int]]:
    """Every path outside ``allowed`` with a file's size and mtime (a folder's mtime changes
    when ``allowed`` is created in it)."""
    return {str(p): (p.stat().st_size, p.stat().st_mtime_ns) if p.is_file() else (0, 0)
            for p in root.rglob("*") if allowed not in p.parents and p != allowed}


def check(root: Path, argv: list[str], allowed: Path) -> int:
    """Run the CLI; assert the three properties; return the exit code."""
    before = _snapshot(root, allowed)
    err = io.StringIO()
    with contextlib.redirect_stderr(err), contextlib.redirect_stdout(io.StringIO()):
        code = cli(argv)
    text = err.getvalue()
    assert code in DOCUMENTED, (argv, code, text)
    assert "Traceback" not in text and "unexpected" not in text, (argv, text)
    assert _snapshot(root, allowed) == before, argv
    return code


def fresh(root: Path) -> Path:
    d = root / "case" / str(next(_n))
    d.mkdir(parents=True)
    return d


numbers = st.one_of(st.floats(allow_nan=True, allow_infinity=True),
                    st.integers(-10**7, 10**7), st.sampled_from([0, -1, 1e308, 1e-320]))
values = st.one_of(numbers, st.booleans(), st.none(), st.text(max_size=6),
                   st.lists(numbers, max_size=3), st.lists(st.lists(numbers, max_size=3),
                                                           max_size=3))


@settings(FUZZ, max_examples=30)
@given(st.one_of(st.dictionaries(st.sampled_from(KEYS), values, max_size=4),
                 st.text(max_size=40)))
def test_random_scenario_values(root: Path, doc) -> None:
    case = fresh(root)
    path = case / "s.yaml"
    if isinstance(doc, dict):
        nested: dict = {}
        for name, v in doc.items():
            section, key = name.split(".", 1)
            nested.setdefault(section, {})[key] = v
        path.write_text(yaml.safe_dump({"name": "fuzz", **nested}))
    else:
        path.write_text(doc)
    out = case / "out"
    check(root, ["simulate", str(path), "--duration", "0.02", "--no-bag", "--no-figure",
                 "--out", str(out)], out)


bad = st.sampled_from(["0", "-1", "-0", "nan", "inf", "-inf", "1e309", "abc", "", "1e7",
                       "0x10", "1,2"])
duration = st.one_of(bad, st.floats(0.001, 0.03).map(repr))
rate = st.one_of(bad, st.floats(200.0, 3000.0).map(repr))


@settings(FUZZ, max_examples=25)
@given(st.sampled_from(["simulate", "compare"]), duration, rate, st.booleans())
def test_random_flag_values(root: Path, command: str, d: str, r: str, force: bool) -> None:
    out = fresh(root) / "out"
    argv = [command, str(EXAMPLE1), "--duration", d, "--out", str(out)]
    if command == "simulate":
        argv += ["--control-rate", r, "--no-bag", "--no-figure"]
    else:
        argv += ["--rates", f"{r},1000", "--no-plot"]
    check(root, argv + (["--force"] if force else []), out)


@settings(FUZZ, max_examples=20)
@given(st.sampled_from(["replay", "record", "sweep", "plot", "bag"]),
       bad.filter(lambda v: v != "1e7"))  # a valid duration would start a recorder node
def test_random_flags_of_the_other_commands(root: Path, command: str, value: str) -> None:
    case = fresh(root)
    argv = {"replay": ["replay", str(case / "none"), "--rate", value],
            "record": ["record", str(case / "b"), "--duration", value],
            "sweep": ["sweep", str(case / "spec.yaml"), "--workers", value],
            "plot": ["plot", str(case / "none"), "-o", str(case / f"f.{value}")],
            "bag": ["bag", "info", str(case / value)]}[command]
    assert check(root, argv, case) == 2


@settings(FUZZ, max_examples=20)
@given(st.integers(0, 10**6), st.binary(min_size=0, max_size=64), st.integers(0, 2),
       st.sampled_from(["info", "repair", "plot"]))
def test_corrupted_bag_bytes(root: Path, bag_bytes: bytes, at: int, junk: bytes, how: int,
                             verb: str) -> None:
    case = fresh(root)
    bag = case / "b"
    bag.mkdir()
    at %= len(bag_bytes) + 1
    data = {0: bag_bytes[:at],  # cut
            1: bag_bytes[:at] + junk + bag_bytes[at + len(junk):],  # overwritten
            2: bag_bytes[:at] + junk}[how]  # cut, then garbage
    (bag / "b_0.mcap").write_bytes(data)
    argv = {"info": ["bag", "info", str(bag)], "repair": ["bag", "repair", str(bag)],
            "plot": ["plot", str(bag), "-o", str(case / "f.png")]}[verb]
    code = check(root, argv, case)
    assert code != 1, argv  # a damaged bag is bad input (2) or incomplete data (3)
