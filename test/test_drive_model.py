"""Truth and model apart (issue 24): the drives' friction, saturation and lag in the plant,
a payload, and the controller's model as factors on the truth."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest

from helpers import SCENARIOS
from sliding_force.core.arm import Arm, ArmParams
from sliding_force.core.kernel import layout
from sliding_force.core.kernel import plant as kplant
from sliding_force.core.pack import pack_arm, pack_controller, pack_plant
from sliding_force.core.params import DriveParams, ModelParams
from sliding_force.core.plant import Plant
from sliding_force.core.scenario import load_scenario
from sliding_force.core.sensor import Sensor
from sliding_force.core.simulation import simulate

EX1 = SCENARIOS / "example1_real_sensor.yaml"


def plant_of(drive: DriveParams) -> Plant:
    sc = load_scenario(EX1)
    return Plant(Arm(sc.arm), Sensor(sc.sensor), sc.environment, sc.limits, drive)


def test_friction_is_viscous_coulomb_and_stribeck_with_a_smooth_sign() -> None:
    d = DriveParams(viscous=(0.5, 0.2), coulomb=(1.0, 2.0), stiction=(0.5, 0.0),
                    stribeck_velocity=(0.01, 0.01), smoothing_velocity=(1e-3, 1e-3))
    P = plant_of(d).P
    assert kplant.friction(P, 0, 0.0) == 0.0
    assert kplant.friction(P, 0, 1.0) == pytest.approx(0.5 + 1.0, rel=1e-12)
    assert kplant.friction(P, 0, -1.0) == pytest.approx(-(0.5 + 1.0), rel=1e-12)
    # just past the smoothing speed: Coulomb plus nearly all of the static excess
    assert kplant.friction(P, 0, 1e-3) == pytest.approx(
        0.5 * 1e-3 + (1.0 + 0.5 * math.exp(-0.01)) * math.tanh(1.0), rel=1e-12)
    assert kplant.friction(P, 1, 5.0) == pytest.approx(0.2 * 5.0 + 2.0, rel=1e-12)


def test_friction_enters_the_joint_equation_as_a_torque() -> None:
    """q̈ with friction = q̈ without it − H*⁻¹ τ_f(q̇), the rest of ẋ unchanged."""
    d = DriveParams(viscous=(0.5, 0.2), coulomb=(1.0, 2.0))
    with_f, without = plant_of(d), plant_of(DriveParams())
    rng = np.random.default_rng(3)
    for _ in range(20):
        x = (*rng.uniform(-1, 1, 2) + (0.0, 1.5), *rng.uniform(-2, 2, 2),
             *rng.uniform(-1e-3, 1e-3, 4), 0.0, 0.0)
        tau = tuple(rng.uniform(-5, 5, 2))
        a, b = with_f.derivative(x, tau), without.derivative(x, tau)
        tf = (kplant.friction(with_f.P, 0, x[2]), kplant.friction(with_f.P, 1, x[3]))
        H = with_f.arm.mass_matrix((x[0], x[1]))
        want = np.linalg.solve(np.array(H).reshape(2, 2), tf)
        assert np.allclose(np.array(b[2:4]) - np.array(a[2:4]), want, rtol=1e-9, atol=1e-12)
        assert a[:2] == b[:2] and a[4:] == b[4:]


def test_a_lagged_drive_follows_a_held_command_exactly_and_saturates() -> None:
    """τ_a(t) = u (1 − e^{−t/T}) for a step u from rest, to the last bit the exact solution
    gives; the command is clipped to the drive's limit first."""
    p = plant_of(DriveParams(lag_ms=(2.0, 5.0), max_torque=(1e6, 3.0)))
    x = p.initial_state()
    t = 0.0
    for _ in range(10):
        x = p.advance(x, (10.0, 10.0), 1e-3, 5e-4)
        t += 1e-3
        ta = x[layout.X_TORQUE:layout.X_TORQUE + 2]
        assert ta[0] == pytest.approx(10.0 * (1 - math.exp(-t / 2e-3)), rel=1e-12)
        assert ta[1] == pytest.approx(3.0 * (1 - math.exp(-t / 5e-3)), rel=1e-12)


def test_with_a_lag_rk4_still_converges_at_fourth_order() -> None:
    p = plant_of(DriveParams(lag_ms=(2.0, 2.0), viscous=(1.0, 1.0)))

    def q_after(step: float) -> np.ndarray:
        x = p.initial_state()
        for k in range(50):
            x = p.advance(x, (20.0 * math.sin(k / 7), -15.0), 1e-3, step)
        return np.array(x[:4])

    errs = [np.max(np.abs(q_after(h) - q_after(5e-4 / 32))) for h in (5e-4, 2.5e-4)]
    assert 12.0 < errs[0] / errs[1] < 20.0, errs


def test_ideal_drives_leave_the_loop_bit_for_bit() -> None:
    sc = load_scenario(EX1)
    base = simulate(sc, duration=0.5).data
    same = replace(sc, drive=DriveParams(max_torque=(1e6, 1e6)), model=ModelParams())
    assert np.array_equal(simulate(same, duration=0.5).data, base)
    lag = simulate(replace(sc, drive=DriveParams(lag_ms=(2.0, 2.0))), duration=0.5).data
    assert not np.array_equal(lag, base)


def test_a_payload_is_a_point_mass_at_link_2s_tip() -> None:
    """With point masses a payload m_p equals a heavier link 2 (m_2 + m_p at its tip); with
    rods it adds m_p l² terms and moves link 2's centre of mass for gravity."""
    a = pack_arm(ArmParams(masses=(10.0, 10.0), payload=2.0))
    b = pack_arm(ArmParams(masses=(10.0, 12.0)))
    for i in (layout.A_A, layout.A_B, layout.A_C, layout.M2, layout.LC2):
        assert a[i] == pytest.approx(b[i], rel=1e-14)
    r = pack_arm(ArmParams(masses=(10.0, 10.0), mass_model="rod", payload=2.0))
    r0 = pack_arm(ArmParams(masses=(10.0, 10.0), mass_model="rod"))
    assert r[layout.A_C] == pytest.approx(r0[layout.A_C] + 2.0, rel=1e-14)
    assert r[layout.M2] * r[layout.LC2] == pytest.approx(10.0 * 0.5 + 2.0 * 1.0, rel=1e-14)


def test_the_controller_packs_what_it_believes_and_the_plant_the_truth() -> None:
    """Truth 12 kg links and a 2 kg payload, the controller told 10 kg and no payload: its
    C holds a 10 kg arm without payload, the plant's P the true one."""
    sc = load_scenario(EX1, {"arm.masses": [12.0, 12.0], "arm.payload": 2.0,
                             "model.link_masses_scale": [10.0 / 12.0, 10.0 / 12.0],
                             "model.payload_scale": 0.0,
                             "model.sensor_stiffness_scale": [1.1, 1.1]})
    told = load_scenario(EX1, {"arm.masses": [10.0, 10.0], "sensor.stiffness": [1.1e4, 1.1e4]})
    C, C_told = pack_controller(sc), pack_controller(told)
    for i in (layout.A_A, layout.A_B, layout.A_C, layout.M2):
        assert C[i] == pytest.approx(C_told[i], rel=1e-14)
    assert C[layout.KS] == pytest.approx(1.1e4, rel=1e-14)
    P = pack_plant(sc)
    assert P[layout.M2] == 14.0 and P[layout.KS] == 1.0e4
