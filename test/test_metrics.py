"""Known answers of the run metrics (core/metrics.py, core/summary.py): set-point metrics
against the value F_d ends held at, from the start of its last motion; tracking errors and
the lag of a sine; the effort's rate; pieces folded equal to the whole."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest

from helpers import SCENARIOS
from sliding_force.analysis.report import check_claims, claims_met
from sliding_force.core.kernel.layout import COLUMNS, R_F, R_FD, R_T, R_TAU
from sliding_force.core.metrics import SetpointStream, TrackingStream, fundamental_lag
from sliding_force.core.params import ReferenceProfile
from sliding_force.core.scenario import load_scenario
from sliding_force.core.summary import SimResult, SummaryStream, summary

T = np.arange(0, 3.0005, 0.001)


def rows_of(t: np.ndarray, F: np.ndarray, Fd: np.ndarray, tau: np.ndarray | None = None
            ) -> np.ndarray:
    r = np.zeros((len(t), len(COLUMNS)))
    r[:, R_T] = t
    r[:, R_F] = r[:, R_F + 1] = F
    r[:, R_FD] = r[:, R_FD + 1] = Fd
    if tau is not None:
        r[:, R_TAU] = r[:, R_TAU + 1] = tau
    return r


def setpoint(t, f, fd, start=0.0, piece=None):
    s = SetpointStream(start)
    piece = piece or len(t)
    for i in range(0, len(t), piece):
        s.add(t[i:i + piece], f[i:i + piece], fd[i:i + piece])
    return s.result()


def test_a_first_order_step_settles_in_tau_ln_50_from_its_start() -> None:
    """A first-order step to 10 N (τ = 0.1 s) asked at t = 0.5 s, 2 % band: settles at
    0.5 + τ·ln 50 (to the next sample), no overshoot; with a ripple, 2 % of overshoot;
    in any pieces the same; outside the band at the end: not settled."""
    fd = np.where(T < 0.5, 0.0, 10.0)
    f = np.where(T < 0.5, 0.0, 10.0 * (1 - np.exp(-(T - 0.5) / 0.1)))
    settle, over, target = setpoint(T, f, fd, start=0.5)
    assert settle == pytest.approx(0.1 * np.log(50), abs=1.5e-3)
    assert (over, target) == (0.0, 10.0)
    ripple = f + 0.2 * np.sin(2 * np.pi * 50 * T)
    whole = setpoint(T, ripple, fd, start=0.5)
    assert whole[1] == pytest.approx(2.0, rel=1e-3)
    for piece in (1, 7, 333, 499, 500, 501):
        assert setpoint(T, ripple, fd, start=0.5, piece=piece) == whole
    assert setpoint(T, np.where(T > 2.9, 11.0, f), fd, start=0.5)[0] is None


def test_settling_counts_from_the_last_change_of_what_was_asked() -> None:
    """Asked 10 N, then 15 N from 1.5 s (a live change, crossed over in 0.2 s): the
    set-point metrics are those of the new value, timed from the change; a reference still
    moving at the end has none."""
    s = np.clip((T - 1.5) / 0.2, 0.0, 1.0)
    fd = 10.0 + 5.0 * s * s * s * (10 - 15 * s + 6 * s * s)
    f = np.where(T < 1.5, 10.0, 15.0 - 5.0 * np.exp(-(T - 1.5) / 0.05))
    settle, over, target = setpoint(T, f, fd)
    assert target == 15.0
    assert settle == pytest.approx(0.05 * np.log(5.0 / 0.3), abs=1.5e-3)
    assert over == 0.0
    for piece in (1, 100, 1499, 1500, 1501, 1700):
        assert setpoint(T, f, fd, piece=piece) == (settle, over, target)
    moving = 10.0 + np.sin(T)
    assert setpoint(T, moving, moving)[:2] == (None, None)


def test_tracking_errors_and_the_lag_of_a_sine() -> None:
    """F = F_d delayed by d: e = 2 (sin(ω(t − d)) − sin ωt), RMS 4 sin(ωd/2)/√2, max
    4 sin(ωd/2), lag d; % of the 2 N amplitude."""
    w, d = 2 * np.pi * 2.0, 0.004
    fd = 10.0 + 2.0 * np.sin(w * T)
    f = 10.0 + 2.0 * np.sin(w * (T - d))
    amp = 4.0 * np.sin(w * d / 2)
    assert fundamental_lag(T[-1000:], f[-1000:], fd[-1000:], 2.0) == pytest.approx(d, rel=1e-6)
    sc = load_scenario(SCENARIOS / "example1.yaml")
    sc = replace(sc, reference=ReferenceProfile("sine", (10.0, 10.0), amplitude=(2.0, 2.0),
                                                frequency_hz=2.0), claims={})
    s = summary(SimResult(sc, rows_of(T, f, fd)))
    a = s["axes"][0]
    assert a["tracking_rms_N"] == pytest.approx(amp / np.sqrt(2), rel=1e-3)
    assert a["tracking_max_N"] == pytest.approx(amp, rel=1e-3)
    assert a["tracking_rms_pct"] == pytest.approx(100 * a["tracking_rms_N"] / 2.0)
    assert a["lag_s"] == pytest.approx(d, rel=1e-6)
    assert a["steady_state_error_pct"] is None  # the reference moves: no set-point
    # e = −amp cos(ω(t − d/2)): first within 2 % of 2 N where |cos| ≤ 0.04 / amp
    first = (math.acos(0.04 / amp) / w + d / 2)
    assert a["tracking_from_s"] == pytest.approx(first, abs=1e-3)
    # a stated tracking claim it misses fails the run; a set-point claim cannot be checked
    checks = check_claims(s, {"tracking_rms_pct": 1.0, "steady_state_error_pct": 0.03})
    assert checks == {"tracking_rms_pct": False, "steady_state_error_pct": None}
    assert not claims_met(s, checks)
    assert claims_met(s, check_claims(s, {"tracking_rms_pct": 20.0}))


def test_tracking_after_first_entry_into_the_band() -> None:
    e = np.where(T < 1.0, 1.0, 0.01 * np.sin(T))  # 1 N off, then within 0.2 N of 10 N
    tr = TrackingStream(10.0)
    tr.add(T, e)
    since, rms, peak = tr.result()
    assert since == pytest.approx(1.0, abs=1e-9)
    after = e[T >= 1.0]
    assert rms == pytest.approx(math.sqrt(np.mean(after ** 2)))
    assert peak == pytest.approx(np.max(np.abs(after)))


def test_effort_rate_and_missing_desired_force() -> None:
    """The effort's largest rate over the window (N·m/s); a last row without F_d (its
    message not yet published) changes nothing; no F_d at all: the profile's value."""
    sc = load_scenario(SCENARIOS / "example1.yaml")
    f = np.full_like(T, 10.0)
    tau = np.where(np.arange(len(T)) % 2 == 0, 0.0, 0.5)  # ±0.5 N·m every sample
    r = rows_of(T, f, np.full_like(T, 10.0), tau)
    s = summary(SimResult(sc, r))
    assert s["effort_rate_max_Nm_per_s"] == [pytest.approx(500.0), pytest.approx(500.0)]
    assert s["effort_pp_Nm"] == [0.5, 0.5]
    r[-1, R_FD:R_FD + 2] = np.nan
    assert summary(SimResult(sc, r))["axes"] == s["axes"]
    r[:, R_FD:R_FD + 2] = np.nan
    none = summary(SimResult(sc, r))["axes"][0]
    assert none["desired_N"] == 10.0 and none["steady_state_error_pct"] == 0.0
    assert none["tracking_rms_N"] is None


def test_the_window_of_the_claims() -> None:
    sc = load_scenario(SCENARIOS / "example1.yaml")
    sc = replace(sc, claims={"window_s": 2.0})
    stream = SummaryStream(sc).add(rows_of(T, np.full_like(T, 10.0), np.full_like(T, 10.0)))
    span = stream.tail[-1, R_T] - stream.tail[0, R_T]
    assert stream.window == 2.0 and 1.998 < span <= 2.0
