"""The contact design (issue 25; docs/contact.md): every later switch of the task off gives the
first design's rows bit for bit; known answers for what it adds (the refined surface, the
arm-side touch line, the braked hand-over, the two-speed approach, the holds, the release
window, the impact bounds); the shipped approach and release scenarios meet their claims."""

from __future__ import annotations

import hashlib
import math

import numpy as np
import pytest

from helpers import SCENARIOS, run_rows
from sliding_force.analysis.impact import bounce_ratio, critical_damping, tool_contact
from sliding_force.analysis.report import check_claims
from sliding_force.core.kernel import layout, task
from sliding_force.core.metrics import ContactStream
from sliding_force.core.pack import controller_state, pack_controller
from sliding_force.core.scenario import load_scenario
from sliding_force.core.simulation import simulate, summary
from sliding_force.sweep.runner import evaluate

EX1 = SCENARIOS / "example1.yaml"
RS1 = SCENARIOS / "example1_real_sensor.yaml"
APPROACH = SCENARIOS / "approach_real_sensor.yaml"
RELEASE = SCENARIOS / "press_release_real_sensor.yaml"
TASK = {"environment.contact": "unilateral", "environment.surface": [0.005, 0.005],
        "approach.enabled": True, "approach.surface": [0.003, 0.003], "approach.speed": 0.02}
# every switch added after commit 0f97a84, off (accel_time: that design's 0.1 s)
FIRST = {"approach.start_moving": False, "approach.handover_rate": False,
         "approach.seed_stiffness": False, "approach.refine_time": 0.0,
         "approach.release_level": 0.0, "approach.hold_estimate": 0.0,
         "approach.estimate_after": 0.0, "approach.contact_speed": 0.0,
         "approach.accel_time": 0.1, "approach.touch_on_arm": False}
# sha256 (first 16 hex digits) of 1.5 s of rows at commit 0f97a84, from its own defaults; the
# sliding real-sensor cases re-recorded at the merge of issue 23's steps 11–14 (the law changed)
FIRST_ROWS = {
    "pi": ((RS1, {"controller.type": "pi"}), "d6558cc0abc85bc2"),
    "admittance": ((RS1, {"controller.type": "admittance"}), "c34794813e2e8213"),
    "ideal": ((EX1, {}), "a3072a6684ea962f"),
    "real": ((RS1, {}), "751dd6b407f8b8b3"),
    "release": ((RS1, {"reference.kind": "trapezoid", "reference.ramp_time": 0.5,
                       "reference.hold_time": 0.3, "reference.release_time": 0.5}),
                "4862de1067a5daac"),
    "stiff": ((RS1, {"environment.stiffness": [[1e5, 0], [0, 1e5]], "approach.speed": 0.05}),
              "671fa9c0a78699d4"),
}


def rows_hash(data: np.ndarray) -> str:
    return hashlib.sha256(np.ascontiguousarray(data).tobytes()).hexdigest()[:16]


@pytest.mark.parametrize("name", list(FIRST_ROWS))
def test_every_new_switch_off_gives_the_first_designs_rows(name: str) -> None:
    """The sliding cases also run the law, estimator and observer (eqs. 4–34): a change of
    those changes their rows with the task's switches off as on; re-record the hash then
    (rows_hash of the same run at the commit that changed the law)."""
    (path, over), want = FIRST_ROWS[name]
    data = simulate(load_scenario(path, {**TASK, **over, **FIRST}), duration=1.5).data
    assert rows_hash(data) == want


def run(path, over: dict, duration: float):
    return run_rows(path, over, duration)


NOISE_FREE = {"sensor.noise_std": 0.0, "sensor.quantum": 0.0}


@pytest.mark.parametrize("k_e, refined_um, touch_um", [(1e3, 15.0, 100.0), (1e4, 2.0, 25.0),
                                                       (1e5, 2.0, 50.0)])
def test_the_refined_surface_on_a_noise_free_run(k_e: float, refined_um: float,
                                                 touch_um: float) -> None:
    """The surface 5 mm ahead: the law's origin after the refinement is within refined_um
    µm of it on both axes, where the first design's touch (the tool's line, no refinement)
    is more than touch_um µm off (the tool's inertia in the touch's samples)."""
    K = {"environment.stiffness": [[k_e, 0], [0, k_e]], **NOISE_FREE}
    _, S = run(APPROACH, K, 4.0)
    err = np.abs(S[layout.S_CONTACT_X:layout.S_CONTACT_X + 2] - 0.005) * 1e6
    assert err.max() < refined_um
    _, S = run(APPROACH, {**K, "approach.refine_time": 0.0, "approach.touch_on_arm": False},
               4.0)
    err = np.abs(S[layout.S_CONTACT_X:layout.S_CONTACT_X + 2] - 0.005) * 1e6
    assert err.min() > touch_um


def test_the_touch_against_the_arm_locates_a_stiff_surface() -> None:
    """On 10⁵ N/m with the realistic sensor the touch's line against the arm's position
    (encoders) is within 10 µm; against the tool's (x_r − K_s⁻¹F, the sensor's noise in
    both coordinates) over 50 µm off."""
    K = {"environment.stiffness": [[1e5, 0], [0, 1e5]]}
    errs = []
    for arm in (True, False):
        _, S = run(APPROACH, {**K, "approach.touch_on_arm": arm}, 2.0)
        errs.append(np.abs(S[layout.S_TOUCH_XS:layout.S_TOUCH_XS + 2] - 0.005).max() * 1e6)
    assert errs[0] < 10.0 < 50.0 < errs[1]


def test_braked_reaches_rest_smoothly() -> None:
    """f0 + ḟ0 g(τ): starts at (f0, ḟ0, 0), ends at rest at f0 + ḟ0 T/2; its rates are the
    derivatives of its value (central differences)."""
    f0, df0, T = 1.0, 36.0, 0.25
    assert task.braked(f0, df0, T, 0.0) == (f0, df0, 0.0)
    assert task.braked(f0, df0, T, T) == (f0 + 0.5 * df0 * T, 0.0, 0.0)
    h = 1e-6
    for tau in np.linspace(0.01, T - 0.01, 7):
        v, dv, ddv = task.braked(f0, df0, T, tau)
        lo, hi = task.braked(f0, df0, T, tau - h), task.braked(f0, df0, T, tau + h)
        assert dv == pytest.approx((hi[0] - lo[0]) / (2 * h), rel=1e-6)
        assert ddv == pytest.approx((hi[1] - lo[1]) / (2 * h), rel=1e-5, abs=1e-6)
        assert 0.0 <= dv <= df0


def test_the_approach_slows_to_the_contact_speed_before_the_told_surface() -> None:
    """At 50 mm/s to a surface told 15 mm away per axis (21.2 mm along n) the target reaches
    50 mm/s, slows to 5 mm/s, and moves at 5 mm/s from 4.5 mm (along n) before the told
    surface on; its speed and acceleration are continuous."""
    sc = load_scenario(APPROACH, {"approach.speed": 0.05, "approach.surface": [0.015, 0.015]})
    C = pack_controller(sc)
    S = controller_state(C)
    n = task.direction(C)
    t = np.arange(0.0, 1.5, 1e-3)
    tgt = [task.approach_target(C, S, float(tt), n) for tt in t]
    p = np.array([x[0][0] * n[0] + x[0][1] * n[1] for x in tgt])
    v = np.array([x[1][0] * n[0] + x[1][1] * n[1] for x in tgt])
    a = np.array([x[2][0] * n[0] + x[2][1] * n[1] for x in tgt])
    assert v.max() == pytest.approx(0.05)
    slow = int(np.flatnonzero((v <= 0.005 + 1e-12) & (t > 0.3))[0])
    assert p[slow] == pytest.approx(0.015 * math.sqrt(2) - 0.0045, abs=2e-5)
    assert np.all(np.abs(v[slow:] - 0.005) < 1e-12)
    assert np.abs(np.diff(v)).max() < 0.05 * 1.875 / 0.3 * 1e-3 * 1.01  # smoothstep's peak
    assert np.abs(np.diff(a)).max() < 1e-3 * 0.05 * 5.8 / 0.3 ** 2       # and its jerk


def test_the_adaptation_is_held_through_the_impact_and_in_the_release() -> None:
    rows, S = run(RELEASE, {}, 8.0)
    t, K = rows[:, 0], rows[:, layout.R_KHAT]
    tc = S[layout.S_CONTACT_T]
    hold = (t > tc + 0.002) & (t < tc + 0.3 - 0.002)
    assert np.ptp(K[hold]) == 0.0                       # held through the impact
    assert np.ptp(K[(t > tc + 0.35) & (t < 3.0)]) > 0.0  # adapting while pressed
    fd = rows[:, layout.R_FD]
    release = t > t[np.flatnonzero(fd[t > 4.0] < 5.0)[0] + int(4.0 * 1000)] + 0.002
    assert np.ptp(K[release]) == 0.0                    # held in the release


def test_the_release_window_follows_the_desired_force() -> None:
    """A negative force while the task presses is not the release's (it is a bounce); one
    after the desired force along n fell below half its largest is, before the retract."""
    t = np.arange(0.0, 1.0, 1e-3)
    Fd = np.column_stack([np.where(t < 0.6, 10.0, 2.0)] * 2)
    F = Fd.copy()
    F[300] = -0.2   # pressing
    F[700] = -0.3   # releasing, still in the contact phase
    contact = np.ones((len(t), 2))
    contact[300] = 0.0
    phase = np.full(len(t), layout.PH_CONTACT)
    s = ContactStream((1 / math.sqrt(2), 1 / math.sqrt(2)))
    s.add(t, F, Fd, contact, phase, np.zeros((len(t), 2)))
    r = s.result(10 * math.sqrt(2), None)
    assert r["bounces"] == 1
    assert r["release_undershoot_pct"] == pytest.approx(100 * 0.3 / 10)


def test_impact_bounds_known_answers() -> None:
    """tan θ = θ at θ = 4.4934 gives k_e/k_s = 4.6033; an undamped tool stays on a surface
    below that ratio and leaves one above it at any speed; enough damping holds it."""
    assert bounce_ratio() == pytest.approx(4.6033, abs=1e-4)
    assert not tool_contact(1e4, 4.5e4, 1.0, 0.02)["left"]
    for v in (0.001, 0.05):
        assert tool_contact(1e4, 4.7e4, 1.0, v)["left"]
    c = critical_damping(1e4, 1e5, 1.0, 0.0354)
    assert not tool_contact(1e4, 1e5, 1.0, 0.0354, c_e=1.01 * c)["left"]
    assert tool_contact(1e4, 1e5, 1.0, 0.0354, c_e=0.99 * c)["left"]


@pytest.mark.parametrize("seed", [1, 2, 3])
def test_the_approach_scenario_meets_its_claims(seed: int) -> None:
    sc = load_scenario(APPROACH, {"sensor.seed": seed})
    held = check_claims(summary(simulate(sc)), sc.claims)
    assert held and all(held.values()), held


@pytest.mark.parametrize("seed", [1, 2, 3])
def test_the_release_scenario_meets_its_claims(seed: int) -> None:
    sc = load_scenario(RELEASE, {"sensor.seed": seed})
    held = check_claims(summary(simulate(sc)), sc.claims)
    assert held and all(held.values()), held


def test_sweep_rows_carry_the_contact_columns() -> None:
    r = evaluate(dict(load_scenario(APPROACH).values), 4.0, 1.0)
    assert r["first_contact_s"] == pytest.approx(1.565)
    assert r["contact_bounces"] == 0 and r["contact_at_end"] == 1
    b = evaluate(dict(load_scenario(RS1).values), 0.5, 0.2)
    assert b["first_contact_s"] is None and b["contact_bounces"] is None
