"""paper_example{1,2}_ideal.yaml (issue 12): the published values with a near-ideal robust
term, and the force claims they meet with the law inside the integrator."""

from __future__ import annotations

import argparse

import pytest

from helpers import SCENARIOS
from sliding_force.analysis.report import check_claims
from sliding_force.cli import compare_cmd
from sliding_force.cli.exits import NOT_MET
from sliding_force.core.continuous import simulate_continuous
from sliding_force.core.scenario import load_scenario
from sliding_force.core.simulation import summary

# The only keys the ideal files change (each marked "ideal:" in the file).
IDEAL_CHANGES = {"controller.switching": "saturation", "controller.phi": (1.0e-3, 1.0e-3),
                 "controller.absorption": "paper"}


@pytest.mark.parametrize("n", [1, 2])
def test_ideal_file_is_the_published_one_with_only_the_robust_term_changed(n: int) -> None:
    published = load_scenario(SCENARIOS / f"paper_example{n}.yaml")
    ideal = load_scenario(SCENARIOS / f"paper_example{n}_ideal.yaml")
    changed = {k: v for k, v in ideal.values.items() if published.values[k] != v}
    assert changed == IDEAL_CHANGES
    assert ideal.claims == published.claims
    text = (SCENARIOS / f"paper_example{n}_ideal.yaml").read_text().splitlines()
    for key in ("switching:", "phi:", "absorption:"):
        assert any(key in line and "ideal:" in line for line in text), key


def _force_claims(name: str, duration: float | None) -> dict:
    sc = load_scenario(SCENARIOS / f"{name}.yaml")
    s = summary(simulate_continuous(sc, duration))
    assert not s["diverged"], s["divergence_reason"]
    return {"errors": [a["steady_state_error_pct"] for a in s["axes"]],
            "met": check_claims(s, sc.claims)}


def test_example2_ideal_meets_its_force_claims_in_continuous_time() -> None:
    """3 s instead of 10 (about 0.5 s of CPU): settling is 0.78 s, and over the last second
    (2–3 s) the error is 10⁻³ % (7·10⁻⁵ % over 10 s, docs/reproduction.md)."""
    r = _force_claims("paper_example2_ideal", 3.0)
    assert max(r["errors"]) < 0.2
    assert r["met"] == {"steady_state_error_pct": True, "settling_time_s": True}


@pytest.mark.slow
def test_example1_ideal_meets_the_steady_state_claim_in_continuous_time() -> None:
    """10 s (tens of seconds of wall time): < 0.2 % on both axes; settling (2.6 s) and the
    K̂_e claim are not met (docs/continuous.md)."""
    r = _force_claims("paper_example1_ideal", None)
    assert max(r["errors"]) < 0.2
    assert r["met"]["steady_state_error_pct"] is True
    assert r["met"]["stiffness_error_pct"] is False


def test_compare_table_names_the_claims_each_run_misses(capsys: pytest.CaptureFixture) -> None:
    """Sampled at 1 kHz the near-ideal law leaves the bounds (0.2 s) and misses every claim;
    the table says so, with the final D_k column."""
    parser = argparse.ArgumentParser()
    compare_cmd.add_parser(parser.add_subparsers(dest="command"))
    args = parser.parse_args(["compare", str(SCENARIOS / "paper_example1_ideal.yaml"),
                              "--rates", "1000", "--duration", "0.5", "--no-plot"])
    assert compare_cmd.main(args) == NOT_MET
    lines = capsys.readouterr().out.splitlines()
    assert "D_k x/y" in lines[1] and lines[1].rstrip().endswith("claims not met")
    row = next(line for line in lines if line.startswith("1000 Hz"))
    assert "yes @" in row
    assert row.endswith("steady_state_error, settling_time, stiffness_error")
