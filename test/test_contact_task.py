"""The task around the law (kernel/task.py, issue 25): an approach from free space, the
contact handed to the law, a release; and the impact metrics (core/metrics.ContactStream)."""

from __future__ import annotations

import numpy as np
import pytest

from helpers import SCENARIOS, run_rows
from sliding_force.core.kernel import layout
from sliding_force.core.metrics import ContactStream
from sliding_force.core.scenario import load_scenario
from sliding_force.core.simulation import COLUMNS, simulate

EX1 = SCENARIOS / "example1.yaml"
APPROACH = {"environment.contact": "unilateral", "environment.surface": [0.005, 0.005],
            "approach.enabled": True, "approach.surface": [0.003, 0.003],
            "approach.speed": 0.02}
# the first design of the task (commit 0f97a84): every later switch off
FIRST = {"approach.start_moving": False, "approach.handover_rate": False,
         "approach.seed_stiffness": False, "approach.refine_time": 0.0,
         "approach.release_level": 0.0, "approach.hold_estimate": 0.0,
         "approach.estimate_after": 0.0, "approach.contact_speed": 0.0,
         "approach.accel_time": 0.1, "approach.touch_on_arm": False}


def run(over: dict, duration: float, path=EX1):
    return run_rows(path, {**APPROACH, **FIRST, **over}, duration)


def phases(rows: np.ndarray) -> list[tuple[float, str]]:
    ph, t = rows[:, layout.R_TASK], rows[:, layout.R_T]
    at = [0, *(np.flatnonzero(np.diff(ph)) + 1)]
    return [(float(t[i]), layout.PHASES[int(ph[i])]) for i in at]


def test_the_approach_finds_the_surface_and_hands_over_to_the_law() -> None:
    """At 20 mm/s along (1, 1)/√2 the surface 5 mm ahead on both axes is reached at
    ≈ 0.05 + 5e-3·√2/0.02 s; the controller located it within 0.3 mm though told 3 mm."""
    rows, S = run({}, 1.0)
    first = rows[np.flatnonzero(rows[:, layout.R_CONTACT] > 0)[0], layout.R_T]
    assert first == pytest.approx(0.05 + 5e-3 * np.sqrt(2) / 0.02, abs=0.01)
    seq = phases(rows)
    assert [p for _, p in seq] == ["approach", "contact"]
    assert first < seq[1][0] < first + 0.1        # detected from the force, soon after
    xs = S[layout.S_CONTACT_X:layout.S_CONTACT_X + 2]
    assert xs == pytest.approx([5e-3, 5e-3], abs=3e-4)


def test_no_surface_within_reach_is_a_miss_and_the_arm_holds() -> None:
    rows, _ = run({"environment.surface": [0.03, 0.03]}, 1.5)
    assert [p for _, p in phases(rows)] == ["approach", "missed"]
    assert not (rows[:, layout.R_CONTACT] > 0).any()
    q = rows[-200:, layout.R_Q:layout.R_Q + 2]
    assert np.ptp(q, axis=0).max() < 1e-4       # held


def test_a_press_and_release_retracts_and_leaves_the_surface() -> None:
    rows, _ = run({"reference.kind": "trapezoid", "reference.hold_time": 2.0}, 6.0)
    assert [p for _, p in phases(rows)] == ["approach", "contact", "retract"]
    assert (rows[-1, layout.R_CONTACT:layout.R_CONTACT + 2] == 0.0).all()


def test_without_the_approach_the_law_runs_from_the_first_sample() -> None:
    rows = simulate(load_scenario(EX1), duration=0.2).data
    assert set(rows[:, COLUMNS.index("task_phase")]) == {float(layout.PH_FORCE)}


def test_contact_stream_known_answers() -> None:
    """Touch at 0.1 s, leave at 0.3 and touch again at 0.35 (a bounce), release at 0.8 and
    leave at 0.85 (not a bounce); the effort jumps by 1 N·m in one ms at 0.2 s."""
    t = np.arange(0, 1.0, 1e-3)
    on = ((t >= 0.1) & (t < 0.3)) | ((t >= 0.35) & (t < 0.85))
    contact = np.column_stack([on, on]).astype(float)
    F = np.column_stack([np.where(on, 10.0, 0.0), np.where(on, 10.0, 0.0)])
    F[500, :] = 15.0
    F[900, :] = -0.5
    phase = np.where(t >= 0.8, layout.PH_RETRACT, layout.PH_CONTACT)
    tau = np.zeros((len(t), 2))
    tau[t >= 0.2, 1] = 1.0
    n = (1 / np.sqrt(2), 1 / np.sqrt(2))
    for piece in (7, 1000):
        s = ContactStream(n)
        for i in range(0, len(t), piece):
            sl = slice(i, i + piece)
            s.add(t[sl], F[sl], np.full_like(F[sl], 10.0), contact[sl], phase[sl], tau[sl])
        r = s.result(10 * np.sqrt(2), 0.4)
        assert r["first_contact_s"] == pytest.approx(0.1)
        assert r["bounces"] == 1
        assert r["peak_force_N"] == pytest.approx(15 * np.sqrt(2))
        assert r["overshoot_pct"] == pytest.approx(50.0)
        assert r["settling_s"] == pytest.approx(0.3)
        assert r["effort_max_Nm"] == 1.0
        assert r["effort_rate_max_Nm_per_s"] == pytest.approx(1000.0)
        assert r["release_undershoot_pct"] == pytest.approx(100 * 0.5 / 10)


def test_a_requested_release_brings_the_force_down_then_retracts() -> None:
    """SampledController.release (the controller node's ~/release) in contact: the law
    takes the force to 0 over the hand-over time with the estimate held, then the task
    retracts and the tool leaves the surface; the effort never jumps. Driven sample by
    sample as the node drives it (build_loop, Plant.advance)."""
    from sliding_force.core.law import Sample
    from sliding_force.core.reference import ReferenceSignal
    from sliding_force.core.simulation import build_loop

    sc = load_scenario(SCENARIOS / "approach_real_sensor.yaml")
    plant, ctrl = build_loop(sc)
    x = plant.initial_state()
    reference = ReferenceSignal(sc.reference)
    seen, force, taus = [], [], []
    asked_at = int(round(3.0 * sc.control_rate))
    for k in range(int(round(5.0 * sc.control_rate))):
        t = k * sc.period
        if k == asked_at:
            assert ctrl.phase == "contact" and ctrl.release_refused() is None
            ctrl.release()
        F = plant.contact_force(x)
        out = ctrl.update(t, Sample((x[0], x[1]), (x[2], x[3]), F),
                          reference(t + ctrl.lead_time))
        seen.append(ctrl.phase)
        force.append(np.hypot(*F))
        taus.append(out.tau)
        x = plant.advance(x, out.tau, sc.period, sc.integration_step)
    seen, force, taus = np.array(seen), np.array(force), np.array(taus)
    assert force[asked_at - 1] > 10.0 and seen[asked_at - 1] == "contact"
    retract = asked_at + int(np.flatnonzero(seen[asked_at:] == "retract")[0])
    # not at once: first the force comes down (below the release level at the retract)
    assert retract - asked_at >= int(round(sc.approach.handover_time * sc.control_rate))
    assert force[retract] < sc.approach.release_level + 0.2
    assert force[-500:].max() < 0.1  # off the surface (the sensor holds the tool's weight)
    # no jump in the effort at the request or at the retract: steps like the hold's
    steps = np.abs(np.diff(taus, axis=0)).max(axis=1)
    calm = steps[asked_at - 500:asked_at - 1].max()
    assert steps[asked_at - 1:retract + 50].max() < 10 * calm + 0.05, calm
