"""Scenario files: bad input is refused with the file and key; the examples meet their goals;
the published scenarios behave as docs/reproduction.md says."""

from pathlib import Path

import numpy as np
import pytest

from helpers import SCENARIOS
from sliding_force.analysis.report import check_claims
from sliding_force.core.kernel import layout
from sliding_force.core.kernel.loop import run_loop
from sliding_force.core.scenario import ScenarioError, load_scenario, validate_values
from sliding_force.core.simulation import COLUMNS, LoopArrays, simulate, summary

GOOD = (SCENARIOS / "example1.yaml").read_text()


@pytest.mark.parametrize("edit, message", [
    (lambda t: t.replace("  N: [50.0, 50.0]", "  N: [50.0, 50.0]\n  Nn: 3"),
     "controller.Nn: unknown key"),
    (lambda t: t.replace("arm:", "armm:"), "armm: unknown section"),
    (lambda t: t.replace("masses: [10.0, 10.0]", "masses: [10.0, -1.0]"),
     "arm.masses: -1 is out of range"),
    (lambda t: t.replace("stiffness: [[1.0e3, 0.0], [0.0, 1.0e3]]",
                         "stiffness: [[1.0e3, 0.0, 3.0], [0.0, 1.0e3]]"),
     "environment.stiffness: expected [[a, b], [c, d]]"),
    (lambda t: t.replace("stiffness: [[1.0e3, 0.0], [0.0, 1.0e3]]",
                         "stiffness: [[1.0e3, 0.0], [0.0, -5.0]]"),
     "environment: stiffness matrix"),
    (lambda t: t.replace("stiffness: [[1.0e3, 0.0], [0.0, 1.0e3]]",
                         "stiffness: [[1.0e3, 40.0], [0.0, 1.0e3]]"),
     "not conservative"),
    (lambda t: t.replace("switching: saturation", "switching: sigmoid"),
     "controller.switching: must be one of sign, saturation"),
    (lambda t: t.replace("enabled: true", "enabled: 3"), "estimator.enabled: expected true"),
    (lambda t: t + "\n  bogus: [1,\n", "not valid YAML"),
])
def test_bad_scenario_files_name_the_file_and_the_key(tmp_path: Path, edit, message) -> None:
    f = tmp_path / "bad.yaml"
    f.write_text(edit(GOOD))
    with pytest.raises(ScenarioError) as err:
        load_scenario(f)
    assert str(f) in str(err.value)
    assert message in str(err.value)


def test_missing_file_is_a_clear_error(tmp_path: Path) -> None:
    with pytest.raises(ScenarioError, match="cannot read"):
        load_scenario(tmp_path / "nope.yaml")


def test_exponents_without_sign_are_numbers(tmp_path: Path) -> None:
    f = tmp_path / "e.yaml"
    f.write_text("environment:\n  slope: 5.0e5\n  stiffness_model: saturating\n")
    assert load_scenario(f).environment.stiffness.slope == 5.0e5


def test_run_params_files_read_exponents_as_scenarios_do(tmp_path: Path) -> None:
    """`run --params` reads node parameter files with the scenario reader: 5e5 is a number."""
    from sliding_force.cli.run_cmd import read_param_files

    f = tmp_path / "p.yaml"
    f.write_text("plant_sim:\n  ros__parameters:\n    environment:\n      slope: 5e5\n")
    scen, _ = read_param_files([str(f)])
    assert scen == {"environment.slope": 5.0e5}
    assert validate_values(scen, str(f))["environment.slope"] == 5.0e5


@pytest.mark.parametrize("node_file", sorted((SCENARIOS.parent).glob("*.yaml")),
                         ids=lambda p: p.stem)
def test_run_params_reads_every_shipped_node_file_as_its_scenario(node_file: Path) -> None:
    """`run --params config/X.yaml` builds what config/scenarios/X.yaml holds: matrices and
    waypoints come back from their flat ROS form (every node file's waypoints were refused)."""
    from sliding_force.cli.run_cmd import read_param_files
    from sliding_force.core.scenario import build_scenario

    scen, _ = read_param_files([str(node_file)])
    built = build_scenario(validate_values(scen, str(node_file)), node_file.stem, "t")
    source = load_scenario(SCENARIOS / f"{node_file.stem}.yaml")
    for part in ("reference", "environment", "sensor", "controller", "arm", "approach"):
        assert getattr(built, part) == getattr(source, part), part


@pytest.mark.parametrize("name", ["example1", "example2"])
def test_1khz_examples_meet_the_accuracy_goal(name: str) -> None:
    """Steady-state error < 0.2 %, 2 % settling <= 2.5 s, chattering < 0.5 % of F_d, and for
    example 1 K̂_e within 0.01 % of K_e by the end."""
    sc = load_scenario(SCENARIOS / f"{name}.yaml")
    assert sc.control_rate == 1000.0
    s = summary(simulate(sc))
    assert not s["diverged"]
    checks = check_claims(s, sc.claims)
    assert checks and all(checks.values()), (checks, s["axes"], s["stiffness_error_pct"])
    for ax in s["axes"]:
        assert ax["steady_state_error_pct"] < 0.2
        assert ax["settling_time_s"] <= 2.5
        assert ax["chattering_pp_N"] < 0.005 * abs(ax["desired_N"])
    if name == "example1":
        assert s["stiffness_error_pct"] < 0.01


# as shipped: one sample of sensor delay and a declared one-period actuation delay
REAL_SENSOR_DELAYS = [{}, {"simulation.actuation_delay_periods": 0, "observer.delay_periods": 1},
                      {"sensor.delay_periods": 2, "observer.delay_periods": 3}]


@pytest.mark.parametrize("name", ["example1_real_sensor", "example2_real_sensor"])
@pytest.mark.parametrize("delay", REAL_SENSOR_DELAYS, ids=["d1+a1", "d1", "d2+a1"])
@pytest.mark.parametrize("seed", [1, 2])
def test_real_sensor_designs_meet_their_goals(name: str, delay: dict, seed: int) -> None:
    """Issue 11's goals on the true force with 0.05 N noise, 0.01 N quantum and 1–3 periods
    of loop delay: error < 0.03 %, p-p < 0.4 % of F_d, settling <= 1.5 s, ẋ_e p-p < 0.2 mm/s,
    example 1's K̂_e within 1 % over the whole last second."""
    sc = load_scenario(SCENARIOS / f"{name}.yaml", {**delay, "sensor.seed": seed})
    assert sc.sensor.noise_std >= 0.05 and sc.sensor.quantum >= 0.01
    s = summary(simulate(sc))
    assert not s["diverged"]
    checks = check_claims(s, sc.claims)
    assert checks and all(checks.values()), (checks, s["axes"])
    for ax in s["axes"]:
        assert ax["steady_state_error_pct"] < 0.03
        assert ax["chattering_pp_N"] < 0.004 * abs(ax["desired_N"])
        assert ax["settling_time_s"] <= 1.5
    assert max(o["velocity_pp_mps"] for o in s["environment_oscillation"]) < 2e-4
    if name == "example1_real_sensor":
        assert s["stiffness_error_max_pct"] < 1.0


def test_the_dds_timing_is_the_real_sensor_design_with_two_periods_of_actuation_delay() -> None:
    """example1_real_sensor_dds.yaml (two processes over DDS) differs from
    example1_real_sensor.yaml only in the declared timing, and meets the same goals."""
    base = load_scenario(SCENARIOS / "example1_real_sensor.yaml")
    dds = load_scenario(SCENARIOS / "example1_real_sensor_dds.yaml")
    differ = {k for k in set(base.values) | set(dds.values)
              if base.values.get(k) != dds.values.get(k)}
    assert differ == {"simulation.actuation_delay_periods", "observer.delay_periods"}
    assert (dds.actuation_delay, dds.values["observer.delay_periods"]) == (2, 3)
    s = summary(simulate(dds))
    checks = check_claims(s, dds.claims)
    assert not s["diverged"] and checks and all(checks.values()), (checks, s["axes"])


def test_damping_estimate_meets_the_map_goal_in_the_soft_damped_corner() -> None:
    """k_e = 100 N/m, C_e = 100 N·s/m (docs/robustness.md): without the least-squares Ĉ_e
    the error misses the map goal of 0.2 % at 10 s (0.39 %; 0.74 % before the tracking
    changes of docs/real_sensor.md steps 11–14), with it it is under 0.2 % and ĉ within 5 %
    of C_e."""
    corner = {"environment.stiffness": 100.0, "environment.damping": 100.0}
    sc = load_scenario(SCENARIOS / "example1_real_sensor.yaml", corner)
    assert sc.controller.estimator.damping
    s = summary(simulate(sc))
    assert max(a["steady_state_error_pct"] for a in s["axes"]) < 0.2
    a = LoopArrays.of(sc)
    n = int(round(sc.duration / sc.period))
    run_loop(a.P, a.C, a.S, a.x, a.FS, a.fifo, n, np.empty((n + 1, len(COLUMNS))))
    assert a.S[layout.S_CHAT:layout.S_CHAT + 2] == pytest.approx([100.0, 100.0], rel=0.05)
    off = summary(simulate(load_scenario(SCENARIOS / "example1_real_sensor.yaml",
                                         {**corner, "estimator.damping": False})))
    assert max(a["steady_state_error_pct"] for a in off["axes"]) > 0.3


def test_the_1khz_design_diverges_on_the_real_sensor() -> None:
    """What the real-sensor design is for: example1.yaml itself does not survive it."""
    s = summary(simulate(load_scenario(SCENARIOS / "example1.yaml", {
        "sensor.noise_std": 0.05, "sensor.quantum": 0.01, "sensor.delay_periods": 1})))
    assert s["diverged"] and s["diverged_at_s"] < 0.5


def test_the_1khz_design_has_no_margin_for_one_period_of_actuation_delay() -> None:
    """Why example1.yaml cannot hold in realtime here (docs/benchmarks_earlier.md, "Realtime runs in
    a row"): a late effort is a held one, i.e. a period of delay, and one period of delay on
    every sample diverges; the real-sensor design declares it and meets its goal."""
    s = summary(simulate(load_scenario(SCENARIOS / "example1.yaml",
                                       {"simulation.actuation_delay_periods": 1})))
    assert s["diverged"] and s["diverged_at_s"] < 0.5


def test_a_held_effort_after_settling_leaves_the_real_sensor_design_settled() -> None:
    """20 ms without a sample (the controller idle, the effort held) after the force settled
    leaves it within its 2 % band and the error within its goal: the realtime runs' late
    excursions do not come from the hold itself (docs/benchmarks_earlier.md, "Realtime runs in a
    row")."""
    path = SCENARIOS / "example1_real_sensor.yaml"
    base = summary(simulate(load_scenario(path, {"simulation.duration": 8.0})))
    held = summary(simulate(load_scenario(path, {
        "simulation.duration": 8.0, "fault.dropout_start": 6.5,
        "fault.dropout_duration": 0.02})))
    for a, b in zip(base["axes"], held["axes"], strict=True):
        assert b["settling_time_s"] == pytest.approx(a["settling_time_s"], abs=1e-9)
        assert b["settling_time_s"] < 1.5
        assert b["steady_state_error_pct"] < 0.03  # the goal, 1 s after the hold


def test_the_real_sensor_design_holds_an_undeclared_period_of_actuation_delay() -> None:
    """Every effort acting one period later than declared (what late, held efforts do to a
    realtime loop, sustained) leaves example 1's real-sensor design as it is, because its δ
    keeps the reaching gain K_s N T/δ at 1/6; with the 1 kHz design's δ = 300 N/s (gain 1.67)
    the effort chatters at the Nyquist rate across 2,000 N·m (docs/real_sensor.md, step 10)."""
    path = SCENARIOS / "example1_real_sensor.yaml"
    late = {"simulation.duration": 6.0, "simulation.actuation_delay_periods": 2}
    s = summary(simulate(load_scenario(path, late)))
    assert not s["diverged"] and max(s["effort_pp_Nm"]) < 1.0, s["effort_pp_Nm"]
    assert max(a["steady_state_error_pct"] for a in s["axes"]) < 0.03
    edge = summary(simulate(load_scenario(path, {**late, "controller.delta": 300.0})))
    assert max(edge["effort_pp_Nm"]) > 100.0, edge["effort_pp_Nm"]


@pytest.mark.parametrize("name, before", [("paper_example1", 0.5), ("paper_example2", 0.3)])
def test_published_scenarios_diverge_when_sampled_at_1khz(name: str, before: float) -> None:
    """docs/reproduction.md: with the published values the sampled law leaves physical bounds
    within a fraction of a second, and the run stops there instead of integrating NaNs."""
    r = simulate(load_scenario(SCENARIOS / f"{name}.yaml"))
    assert r.diverged and r.diverged_at < before
    assert r.divergence_reason
    assert len(r.data) == round(r.diverged_at * 1000)


def test_dataclass_defaults_are_the_schema_defaults() -> None:
    """schema.py is the one source of defaults: a scenario of nothing but schema defaults
    builds every section equal to its dataclass's own defaults."""
    from sliding_force.core.arm import ArmParams
    from sliding_force.core.baselines import AdmittanceParams, PIParams
    from sliding_force.core.faults import FaultParams
    from sliding_force.core.law import SlidingParams
    from sliding_force.core.reference import ReferenceProfile
    from sliding_force.core.safety import SafetyParams
    from sliding_force.core.scenario import Limits, build_scenario
    from sliding_force.core.schema import defaults
    from sliding_force.core.sensor import SensorParams

    sc = build_scenario(defaults())
    assert sc.arm == ArmParams() and sc.sensor == SensorParams()
    assert sc.controller == SlidingParams() and sc.pi == PIParams()
    assert sc.admittance == AdmittanceParams() and sc.safety == SafetyParams()
    assert sc.faults == FaultParams() and sc.limits == Limits()
    assert sc.reference == ReferenceProfile()
