"""core/plant.Plant against MuJoCo (test/tools/mujoco_plant.py), an independent engine
modelling eq. 1 exactly: the same effort sequence through both, joint angles and the true
contact force compared sample by sample (issue 24, item 5; goal: 1 s, friction off,
1e-6 rad and 1e-4 N).
"""

from __future__ import annotations

import math
import re
import sys
from pathlib import Path

import mujoco
import numpy as np
import pytest

sys.path.insert(0, str(Path(__file__).resolve().parent / "tools"))

from engine_runs import (  # noqa: E402
    CLOSED_LOOP_CASES,
    DAMPED,
    ONE_PERCENT_OFF,
    OPEN_LOOP_CASES,
    ROTATED_SENSOR,
    case_run,
    convergence,
    differences,
    example,
    max_differences,
    open_loop,
    recorded,
    run_mujoco,
    run_ours,
)
from mujoco_plant import POINT_INERTIA, MujocoPlant, mjcf  # noqa: E402
from sliding_force.core.arm import Arm  # noqa: E402
from sliding_force.core.simulation import simulate  # noqa: E402

ANGLE_TOL, FORCE_TOL = 1e-6, 1e-4  # rad, N: issue 24's goal
DURATION = 1.0  # s


@pytest.mark.parametrize("name", list(OPEN_LOOP_CASES))
def test_open_loop_efforts_give_the_same_trajectory(name):
    sc, efforts, _ = case_run(OPEN_LOOP_CASES[name], False, DURATION)
    dq, dF = differences(sc, efforts, spring=OPEN_LOOP_CASES[name][2])
    assert dq < ANGLE_TOL and dF < FORCE_TOL, (dq, dF)


@pytest.mark.parametrize("name", list(CLOSED_LOOP_CASES))
def test_closed_loop_efforts_give_the_same_trajectory(name):
    sc, efforts, result = case_run(CLOSED_LOOP_CASES[name], True, DURATION)
    assert not result.diverged
    # what the plant applied, replayed through our plant, is the closed loop bit for bit
    ours = run_ours(sc, efforts)
    assert max_differences(ours, recorded(result)) == (0.0, 0.0)
    mj = run_mujoco(MujocoPlant(sc, CLOSED_LOOP_CASES[name][2]), efforts, sc.period)
    dq, dF = max_differences(ours, mj)
    assert dq < ANGLE_TOL and dF < FORCE_TOL, (dq, dF)


def test_same_step_difference_is_roundoff_while_rk4_error_shrinks_at_fourth_order():
    """Both engines run the same RK4 on the same equations: halving both steps shrinks each
    one's distance to a fine-step solution 16-fold, and their mutual difference stays far
    below that integration error at every step."""
    sc = example("example1")
    rows = convergence(sc, open_loop(sc, DURATION))
    for _, e_ours, e_mj, (dq, dF) in rows:
        assert dq < 0.01 * min(e_ours[0], e_mj[0]) and dF < 0.01 * min(e_ours[1], e_mj[1])
    for engine in (1, 2):
        for coarse, fine in zip(rows, rows[1:], strict=False):
            orders = [math.log2(c / f) for c, f in zip(coarse[engine], fine[engine], strict=True)]
            assert all(3.5 < p < 4.5 for p in orders), (engine, orders)


def test_point_masses_negligible_inertia_is_below_the_tolerance():
    """MuJoCo needs a positive inertia: the effect grows linearly with it, so a million
    times POINT_INERTIA still stays under the tolerance and POINT_INERTIA is ~1e-6 of that."""
    sc = example("example1")
    efforts = open_loop(sc, DURATION)
    big = [differences(sc, efforts, point_inertia=i) for i in (1e6 * POINT_INERTIA,
                                                                1e7 * POINT_INERTIA)]
    assert big[0][0] < ANGLE_TOL and big[0][1] < FORCE_TOL
    assert big[1][0] / big[0][0] == pytest.approx(10.0, rel=0.01)
    assert big[1][1] / big[0][1] == pytest.approx(10.0, rel=0.01)


@pytest.mark.parametrize("what", list(ONE_PERCENT_OFF))
def test_the_comparison_catches_a_one_percent_model_error(what):
    sc = example("example1")
    dq, dF = differences(sc, open_loop(sc, DURATION),
                         mj_sc=example("example1", ONE_PERCENT_OFF[what]))
    assert dq > ANGLE_TOL or dF > FORCE_TOL, (what, dq, dF)


def test_the_comparison_catches_replaying_the_commanded_instead_of_the_applied_efforts():
    sc = example("example1_real_sensor")
    result = simulate(sc, duration=DURATION)
    commanded = np.column_stack((result.col("tau_1"), result.col("tau_2")))[:-1]
    _, dF = max_differences(run_ours(sc, commanded), recorded(result))
    assert dF > FORCE_TOL


@pytest.mark.parametrize("mass_model", ["point", "rod"])
def test_mujoco_mass_matrix_and_gravity_are_the_arms(mass_model):
    sc = example("example1", {**DAMPED, "arm.mass_model": mass_model,
                              "arm.gravity": [3.0, -9.81]})
    arm, mj = Arm(sc.arm), MujocoPlant(sc)
    M = np.zeros((4, 4))
    for q in [(0.0, math.pi / 2), (0.7, -1.1), (-2.0, 2.5)]:
        mj.data.qpos[:2], mj.data.qvel[:] = q, 0.0
        mujoco.mj_forward(mj.model, mj.data)
        mujoco.mj_fullM(mj.model, mj.data, M)
        H = np.array(arm.mass_matrix(q)).reshape(2, 2)
        inertia = POINT_INERTIA * np.array([[2.0, 1.0], [1.0, 1.0]]) if mass_model == "point" \
            else 0.0
        np.testing.assert_allclose(M[:2, :2], H + inertia, rtol=1e-13, atol=1e-13)
        np.testing.assert_allclose(M[2:, 2:], np.diag([1.0, 1.5]), rtol=1e-15)
        np.testing.assert_allclose(mj.data.qfrc_bias[:2], arm.gravity_torque(q),
                                   rtol=1e-13, atol=1e-12)
        # the tool's weight is compensated: eq. 1's environment has none
        np.testing.assert_allclose(mj.data.qfrc_gravcomp[2:], mj.data.qfrc_bias[2:],
                                   rtol=0.0, atol=1e-15)


def test_models_outside_eq1s_linear_diagonal_form_are_refused():
    with pytest.raises(ValueError, match="saturating"):
        mjcf(example("example2"))
    with pytest.raises(ValueError, match="diagonal"):
        mjcf(example("example1", {"environment.stiffness": [[1.0e3, 10.0], [10.0, 1.0e3]]}))
    with pytest.raises(ValueError, match="isotropic"):
        mjcf(example("example1", ROTATED_SENSOR), spring="tendon")


def test_mujoco_stays_a_test_and_bench_dependency():
    root = Path(__file__).resolve().parents[1]
    assert "mujoco" not in (root / "requirements.txt").read_text()
    assert "mujoco" in (root / "requirements-dev.txt").read_text()
    imports = re.compile(r"^\s*(import|from)\s+mujoco\b", re.MULTILINE)
    for path in (root / "sliding_force").rglob("*.py"):
        assert not imports.search(path.read_text()), path
