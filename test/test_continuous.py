"""Continuous-time reference mode (issue 7): agreement with a fast sampled run, the
step-collapse guard, and `sliding-force compare`."""

from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

import numpy as np
import pytest

from sliding_force.cli import compare_cmd
from sliding_force.core import simulation
from sliding_force.core.continuous import estimator_rates, simulate_continuous
from sliding_force.core.estimator import EstimatorParams, StiffnessEstimator
from sliding_force.core.scenario import Scenario, build_scenario, validate_values

# Smooth and well posed: exact K̂_e = K_e and D_k = 0 (no robust switching term),
# saturation, δ sized so K_s·N/δ = 10³ 1/s, ε > 0 in eq. 18, quintic ramp reference.
SMOOTH = {
    "controller.K_e_hat": [[1.0e3, 0.0], [0.0, 1.0e3]],
    "controller.D_k": [[0.0, 0.0], [0.0, 0.0]],
    "controller.switching": "saturation",
    "controller.phi": [1000.0, 1000.0],
    "controller.delta": 500.0,
    "controller.epsilon": 1.0e-4,
    "reference.kind": "ramp",
    "reference.ramp_time": 1.0,
    "reference.value": [10.0, 10.0],
    "simulation.duration": 2.0,
    "simulation.control_rate": 20000.0,
}

# Measured (docs/continuous.md): max |F_sampled − F_continuous| = 2.1e-3 N at 20 kHz,
# 2.8e-2 N at 5 kHz, on a 10 N ramp. Tolerance: 1e-2 N (0.1 % of the final force).
FORCE_TOL_N = 1.0e-2


def scenario(overrides: dict, name: str = "t") -> Scenario:
    return build_scenario(validate_values(overrides, name), name)


@pytest.fixture(scope="module")
def smooth_continuous() -> simulation.SimResult:
    return simulate_continuous(scenario(SMOOTH, "smooth"))


def force(res: simulation.SimResult) -> np.ndarray:
    return np.column_stack([res.col("F_x"), res.col("F_y")])


def test_continuous_matches_fast_sampled_run(smooth_continuous: simulation.SimResult) -> None:
    cont = smooth_continuous
    assert not cont.diverged, cont.divergence_reason
    samp = simulation.simulate(scenario(SMOOTH, "smooth"))
    assert cont.data.shape == samp.data.shape  # same grid, same columns
    np.testing.assert_allclose(cont.col("t"), samp.col("t"), atol=1e-12)
    err = float(np.max(np.abs(force(cont) - force(samp))))
    assert err < FORCE_TOL_N, f"max force difference {err:.3g} N at 20 kHz"
    # ... and the agreement is due to the rate: a slower sampled run is further away.
    slow = simulation.simulate(scenario(SMOOTH, "smooth"), control_rate=5000.0)
    err_slow = float(np.max(np.abs(force(slow) - force(cont)[::4])))
    assert err_slow > 2.0 * err
    # the force reached the reference
    assert abs(cont.col("F_x")[-1] - 10.0) < 0.05


def test_summary_and_solver_statistics(smooth_continuous: simulation.SimResult) -> None:
    s = simulation.summary(smooth_continuous)
    assert s["control"] == "continuous"
    st = s["solver"]
    assert st["method"] == "Radau" and st["status"] == "finished"
    assert st["steps"] > 0 and st["nfev"] > st["steps"] and st["nlu"] > 0
    assert st["rejected_steps"] is None or st["rejected_steps"] >= 0
    assert len(st["atol"]) == 16
    json.dumps(s, default=float)
    assert s["axes"][0]["steady_state_error_pct"] < 0.5


def test_estimator_rates_match_discrete_update() -> None:
    """One Euler step of the continuous right-hand side = the sampled update (eqs. 24–34)."""
    p = EstimatorParams(enabled=True, gamma=100.0)
    H_e, K0, D0 = (1.0, 0.0, 0.0, 1.0), (1.0e4, 0.0, 0.0, 1.0e4), (3.0, 0.0, 0.0, 3.0)
    x_e, dd, F = (0.01, 0.02), (0.1, -0.2), (10.0, 20.0)
    est = StiffnessEstimator(p, K0, D0, H_e)
    T = 1e-3
    est.update(0.0, T, x_e, dd, F)
    dK, dD, e = estimator_rates(p, H_e, 0.0, x_e, dd, F, K0, D0)
    np.testing.assert_allclose(est.K_hat, [k + T * r for k, r in zip(K0, dK, strict=True)])
    np.testing.assert_allclose(est.D_k, [d + T * r for d, r in zip(D0, dD, strict=True)])
    np.testing.assert_allclose(est.error, e)


@pytest.mark.parametrize(
    ("overrides", "term"),
    [
        # the ideal law: sgn of eq. 15, tiny δ, eq. 18 unregularised
        ({"controller.switching": "sign", "controller.delta": 1.0e-6,
          "controller.epsilon": 0.0}, "eq. 18"),
        # eq. 18 regularised: what remains is the switching of eq. 15
        ({"controller.switching": "sign", "controller.delta": 1.0e-6,
          "controller.epsilon": 1.0e-4}, "sign(s_"),
    ],
)
def test_guard_fires_on_ill_posed_law(overrides: dict, term: str) -> None:
    sc = scenario({**overrides, "simulation.duration": 5.0}, "ill")
    t0 = time.perf_counter()
    res = simulate_continuous(sc, max_wall_s=10.0)
    wall = time.perf_counter() - t0
    assert wall < 15.0, f"guard took {wall:.1f} s"
    assert res.diverged and res.diverged_at is not None and res.diverged_at < 5.0
    assert "t = " in res.divergence_reason and term in res.divergence_reason
    assert res.extra["solver"]["status"] in ("step collapse", "failed")
    assert len(res.data) >= 1  # the part before the stop is kept


def test_wall_time_guard() -> None:
    # a bound the first step exceeds on any machine: with 0.05 s a fast moment of this box
    # reached the printed law's non-finite state first (1 of 6 make test runs, 2026-12-21)
    res = simulate_continuous(scenario(SMOOTH, "smooth"), max_wall_s=1e-6)
    assert res.diverged and "wall time" in res.divergence_reason
    assert res.extra["solver"]["status"] == "wall time"


def _compare(argv: list[str]) -> argparse.Namespace:
    parser = argparse.ArgumentParser()
    sub = parser.add_subparsers(dest="command")
    assert compare_cmd.add_parser(sub) is not None
    return parser.parse_args(["compare", *argv])


def _write_scenario(tmp_path: Path) -> Path:
    text = """name: tiny
controller:
  K_e_hat: [[1.0e3, 0.0], [0.0, 1.0e3]]
  D_k: [[0.0, 0.0], [0.0, 0.0]]
  switching: saturation
  phi: [1000.0, 1000.0]
  delta: 500.0
  epsilon: 1.0e-4
reference:
  kind: ramp
  ramp_time: 0.2
simulation:
  duration: 0.3
"""
    path = tmp_path / "tiny.yaml"
    path.write_text(text)
    return path


def test_compare_json_one_row_per_rate(tmp_path: Path, capsys: pytest.CaptureFixture) -> None:
    path = _write_scenario(tmp_path)
    args = _compare([str(path), "--rates", "1000,2000", "--duration", "0.2", "--json",
                     "--out", str(tmp_path / "fig")])
    assert compare_cmd.main(args) == 0
    rows = json.loads(capsys.readouterr().out)
    assert [r["run"] for r in rows] == ["1000 Hz", "2000 Hz"]
    assert [r["control_rate_hz"] for r in rows] == [1000.0, 2000.0]
    assert all(abs(r["duration_s"] - 0.2) < 1e-9 for r in rows)
    assert (tmp_path / "fig" / "compare_tiny.png").stat().st_size > 0


def test_compare_table_with_continuous(tmp_path: Path, capsys: pytest.CaptureFixture) -> None:
    path = _write_scenario(tmp_path)
    args = _compare([str(path), "--rates", "1000,2000", "--continuous", "--duration", "0.2",
                     "--no-plot"])
    assert compare_cmd.main(args) == 0
    out = capsys.readouterr().out.splitlines()
    body = [line for line in out if line.startswith(("1000 Hz", "2000 Hz", "continuous"))]
    assert [line.split("  ")[0] for line in body] == ["1000 Hz", "2000 Hz", "continuous"]


@pytest.mark.parametrize("extra", [{"drive.coulomb": [1.0, 1.0]},
                                   {"model.link_masses_scale": [1.1, 1.1]},
                                   {"environment.contact": "unilateral"},
                                   {"approach.enabled": True}])
def test_continuous_mode_refuses_what_eq_1_as_printed_does_not_hold(extra: dict) -> None:
    """Drives, model error, a unilateral surface and the approach are the sampled loop's
    alone: the continuous mode says so instead of integrating something else."""
    sc = build_scenario(validate_values({**SMOOTH, **extra}, "test"))
    with pytest.raises(ValueError, match="eq. 1 as printed"):
        simulate_continuous(sc, duration=0.01)
