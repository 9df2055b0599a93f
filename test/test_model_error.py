"""Issue 24, item 3: the switches of the design that survives a stated model error
(estimator.inertia, observer.disturbance_bandwidth; docs/real_sensor.md "Model error"):
off they change nothing, each estimate has a known answer, and
example1_real_sensor_robust.yaml meets its claims under the errors it states."""

from __future__ import annotations

import json
import math
import sys
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from helpers import ROOT
from sliding_force.analysis.report import check_claims, claims_met
from sliding_force.core.kernel import layout
from sliding_force.core.kernel.disturbance import disturbance_update, record_effort
from sliding_force.core.kernel.loop import run_loop
from sliding_force.core.kernel.observer import push_u
from sliding_force.core.kernel.plant import advance, contact_force
from sliding_force.core.pack import pack_controller, pack_plant
from sliding_force.core.params import DriveParams
from sliding_force.core.scenario import load_scenario
from sliding_force.core.simulation import LoopArrays, simulate, summary

sys.path.insert(0, str(Path(__file__).resolve().parent / "tools"))

from golden_rows import FIXTURE, digests  # noqa: E402

RS1 = ROOT / "config" / "scenarios" / "example1_real_sensor.yaml"
ROBUST = ROOT / "config" / "scenarios" / "example1_real_sensor_robust.yaml"
CLEAN = {"sensor.noise_std": 0.0, "sensor.quantum": 0.0}


def _run(sc, seconds: float) -> np.ndarray:
    """The controller state S after ``seconds`` of the compiled loop."""
    a = LoopArrays.of(sc)
    n = int(round(seconds / sc.period))
    run_loop(a.P, a.C, a.S, a.x, a.FS, a.fifo, n, np.empty((n + 1, layout.N_COLUMNS)))
    return a.S


def test_switches_off_leave_the_shipped_designs_bit_for_bit() -> None:
    """Rows of the shipped designs (and the baselines, and a plant with friction, lag and a
    heavier tool) equal those recorded before the switches existed (test/tools/golden_rows.py)."""
    assert digests() == json.loads(FIXTURE.read_text())


@pytest.mark.parametrize("mass", [0.5, 2.0, 3.0])
def test_the_inertia_estimate_converges_to_the_true_tool_mass(mass: float) -> None:
    """Noise-free, the least squares of (k, c, m) finds the true H_e from the ramp alone,
    from controller.H_e = 1 kg, and holds it through the rest."""
    sc = load_scenario(RS1, {**CLEAN, "estimator.inertia": True,
                             "environment.inertia": [[mass, 0.0], [0.0, mass]]})
    for seconds in (1.5, 4.0):
        S = _run(sc, seconds)
        h = S[layout.S_HHAT:layout.S_HHAT + 2]
        assert h == pytest.approx([mass, mass], rel=5e-3), (seconds, h)


def test_the_inertia_estimate_stays_within_its_range() -> None:
    sc = load_scenario(RS1, {**CLEAN, "estimator.inertia": True,
                             "estimator.inertia_range": [0.8, 1.25],
                             "environment.inertia": [[3.0, 0.0], [0.0, 3.0]]})
    assert max(_run(sc, 2.0)[layout.S_HHAT:layout.S_HHAT + 2]) == 1.25


def test_the_disturbance_observer_recovers_a_constant_joint_torque() -> None:
    """The plant driven by τ while the observer is told τ − d: δ̂ → d (a first-order
    response at the bandwidth ω), for a moving arm in contact."""
    sc = load_scenario(RS1, {"observer.disturbance_bandwidth": 50.0, "observer.delay_periods": 0})
    P, C = pack_plant(sc), pack_controller(sc)
    S = np.zeros(layout.S_SIZE)
    x = np.zeros(layout.X_SIZE)
    x[layout.X_Q:layout.X_Q + 2] = sc.arm.q0
    d = (1.5, -0.7)
    T, est = sc.period, (0.0, 0.0)
    for k in range(1000):
        q1, q2, dq1, dq2 = x[0], x[1], x[2], x[3]
        J = (-math.sin(q1) - math.sin(q1 + q2), -math.sin(q1 + q2),
             math.cos(q1) + math.cos(q1 + q2), math.cos(q1 + q2))
        push_u(S, 0.0, 0.0)
        est = disturbance_update(C, S, k * T, q1, q2, dq1, dq2, J,
                                 contact_force(P, q1, q2, x[4], x[5]), 0)
        tau = (20.0 * math.sin(0.01 * k), 10.0 + 5.0 * math.cos(0.013 * k))
        record_effort(S, tau[0] - d[0], tau[1] - d[1])
        advance(P, x, tau[0], tau[1], 1.0)
        if k == 19:  # 20 ms = one time constant after the first difference
            assert est[0] == pytest.approx(d[0] * (1 - math.exp(-50.0 * 0.019)), rel=0.02)
    assert est == pytest.approx(d, abs=1e-3)  # the trapezoid of a moving contact force


def test_without_a_disturbance_the_observer_sees_none() -> None:
    """Model = truth, noise-free: δ̂ stays at the discretisation's level (< 1 mN·m)."""
    sc = load_scenario(RS1, {**CLEAN, "observer.disturbance_bandwidth": 30.0})
    assert max(abs(v) for v in _run(sc, 3.0)[layout.S_DOB:layout.S_DOB + 2]) < 1e-3


def test_inside_its_deadband_the_disturbance_observer_changes_no_effort() -> None:
    """Model = truth, noise-free: δ̂ stays inside a 0.01 N·m deadband, so the efforts, and
    every row, are the design's without the observer."""
    over = {**CLEAN, "estimator.inertia": True}
    base = simulate(load_scenario(RS1, over), 3.0).data
    dob = simulate(load_scenario(RS1, {**over, "observer.disturbance_bandwidth": 30.0,
                                       "observer.disturbance_deadband": 0.01}), 3.0).data
    assert np.array_equal(base, dob)


ERRORS = {  # the corners of the errors example1_real_sensor_robust.yaml states
    "nominal": {},
    "heavy tool, light arm, payload, friction, lag": {
        "environment.inertia": [[2.0, 0.0], [0.0, 2.0]], "arm.masses": [8.0, 8.0],
        "model.link_masses_scale": [1.25, 1.25], "arm.payload": 2.0, "model.payload_scale": 0.0,
        "drive.coulomb": [1.0, 1.0], "drive.viscous": [0.5, 0.5], "drive.lag_ms": [2.0, 2.0]},
    "light tool, heavy arm, friction, lag": {
        "environment.inertia": [[0.5, 0.0], [0.0, 0.5]], "arm.masses": [12.0, 12.0],
        "model.link_masses_scale": [1.0 / 1.2, 1.0 / 1.2],
        "drive.coulomb": [1.0, 1.0], "drive.viscous": [0.5, 0.5], "drive.lag_ms": [2.0, 2.0]},
}


@pytest.mark.parametrize("error", list(ERRORS))
def test_the_robust_scenario_meets_its_claims_under_the_errors_it_states(error: str) -> None:
    sc = load_scenario(ROBUST, {**ERRORS[error], "sensor.seed": 2})
    s = summary(simulate(sc))
    checks = check_claims(s, sc.claims)
    assert claims_met(s, checks), (error, checks)


def test_the_shipped_design_does_not_survive_them() -> None:
    """What the robust file is for: example1_real_sensor.yaml under the first corner."""
    sc = load_scenario(RS1, {**ERRORS["heavy tool, light arm, payload, friction, lag"],
                             "sensor.seed": 2})
    s = summary(simulate(sc))
    assert not claims_met(s, check_claims(s, sc.claims))


def test_the_switches_are_refused_where_they_cannot_work() -> None:
    with pytest.raises(Exception, match="inertia needs estimator.damping"):
        load_scenario(RS1, {"estimator.inertia": True, "estimator.damping": False})
    with pytest.raises(Exception, match="delay_periods <= 8"):
        load_scenario(RS1, {"observer.disturbance_bandwidth": 10.0,
                            "observer.delay_periods": 9})
    sc = load_scenario(RS1)
    assert replace(sc, drive=DriveParams()).drive == sc.drive
