"""core.failsafe and core.lockstep without DDS: a fake clock drives the controller's fail-safe
state machine and the plant's handshake (the node tests exercise both once more over DDS)."""

from __future__ import annotations

import math

import pytest

from sliding_force.core.failsafe import FailSafe, watchdog_timing
from sliding_force.core.lockstep import Handshake
from sliding_force.core.safety import SafetyParams

T = 1e-3


class FakeClock:
    def __init__(self) -> None:
        self.t = 100.0

    def __call__(self) -> float:
        return self.t


def _running(params: SafetyParams, clock: FakeClock) -> FailSafe:
    fs = FailSafe(params, T, realtime=True, clock=clock)
    fs.fresh("joint_states")
    fs.fresh("wrench")
    fs.sent((4.0, -2.0))
    return fs


def test_no_input_yet_is_not_stale():
    fs = FailSafe(SafetyParams(), T, realtime=True, clock=FakeClock())
    for _ in range(1000):
        assert fs.tick() == (None, False)
    assert not fs.safe


def test_goes_safe_after_timeout_ticks_then_holds_and_decays():
    clock = FakeClock()
    p = SafetyParams(timeout_periods=20, hold_time=0.01, decay_time=0.02)
    fs = _running(p, clock)
    for _ in range(19):
        clock.t += T
        fs.fresh("joint_states")  # one input stays fresh: the other goes stale
        assert fs.tick() == (None, False)
    clock.t += T
    tau, entered = fs.tick()
    assert entered and fs.safe and tau == (4.0, -2.0) and fs.safe_events == 1
    assert fs.why == "no fresh wrench for 20 watchdog ticks of 1 ms"
    clock.t += 0.009  # still in the 10 ms hold
    assert fs.tick() == ((4.0, -2.0), False)
    clock.t += 0.021  # one decay time constant after the hold
    tau, entered = fs.tick()
    assert not entered and tau == pytest.approx((4.0 / math.e, -2.0 / math.e))


def test_a_late_tick_is_a_stall_of_this_process_not_stale_inputs():
    """After the process itself was not running for 30 ms its inputs may wait unread: the
    stall is counted and the inputs' ages restart; inputs that stay silent afterwards still
    send it safe after the timeout."""
    clock = FakeClock()
    fs = _running(SafetyParams(timeout_periods=20), clock)
    for _ in range(19):
        clock.t += T
        assert fs.tick() == (None, False)
    clock.t += 30 * T  # one tick, 30 periods after the last
    assert fs.tick() == (None, False) and fs.stalls == 1 and not fs.safe
    for _ in range(19):
        clock.t += T
        assert fs.tick() == (None, False)
    clock.t += T
    tau, entered = fs.tick()
    assert entered and tau == (4.0, -2.0) and fs.stalls == 1


def test_zero_mode_sends_zero_at_once():
    clock = FakeClock()
    fs = _running(SafetyParams(timeout_periods=1, safe_mode="zero"), clock)
    assert fs.tick() == ((0.0, 0.0), True)


def test_return_is_blended_from_the_safe_effort_over_blend_time():
    clock = FakeClock()
    fs = _running(SafetyParams(timeout_periods=1, safe_mode="zero", blend_time=0.005), clock)
    tau, _ = fs.tick()
    fs.sent(tau)
    fs.fresh("joint_states")
    fs.fresh("wrench")
    assert fs.resume().startswith("no fresh joint_states and wrench") and not fs.safe
    law = (10.0, 10.0)
    out = [fs.blend(law) for _ in range(7)]
    assert [a for a, _ in out[:5]] == pytest.approx([2.0 * i for i in range(1, 6)])
    assert out[5:] == [law, law]


def test_lockstep_watchdog_waits_at_least_three_seconds():
    assert watchdog_timing(SafetyParams(timeout_periods=20), T, realtime=False) == (0.1, 30)
    assert watchdog_timing(SafetyParams(timeout_periods=50), T, realtime=False) == (0.1, 50)
    assert watchdog_timing(SafetyParams(timeout_periods=20), T, realtime=True) == (T, 20)


def test_live_safety_change_keeps_the_watchdog_age():
    clock = FakeClock()
    fs = _running(SafetyParams(timeout_periods=20), clock)
    for _ in range(10):
        fs.tick()
    fs.set_params(SafetyParams(timeout_periods=5))
    assert fs.tick()[1]


def test_handshake_counts_answers_and_stalls():
    clock = FakeClock()
    hs = Handshake(clock, stall_s=5.0)
    assert hs.ready and not hs.answered  # nothing published yet
    hs.published(True)
    assert not hs.ready and not hs.answered
    hs.reply(True)
    assert hs.answered and hs.ready and hs.efforts == 1
    hs.published(True)
    hs.reply(False)  # a rejected effort answers the sample (the held effort is kept)
    assert hs.answered and hs.efforts == 1 and hs.replies == 2
    hs.published(False)  # the sample reached no sensor topic: nothing to wait for
    assert hs.ready and not hs.answered
    hs.published(True)
    clock.t += 5.0
    assert not hs.stalled()  # not longer than stall_s yet
    clock.t += 0.01
    assert hs.stalled() and hs.stalls == 1


def test_handshake_takes_only_the_answer_that_names_the_sample():
    """An effort naming another sample (the controller's safe effort, naming the last one it
    saw, or a late duplicate) does not answer: it no longer shifts the matching by one."""
    hs = Handshake(FakeClock(), stall_s=5.0)
    hs.published(True, 41)
    hs.reply(True, 40)  # safe effort sent while sample 41 was on its way
    assert not hs.ready and hs.efforts == 1
    hs.reply(True, 41)
    assert hs.answered
    hs.published(True, 42)
    hs.reply(False, 42)  # rejected, but it names the sample: answered, held effort kept
    assert hs.answered and hs.efforts == 2
    hs.published(True, 43)
    hs.reply(True)  # another controller's effort names nothing: counted as before
    assert hs.answered


def test_no_stall_before_the_loop_closed():
    clock = FakeClock()
    hs = Handshake(clock, stall_s=5.0)
    hs.published(True)
    clock.t += 60.0
    assert not hs.stalled()  # no effort ever came: the plant keeps waiting for a controller
