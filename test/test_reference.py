"""Desired force profiles (kernel/reference.py) and live cross-overs (core/reference.py):
the analytic derivatives against finite differences, continuity where the pieces join,
known values, and a piecewise profile that never overshoots its waypoints."""

from __future__ import annotations

import numpy as np
import pytest

from sliding_force.core.params import ReferenceProfile
from sliding_force.core.reference import ReferenceSignal
from sliding_force.core.schema import BY_NAME

PROFILES = {
    "ramp": ReferenceProfile("ramp", (10.0, 5.0), (1.0, 0.0), start=0.5, ramp_time=1.0),
    "sine": ReferenceProfile("sine", (10.0, 10.0), amplitude=(2.0, -1.0), frequency_hz=1.5),
    "chirp": ReferenceProfile("chirp", (10.0, 10.0), amplitude=(2.0, 1.0), frequency_hz=0.5,
                              frequency_end_hz=4.0, sweep_time=3.0, start=0.2),
    "trapezoid": ReferenceProfile("trapezoid", (10.0, 8.0), (0.0, 1.0), start=0.3,
                                  ramp_time=1.0, hold_time=2.0, release_time=0.7),
    "piecewise": ReferenceProfile("piecewise", start=0.1, waypoints=(
        (0.0, 0.0, 2.0), (1.0, 10.0, 2.0), (2.5, 10.0, 6.0), (3.0, 4.0, 7.0), (4.0, 5.0, 0.0))),
}


def series(sig: ReferenceSignal, t: np.ndarray) -> np.ndarray:
    """(n, 3, 2): F, Ḟ, F̈ per axis."""
    return np.array([[r.F_d, r.dF_d, r.ddF_d] for r in map(sig, t)])


@pytest.mark.parametrize("name", PROFILES)
def test_derivatives_are_those_of_the_profile(name: str) -> None:
    sig = ReferenceSignal(PROFILES[name])
    t = np.linspace(0.0, 6.0, 60001)
    y = series(sig, t)
    h = t[1] - t[0]
    for what, lower in (("Ḟ_d", 0), ("F̈_d", 1)):
        num = np.gradient(y[:, lower, :], h, axis=0)  # central differences
        scale = 1.0 + np.max(np.abs(y[:, lower + 1, :]))
        err = np.abs(num[1:-1] - y[1:-1, lower + 1, :]) / scale
        assert np.max(err) < 1e-3, (name, what, float(np.max(err)))


@pytest.mark.parametrize("name", PROFILES)
def test_the_pieces_join_without_a_jump_in_f_or_its_two_derivatives(name: str) -> None:
    p = PROFILES[name]
    sig = ReferenceSignal(p)
    joins = {"ramp": [0.5, 1.5], "sine": [], "chirp": [3.2],
             "trapezoid": [0.3, 1.3, 3.3, 4.0],
             "piecewise": [0.1, 1.1, 2.6, 3.1, 4.1]}[name]
    for tj in joins:
        a, b = sig(tj - 1e-9), sig(tj + 1e-9)
        for x, y, tol in ((a.F_d, b.F_d, 1e-6), (a.dF_d, b.dF_d, 1e-4),
                          (a.ddF_d, b.ddF_d, 1e-2)):
            assert np.allclose(x, y, atol=tol), (name, tj, x, y)


def test_trapezoid_presses_holds_and_releases() -> None:
    sig = ReferenceSignal(PROFILES["trapezoid"])
    assert sig(0.2).F_d == (0.0, 1.0)
    assert sig(0.8).F_d == pytest.approx((5.0, 4.5))  # half-way up the smoothstep
    assert sig(2.0).F_d == (10.0, 8.0) and sig(2.0).dF_d == (0.0, 0.0)
    assert sig(3.3 + 0.35).F_d == pytest.approx((5.0, 4.5))
    assert sig(5.0).F_d == (0.0, 1.0)


def test_chirp_sweeps_its_frequency_and_then_holds_it() -> None:
    p = PROFILES["chirp"]
    sig = ReferenceSignal(p)
    start = sig(p.start)  # faded in from initial, at rest
    assert (start.F_d, start.dF_d, start.ddF_d) == ((0.0, 0.0), (0.0, 0.0), (0.0, 0.0))
    for tau in (1.0, 2.9, 3.5, 5.0):
        if tau < p.sweep_time:
            phase = 2 * np.pi * (p.frequency_hz * tau + 0.5 * (p.frequency_end_hz
                                                              - p.frequency_hz) / 3.0 * tau**2)
        else:
            phase = 2 * np.pi * (0.5 * (0.5 + 4.0) * 3.0 + 4.0 * (tau - 3.0))
        assert sig(p.start + tau).F_d == pytest.approx(
            (10.0 + 2.0 * np.sin(phase), 10.0 + np.sin(phase)), abs=1e-9)


def test_piecewise_passes_its_waypoints_holds_flat_parts_and_never_overshoots() -> None:
    p = PROFILES["piecewise"]
    sig = ReferenceSignal(p)
    for tw, fx, fy in p.waypoints:
        assert sig(p.start + tw).F_d == pytest.approx((fx, fy), abs=1e-12)
    # x is flat between the waypoints at 1.0 s and 2.5 s: exactly 10 there
    assert {sig(p.start + tau).F_d[0] for tau in np.linspace(1.0, 2.5, 31)} == {10.0}
    rng = np.random.default_rng(4)
    for _ in range(40):
        n = int(rng.integers(2, 16))
        times = np.cumsum(rng.uniform(0.05, 2.0, n))
        values = rng.uniform(-20.0, 20.0, (n, 2))
        prof = ReferenceProfile("piecewise", waypoints=tuple(
            (float(tw), float(v[0]), float(v[1])) for tw, v in zip(times, values, strict=True)))
        s = ReferenceSignal(prof)
        for i in range(n - 1):
            ts = np.linspace(times[i], times[i + 1], 50)
            F = np.array([s(x).F_d for x in ts])
            lo = np.minimum(values[i], values[i + 1]) - 1e-9
            hi = np.maximum(values[i], values[i + 1]) + 1e-9
            assert np.all(F >= lo) and np.all(F <= hi), (prof.waypoints, i)


def test_a_live_change_crosses_over_smoothly_and_a_step_switches_at_once() -> None:
    old = ReferenceSignal(ReferenceProfile("ramp", (10.0, 10.0)))
    new_p = ReferenceProfile("ramp", (15.0, 12.0), blend_time=0.5)
    sig = old.change(new_p, 3.0)
    assert sig(2.9).F_d == (10.0, 10.0) and sig(3.5).F_d == (15.0, 12.0)
    t = np.linspace(2.8, 3.8, 10001)
    y = series(sig, t)
    h = t[1] - t[0]
    assert np.max(np.abs(np.diff(y[:, 0, :], axis=0))) < 2e-3          # F continuous
    assert np.max(np.abs(y[:, 1, 0])) == pytest.approx(1.875 * 5.0 / 0.5, rel=1e-3)
    num = np.gradient(y[:, 0, :], h, axis=0)
    assert np.max(np.abs(num[1:-1] - y[1:-1, 1, :])) < 1e-3 * 20.0      # Ḟ is F's rate
    num2 = np.gradient(y[:, 1, :], h, axis=0)
    assert np.max(np.abs(num2[1:-1] - y[1:-1, 2, :])) < 1e-3 * 300.0    # F̈ is Ḟ's rate
    # a second change during the crossing starts from where the first one was
    again = sig.change(ReferenceProfile("ramp", (5.0, 5.0), blend_time=0.5), 3.2)
    assert again(3.2).F_d == pytest.approx(sig(3.2).F_d)
    assert again(3.2 + 1e-6).F_d == pytest.approx(sig(3.2).F_d, abs=1e-4)
    step = sig.change(ReferenceProfile("step", (1.0, 1.0)), 4.0)
    assert step(4.0).F_d == (1.0, 1.0)


def test_waypoints_are_validated_and_travel_as_a_flat_ros_array() -> None:
    from sliding_force.nodes.params import from_ros, to_ros

    spec = BY_NAME["reference.waypoints"]
    wp = spec.validate([[0, 0, 0], [1.5, 10, 8]])
    assert wp == ((0.0, 0.0, 0.0), (1.5, 10.0, 8.0))
    assert spec.validate(from_ros(spec, to_ros(spec, wp))) == wp
    for bad in ([[0, 1]], [[0, 1, "x"]], 3.0, [[0, 1, float("nan")]]):
        with pytest.raises(ValueError):
            spec.validate(bad)
    with pytest.raises(ValueError, match="increase"):
        ReferenceProfile("piecewise", waypoints=((1.0, 0.0, 0.0), (1.0, 2.0, 2.0)))
    with pytest.raises(ValueError, match="at least 2"):
        ReferenceProfile("piecewise", waypoints=((1.0, 0.0, 0.0),))
