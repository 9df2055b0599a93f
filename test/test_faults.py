"""The plant's fault injector (core/faults.py) and the bounded statistics (nodes/stats.py),
on known answers."""

from __future__ import annotations

import math
import random

import pytest

from sliding_force.core import schema
from sliding_force.core.environment import (
    Environment,
    LinearStiffness,
    NotPassiveError,
    SaturatingStiffness,
)
from sliding_force.core.faults import FaultInjector, FaultParams, scale_environment
from sliding_force.core.kernel.sensor import gauss
from sliding_force.nodes.stats import Histogram, percentiles

RATE = 1000.0


def _run(params: FaultParams, n: int, wrench=(1.0, 2.0)):
    """Outputs (k or None, wrench) and events for samples 0..n-1."""
    inj = FaultInjector(params, RATE)
    outs, events = [], []
    for k in range(n):
        out, ev = inj.apply(k, (float(k), 0.0, 0.0, 0.0, 0.0, 0.0), wrench)
        outs.append(out)
        events += [(k, e) for e in ev]
    return inj, outs, events


def test_defaults_are_off_and_pass_everything_through():
    inj, outs, events = _run(FaultParams(), 50)
    assert [o.k for o in outs] == list(range(50))
    assert all(o.wrench == (1.0, 2.0) and o.joint == (o.k, 0.0, 0.0, 0.0, 0.0, 0.0) for o in outs)
    assert events == [] and inj.counts["suppressed"] == 0
    assert inj.stiffness_factor(49) == 1.0


def test_schema_defaults_match_the_dataclass():
    values = schema.defaults()
    assert FaultParams.from_values(values) == FaultParams()
    assert all(s.nodes == (schema.PLANT,) for s in schema.SPECS if s.section == "fault")


def test_dropout_suppresses_exactly_the_window():
    inj, outs, events = _run(FaultParams(dropout_start=0.010, dropout_duration=0.005), 30)
    silent = [k for k, o in enumerate(outs) if o is None]
    assert silent == [10, 11, 12, 13, 14]
    assert [k for k, _ in events] == [10, 15]
    assert "dropout started at t=0.0100 s" in events[0][1]
    assert "until t=0.0150 s" in events[0][1]
    assert "dropout ended at t=0.0150 s" in events[1][1]
    assert inj.counts["dropped"] == 5


def test_dropout_of_100_ms_at_1_khz_is_100_samples():
    _, outs, _ = _run(FaultParams(dropout_start=2.0, dropout_duration=0.1), 2200)
    assert sum(o is None for o in outs) == 100
    assert outs[1999] is not None and outs[2000] is None and outs[2099] is None
    assert outs[2100] is not None


def test_noise_burst_is_seeded_and_only_in_the_window():
    p = FaultParams(noise_start=0.002, noise_duration=0.003, noise_std=0.5, noise_seed=7)
    _, outs, _ = _run(p, 8, wrench=(0.0, 0.0))
    # the burst's draws are the counter-based generator's streams 2 and 3 (kernel/sensor.py)
    want = [(0.5 * gauss(7, k, 2), 0.5 * gauss(7, k, 3)) for k in (2, 3, 4)]
    assert [o.wrench for o in outs[2:5]] == want
    assert all(o.wrench == (0.0, 0.0) for o in outs[:2] + outs[5:])


def test_delay_is_a_fifo_of_d_samples_and_discards_on_end():
    p = FaultParams(delay_start=0.005, delay_duration=0.010, delay_periods=3)
    inj, outs, events = _run(p, 20)
    ks = [None if o is None else o.k for o in outs]
    # 0..4 on time; 5..7 fill the FIFO; 8..14 publish k-3; at 15 the delay ends: the queued
    # samples 12..14 are discarded and 15 is published on time
    assert ks[:5] == [0, 1, 2, 3, 4]
    assert ks[5:8] == [None, None, None]
    assert ks[8:15] == [5, 6, 7, 8, 9, 10, 11]
    assert ks[15:] == [15, 16, 17, 18, 19]
    assert inj.counts["discarded"] == 3 and inj.counts["delayed"] == 7
    assert [k for k, _ in events] == [5, 15]


def test_delay_changed_live_trims_or_fills_the_fifo():
    inj = FaultInjector(FaultParams(delay_start=0.0, delay_duration=1.0, delay_periods=4),
                        RATE)
    ks = [inj.apply(k, None, (0.0, 0.0))[0] for k in range(10)]
    assert [o.k for o in ks[4:]] == [0, 1, 2, 3, 4, 5]
    inj.set_params(FaultParams(delay_start=0.0, delay_duration=1.0, delay_periods=1))
    out, _ = inj.apply(10, None, (0.0, 0.0))
    assert out.k == 9  # 6, 7, 8 discarded
    assert inj.counts["discarded"] == 3


def test_single_and_spaced_nan_samples():
    _, outs, events = _run(FaultParams(nan_time=0.003), 6)
    assert [math.isnan(o.wrench[0]) and math.isnan(o.wrench[1]) for o in outs] == [
        False, False, False, True, False, False]
    assert outs[3].joint == (3.0, 0.0, 0.0, 0.0, 0.0, 0.0)  # the joint state is untouched
    assert [k for k, _ in events] == [3, 4]
    inj, outs, _ = _run(FaultParams(nan_time=0.001, nan_count=3, nan_spacing=2), 10)
    assert [k for k, o in enumerate(outs) if math.isnan(o.wrench[0])] == [1, 3, 5]
    assert inj.counts["nan"] == 3


def test_nan_survives_the_delay_and_is_suppressed_by_dropout():
    p = FaultParams(nan_time=0.002, delay_start=0.0, delay_duration=1.0, delay_periods=2)
    _, outs, _ = _run(p, 6)
    assert outs[4].k == 2 and math.isnan(outs[4].wrench[0])
    p = FaultParams(nan_time=0.002, dropout_start=0.002, dropout_duration=0.001)
    _, outs, _ = _run(p, 4)
    assert outs[2] is None


def test_stiffness_step_factor_and_log():
    inj, _, events = _run(FaultParams(stiffness_step_time=0.004, stiffness_step_factor=10.0), 8)
    assert [inj.stiffness_factor(k) for k in (0, 3, 4, 7)] == [1.0, 1.0, 10.0, 10.0]
    assert events == [(4, "fault stiffness started at t=0.0040 s: environment stiffness ×10")]


def test_scale_environment_linear_and_saturating():
    eye, zero = (1.0, 0.0, 0.0, 1.0), (0.0, 0.0, 0.0, 0.0)
    env = Environment(eye, zero, LinearStiffness((1000.0, 10.0, 10.0, 500.0)))
    assert scale_environment(env, 10.0).stiffness.matrix == (1.0e4, 100.0, 100.0, 5000.0)
    sat = Environment(eye, zero, SaturatingStiffness(5e5, 2e-3, 500.0, -10.0))
    s = scale_environment(sat, 10.0).stiffness
    assert (s.slope, s.knee, s.plateau, s.coupling) == (5e6, 2e-3, 5000.0, -100.0)
    with pytest.raises(ValueError):
        scale_environment(env, 0.0)
    assert issubclass(NotPassiveError, ValueError)


def test_invalid_params_are_refused():
    with pytest.raises(ValueError):
        FaultParams(nan_count=0)
    with pytest.raises(ValueError):
        FaultParams(dropout_duration=-1.0)
    spec = schema.BY_NAME["fault.stiffness_step_factor"]
    with pytest.raises(ValueError, match="out of range"):
        spec.validate(0.0)


# -- bounded statistics ---------------------------------------------------------------------
def test_histogram_percentiles_within_half_a_percent_of_exact():
    rng = random.Random(3)
    xs = [rng.lognormvariate(math.log(500e-6), 0.6) for _ in range(20000)]
    h = Histogram(xs)
    exact, approx = percentiles(xs, 1e6), percentiles(h, 1e6)
    assert approx["n"] == exact["n"] == 20000
    assert approx["max"] == exact["max"]
    for key in ("p50", "p99"):
        assert approx[key] == pytest.approx(exact[key], rel=0.005), key


def test_histogram_known_answers_and_edge_cases():
    h = Histogram(float(i) * 1e-6 for i in range(1, 10001))  # 1 µs .. 10 ms
    got = h.percentiles(1e6)
    assert got["p50"] == pytest.approx(5000.0, rel=0.005)
    assert got["p99"] == pytest.approx(9900.0, rel=0.005)
    assert got["max"] == pytest.approx(10000.0) and got["n"] == 10000
    assert percentiles(Histogram()) is None and percentiles([]) is None
    z = Histogram([0.0, 0.0, 0.0, 1e-3])
    assert z.percentiles() == {"p50": 0.0, "p99": 1e-3, "max": 1e-3, "n": 4}
    z.add(math.nan)
    assert len(z) == 4


def test_histogram_memory_is_constant():
    h = Histogram()
    size = len(h.bins)
    for i in range(100000):
        h.add((i % 977) * 1e-6)
    assert len(h.bins) == size and h.n == 100000
