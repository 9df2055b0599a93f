"""Tracking a moving desired force on the real sensor (issue 23, item 4; docs/real_sensor.md,
steps 11–14): the switches off reproduce the design without them bit for bit, known answers
of the reference model, the reference-relative eq. 18 and the observer's input ramp, and the
shipped tracking scenarios meet their claims headless."""

from __future__ import annotations

import hashlib
import math

import numpy as np
import pytest
from scipy.linalg import expm

from helpers import SCENARIOS
from sliding_force.analysis.report import check_claims
from sliding_force.core.kernel import layout
from sliding_force.core.kernel.law import injected_reference, model_hei, relative_sliding_law
from sliding_force.core.kernel.observer import (
    _model,
    observer_start,
    observer_step,
    ramp_taylor,
    reference_model,
)
from sliding_force.core.pack import controller_state, pack_controller
from sliding_force.core.scenario import load_scenario
from sliding_force.core.simulation import simulate, summary

# every switch of steps 11–14 off: the real-sensor design as it was before them
OFF = {"observer.input_ramp": False, "observer.model_change_variance": False,
       "observer.reference_model": False, "observer.reference_absorption": False,
       "observer.reference_damping": 0.0, "observer.reference_stiffness_time": 0.0}
SINE = {"reference.kind": "sine", "reference.value": [10.0, 10.0],
        "reference.amplitude": [2.0, 2.0], "reference.frequency_hz": 1.0}
# sha256 (first 16 hex digits) of the columns below, column after column, of 2 s runs,
# computed with the code and scenario files of 52f2d37, before these switches existed
# (regenerate only for an intended change of the design without them)
BEFORE_COLUMNS = ("t", "F_x", "F_y", "Fm_x", "Fm_y", "Fd_x", "Fd_y", "xe_x", "xe_y", "dxe_x",
                  "dxe_y", "s_x", "s_y", "tau_1", "tau_2", "q_1", "q_2", "dq_1", "dq_2",
                  "Khat_11", "Khat_12", "Khat_21", "Khat_22", "Dk_11", "Dk_12", "Dk_21",
                  "Dk_22", "e_x", "e_y", "K_11", "K_12", "K_21", "K_22")
BEFORE = {
    ("example1_real_sensor", "ramp"): "5b79fb98d4945308",
    ("example1_real_sensor", "sine"): "440e43231a8ccb51",
    ("example2_real_sensor", "ramp"): "5c4f0c4daeb0590b",
    ("example2_real_sensor", "sine"): "d68f3f8fe0a9847e",
    ("example1_real_sensor_dds", "ramp"): "7a7c50fc156051ff",
    ("example1_real_sensor_dds", "sine"): "8adbcd10a38b28f8",
}


def _rows_digest(stem: str, over: dict) -> str:
    r = simulate(load_scenario(SCENARIOS / f"{stem}.yaml", over), 2.0)
    columns = np.stack([r.col(c) for c in BEFORE_COLUMNS])
    return hashlib.sha256(columns.tobytes()).hexdigest()[:16]


@pytest.mark.parametrize("stem, ref", sorted(BEFORE))
def test_the_switches_off_are_the_design_without_them_bit_for_bit(stem: str, ref: str) -> None:
    over = {**OFF, **(SINE if ref == "sine" else {})}
    assert _rows_digest(stem, over) == BEFORE[(stem, ref)]


def test_the_reference_models_values_do_nothing_while_it_is_off() -> None:
    off = {**OFF, **SINE}
    a = simulate(load_scenario(SCENARIOS / "example1_real_sensor.yaml", off), 1.0).data
    b = simulate(load_scenario(SCENARIOS / "example1_real_sensor.yaml", {
        **off, "observer.reference_damping": 7.0, "observer.reference_stiffness_time": 0.3}),
        1.0).data
    assert a.tobytes() == b.tobytes()


# -- known answers --------------------------------------------------------------------------
def _forced(t: float, w: float, A: float, k: float, m: float):
    """x, ẋ, ẍ, x⃛ of m ẍ + k x = F₀ + A sin(w t), its particular (undamped, forced) part."""
    g = A / (k - m * w * w)
    return (g * math.sin(w * t), g * w * math.cos(w * t), -g * w * w * math.sin(w * t),
            -g * w ** 3 * math.cos(w * t))


def test_the_injection_vanishes_on_the_references_own_trajectory() -> None:
    """Exact model (K̂ = K_e, Ĉ = C_e = 0, H_e known), no damping of the model's free motion:
    the reference model started on the forced response of H_e ẍ + K̂ x = F_d stays on it
    (RK4 over 2 s), and on that trajectory F_d* = F_d − B (ẋ_e − ẋ_d) and its two derivatives
    are F_d's: the injection leaves a moving reference as it is; F_d − B ẋ_e does not."""
    sc = load_scenario(SCENARIOS / "example1_real_sensor.yaml", {
        **SINE, "observer.reference_damping": 0.0, "observer.reference_stiffness_time": 0.0,
        "estimator.damping": False})
    C = pack_controller(sc)
    S = controller_state(C)
    k, m, A, w, F0 = 1000.0, 1.0, 2.0, 2.0 * math.pi, 10.0
    K, Ki = (k, 0.0, 0.0, k), (1.0 / k, 0.0, 0.0, 1.0 / k)
    x, v, _, _ = _forced(0.0, w, A, k, m)
    S[layout.S_REF:layout.S_REF + 4] = (F0 + k * x, F0 + k * x, v, v)  # f_d = K̂ x_d
    S[layout.S_REF_HAS] = 1.0
    T = sc.period
    for n in range(1, 2001):
        t = n * T
        Fd = (F0 + A * math.sin(w * t),) * 2
        dFd = (A * w * math.cos(w * t),) * 2
        ddFd = (-A * w * w * math.sin(w * t),) * 2
        vd, ad, jd = reference_model(C, S, Fd, dFd, ddFd, K, Ki, m, m)
    x, v, a, j = _forced(t, w, A, k, m)
    assert vd == pytest.approx((v, v), abs=1e-9) and ad == pytest.approx((a, a), abs=1e-7)
    assert jd == pytest.approx((j, j), abs=1e-5)
    # the environment on that trajectory: F_s = F_d, f_e = K x, ẋ_e = ẋ_d
    F, dF, fe, ve = Fd, dFd, (F0 + k * x,) * 2, (v, v)
    star = injected_reference(C, S, F, dF, fe, ve, K, m, m, Fd, dFd, ddFd, vd, ad, jd)
    for got, want in zip(star, (Fd, dFd, ddFd), strict=True):
        assert got == pytest.approx(want, abs=1e-4)
    z = (0.0, 0.0)
    absolute = injected_reference(C, S, F, dF, fe, ve, K, m, m, Fd, dFd, ddFd, z, z, z)
    assert abs(absolute[0][0] - Fd[0]) > 0.5  # B ẋ_e: 63 N·s/m × 12 mm/s of motion


def test_reference_relative_absorption_vanishes_on_the_references_robot_motion() -> None:
    """Eq. 18 with ẋ_r − v_d (and H_r a_d + C_r v_d out of its power): when the robot moves as
    the reference implies and s = 0 its term is zero, u = û; the paper's eq. 18 (v_d = 0)
    pulls the same moving robot back by a force of the order of G ẋ_r."""
    sc = load_scenario(SCENARIOS / "example1_real_sensor.yaml")
    C = pack_controller(sc)
    H_r, C_r, g_r = (10.0, 0.0, 0.0, 20.0), (0.0, 0.0, 0.0, 0.0), (0.0, 0.0)
    v_d, a_d = (0.0125, -0.004), (0.3, 0.1)
    F, dF = (10.0, 9.0), (12.0, 4.0)  # on the reference: s = 0
    x_e, K, D, phi = (0.01, 0.009), (1e3, 0.0, 0.0, 1e3), (3.0, 0.0, 0.0, 3.0), (1e3, 1e3)
    args = (C, H_r, C_r, g_r, v_d, F, dF, x_e, v_d, F, dF, (0.0, 0.0), K, D, phi,
            model_hei(C))
    u_rel, s = relative_sliding_law(*args, v_d, a_d)
    assert s == (0.0, 0.0)
    Coff = C.copy()
    Coff[layout.C_ABSORB] = layout.ABSORB_OFF
    u_hat, _ = relative_sliding_law(Coff, *args[1:], v_d, a_d)
    assert u_rel == pytest.approx(u_hat, abs=1e-12)
    u_paper, _ = relative_sliding_law(*args, (0.0, 0.0), (0.0, 0.0))
    assert abs(u_paper[0] - u_hat[0]) > 0.1


def test_the_ramp_column_is_the_integral_of_a_ramp_input() -> None:
    """ramp_taylor(A, T) = ∫₀ᵀ e^{A(T−s)} s/T ds: the (1, 3) block of e^{MT} for
    M = [[A, I, 0], [0, 0, I/T], [0, 0, 0]] (Van Loan)."""
    ks, m, k, T = 1e4, 1.0, 1e3, 1e-3
    A = np.array([[0.0, 1.0, 0.0], [-ks / m, 0.0, -1.0 / m], [0.0, k, 0.0]])
    n = 3
    M = np.zeros((3 * n, 3 * n))
    M[:n, :n], M[:n, n:2 * n], M[n:2 * n, 2 * n:] = A, np.eye(n), np.eye(n) / T
    assert ramp_taylor(A, T) == pytest.approx(expm(M * T)[:n, 2 * n:], rel=1e-12, abs=1e-20)


@pytest.mark.parametrize("ramp, bias", [(False, True), (True, False)])
def test_the_observer_is_unbiased_in_motion_only_with_the_input_ramp(ramp: bool,
                                                                      bias: bool) -> None:
    """A noise-free contact moving as a sine (exact model: H_e ẍ + k x = k_s (x_r − x)): the
    filter fed x_r's mean over each period underestimates ẋ_e by T² k_s ẋ_r/(12 H_e), i.e.
    T² (k_s + k)/(12 H_e) = 0.092 % of ẋ_e (the position its ZOH of the mean gets wrong each
    period, made up by the velocity); with the ramp the error is rounding."""
    sc = load_scenario(SCENARIOS / "example1_real_sensor.yaml", {"observer.input_ramp": ramp,
                                                                 "estimator.damping": False})
    C = pack_controller(sc)
    S = controller_state(C)
    ks, m, k, T = 1e4, 1.0, 1e3, sc.period
    w, a = 2.0 * math.pi, 0.002

    def truth(t):  # x_e, ẋ_e, x_r, ẋ_r
        x, v, acc = a * math.sin(w * t), a * w * math.cos(w * t), -a * w * w * math.sin(w * t)
        jerk = -a * w ** 3 * math.cos(w * t)
        return x, v, x + (m * acc + k * x) / ks, v + (m * jerk + k * v) / ks

    x, v, xr, vr = truth(0.0)
    observer_start(C, S, x, x, k, k, m, m)
    S[layout.S_OBS + layout.OBS_Z + 1], S[layout.S_OBS + layout.OBS_Z + 2] = v, k * x
    _model(C, S, layout.S_OBS, ks, m, k)
    errs = []
    for n in range(1, 3001):
        x, v, xr1, vr1 = truth(n * T)
        xm = 0.5 * (xr + xr1) + T * (vr - vr1) / 12.0
        observer_step(C, S, 0, xm, x, k, 0.0, m, xr1 - xr)
        xr, vr = xr1, vr1
        if n > 2000:
            errs.append((S[layout.S_OBS + layout.OBS_Z + 1] - v, v))
    e = np.array(errs)
    gain = float(np.dot(e[:, 0], e[:, 1]) / np.dot(e[:, 1], e[:, 1]))
    if bias:
        assert gain == pytest.approx(-T * T * (ks + k) / (12.0 * m), rel=0.02)
    else:
        assert abs(gain) < 1e-6


# -- the goals, headless --------------------------------------------------------------------
@pytest.mark.parametrize("ex", [1, 2])
def test_the_real_sensor_designs_track_a_sine_within_the_goals(ex: int) -> None:
    """A 2 N sine on 10 N, RMS error over the last 5 s, % of the amplitude (issue 23): ≤ 1 /
    1 / 3 % at 0.5 / 1 / 2 Hz (noise seed 1), where the design before steps 11–14 was off by
    14–64 %."""
    for f, goal in ((0.5, 1.0), (1.0, 1.0), (2.0, 3.0)):
        over = {**SINE, "reference.frequency_hz": f}
        s = summary(simulate(load_scenario(SCENARIOS / f"example{ex}_real_sensor.yaml", over)),
                    5.0)
        assert max(a["tracking_rms_pct"] for a in s["axes"]) <= goal, (f, s["axes"])


@pytest.mark.parametrize("stem", ["example1_real_sensor_sine", "example2_real_sensor_sine",
                                  "example1_real_sensor_press_release"])
def test_the_tracking_scenarios_meet_their_claims_and_the_old_design_does_not(stem: str
                                                                               ) -> None:
    sc = load_scenario(SCENARIOS / f"{stem}.yaml")
    s = summary(simulate(sc))
    checks = check_claims(s, sc.claims)
    assert {"tracking_rms_pct", "tracking_max_pct", "effort_pp_Nm"} <= set(checks)
    assert all(checks.values()), (checks, s["axes"])
    old = load_scenario(SCENARIOS / f"{stem}.yaml", OFF)
    so = summary(simulate(old))
    missed = check_claims(so, old.claims)
    assert not missed["tracking_rms_pct"] and not missed["tracking_max_pct"], missed


@pytest.mark.parametrize("stem, base", [("example1_real_sensor_sine", "example1_real_sensor"),
                                        ("example2_real_sensor_sine", "example2_real_sensor"),
                                        ("example1_real_sensor_press_release",
                                         "example1_real_sensor")])
def test_the_tracking_scenarios_are_their_design_with_another_reference(stem: str,
                                                                        base: str) -> None:
    a, b = load_scenario(SCENARIOS / f"{stem}.yaml"), load_scenario(SCENARIOS / f"{base}.yaml")
    differ = {k for k in set(a.values) | set(b.values) if a.values.get(k) != b.values.get(k)}
    assert differ and all(k.startswith("reference.") for k in differ), differ


def test_the_press_is_held_and_released_without_pulling() -> None:
    """Example 1 pressing 0 → 10 → 0 N (1 s ramps, 3 s hold): from 0.5 s into the hold the
    error stays within 0.15 % of the press (its first 0.5 s: docs/real_sensor.md, step 14);
    on the release the force stays positive while F_d is above the force's own ripple
    (0.01 N)."""
    sc = load_scenario(SCENARIOS / "example1_real_sensor_press_release.yaml")
    r = simulate(sc)
    t = r.col("t")
    hold, release = (t >= 1.5) & (t <= 4.0), (t > 4.0) & (t <= 5.0)
    for ax in "xy":
        F, Fd = r.col("F_" + ax), r.col("Fd_" + ax)
        assert np.max(np.abs(F - Fd)[hold]) < 0.015
        assert np.all(F[release & (Fd > 0.01)] > 0.0)
