"""Realtime options: deadline accounting over one or two periods, the scheduling parameters
(validation, what is applied, the warning when SCHED_FIFO is not permitted)."""

from __future__ import annotations

import ctypes
import resource
import subprocess
import sys

import pytest

from ros_helpers import EXAMPLE1, next_domain, ros_env, wait_for_line
from sliding_force.core.scenario import load_scenario
from sliding_force.nodes.export import params_yaml
from sliding_force.nodes.params import NODE_BY_NAME
from sliding_force.nodes.runtime import apply_scheduling, scheduling_of
from sliding_force.nodes.stats import Deadlines, WallPeriods


def test_one_period_deadline_counts_samples_without_an_answer_in_their_period():
    d = Deadlines(1)
    d.published(0, 0.0)
    assert d.answered(0.0004) == pytest.approx(0.0004)
    assert d.tick(0) == 0  # tick 1: sample 0 was answered
    d.published(1, 0.001)
    assert d.tick(1) == 1  # tick 2: no answer for sample 1
    d.published(2, 0.002)
    # the late answer of sample 1 arrives now: it is taken as sample 2's (as before)
    assert d.answered(0.0021) == pytest.approx(0.0001)
    assert d.tick(2) == 0 and d.misses == 1


def test_two_period_deadline_accepts_an_answer_within_the_next_period():
    d = Deadlines(2)
    for k in range(4):  # every answer arrives 1.5 periods after its sample
        d.published(k, k * 1e-3)
        if k:
            assert d.answered(k * 1e-3 + 0.5e-3) == pytest.approx(1.5e-3)
        assert d.tick(k) == 0
    assert d.misses == 0
    d.published(4, 4e-3)
    assert d.tick(4) == 1  # sample 3 had no answer before tick 5
    d.published(5, 5e-3)
    assert d.answered(5.2e-3) == pytest.approx(1.2e-3)  # sample 4's: no shift after the miss
    assert d.tick(5) == 0 and d.misses == 1
    with pytest.raises(ValueError):
        Deadlines(0)


def test_scheduling_parameters_are_validated():
    prio, cpus = NODE_BY_NAME["thread_priority"], NODE_BY_NAME["cpu_affinity"]
    assert prio.validate(50) == 50 and prio.default == 0
    for bad in (-1, 100, 1.5, True):
        with pytest.raises(ValueError):
            prio.validate(bad)
    assert cpus.validate([1, 0]) == (1, 0) and cpus.validate([]) == ()
    for bad in ([-1], [0, 0], [0.5], [True], "0,1"):
        with pytest.raises(ValueError):
            cpus.validate(bad)
    assert NODE_BY_NAME["deadline_periods"].validate(2) == 2
    assert NODE_BY_NAME["deadline_periods"].validate(0) == 0  # the declared timing
    with pytest.raises(ValueError):
        NODE_BY_NAME["deadline_periods"].validate(-1)


def test_apply_scheduling_sets_every_thread_or_warns_once():
    calls = []
    done, warn = apply_scheduling(50, (1,), tids=[10, 11],
                                  set_fifo=lambda t, p: calls.append(("fifo", t, p)),
                                  set_affinity=lambda t, c: calls.append(("cpu", t, c)),
                                  n_cpus=2)
    assert calls == [("fifo", 10, 50), ("fifo", 11, 50), ("cpu", 10, {1}), ("cpu", 11, {1})]
    assert len(done) == 2 and warn == []

    def refuse(tid: int, prio: int) -> None:
        raise PermissionError(1, "Operation not permitted")

    done, warn = apply_scheduling(50, (3,), tids=[10, 11], set_fifo=refuse, n_cpus=2)
    assert done == [] and len(warn) == 2
    assert warn[0].startswith("thread_priority 50: SCHED_FIFO not permitted (Operation not "
                              "permitted;")
    assert warn[1] == ("cpu_affinity [3]: not applied (this machine has CPUs 0-1); running "
                       "on any CPU")
    assert apply_scheduling(0, (), tids=[10], set_fifo=refuse) == ([], [])  # off: untouched

    def gone(tid: int, prio: int) -> None:
        raise ProcessLookupError(3, "No such process")

    assert apply_scheduling(5, (), tids=[10], set_fifo=gone)[1] == []  # a thread that ended


def test_composed_process_takes_the_highest_priority_and_all_cpus():
    class N:
        def __init__(self, **values):
            self.values = values

    assert scheduling_of([N(thread_priority=10, cpu_affinity=(1,)),
                          N(thread_priority=40, cpu_affinity=(0, 1))]) == (40, (0, 1))
    assert scheduling_of([N(thread_priority=0, cpu_affinity=())]) == (0, ())


def _unprivileged() -> None:
    """In the child: no real-time priority allowed (rtprio limit 0; as root, also drop
    CAP_SYS_NICE from the bounding set, so the exec'd node lacks it)."""
    resource.setrlimit(resource.RLIMIT_RTPRIO, (0, 0))
    libc = ctypes.CDLL(None, use_errno=True)
    libc.prctl(24, 23, 0, 0, 0)  # PR_CAPBSET_DROP, CAP_SYS_NICE


def test_a_priority_that_is_not_permitted_is_one_warning_and_the_node_runs_on(tmp_path):
    f = tmp_path / "p.yaml"
    f.write_text(params_yaml(load_scenario(EXAMPLE1), node_values={"thread_priority": 50}))
    proc = subprocess.Popen([sys.executable, "-m", "sliding_force.nodes.plant_node",
                             "--ros-args", "--params-file", str(f)],
                            env=ros_env(next_domain()), stdout=subprocess.PIPE,
                            stderr=subprocess.STDOUT, text=True, preexec_fn=_unprivileged)
    try:
        lines = wait_for_line(proc.stdout, "thread_priority", 30)
        assert "[WARN]" in lines[-1] and "[plant_sim]" in lines[-1], lines[-1]
        assert "thread_priority 50: SCHED_FIFO not permitted" in lines[-1]
        assert proc.poll() is None  # still waiting for its controller
    finally:
        proc.kill()
        proc.wait()


def test_each_answer_knows_its_sample_even_after_a_miss():
    """The plant applies, under a declared actuation delay d, the newest answer to a sample
    <= k - d: an answer is matched to the oldest pending sample, a late one to the sample it
    missed."""
    d = Deadlines(1)
    d.published(0, 0.0)
    assert d.tick(0) == 1            # sample 0 not answered by tick 1
    assert d.answered(1.5e-3) is None and d.answer_k == 0   # its late answer
    d.published(1, 1.0e-3)
    d.published(2, 2.0e-3)
    d.answered(2.1e-3)
    assert d.answer_k == 1
    d.answered(2.5e-3)
    assert d.answer_k == 2


def test_a_burst_of_late_answers_that_name_their_samples_keeps_their_labels():
    """After a 6-period catch-up (samples 5..10 missed at once, 11 published) the seven late
    answers arrive together. Named (this package's controller), those to 10 and 11 are on
    time and keep their samples, the late ones act from the next tick on (label: the newest
    missed sample), so under one period of actuation delay the period after the burst gets
    the answer to 10. Unnamed (another controller), they are matched in arrival order, and
    the answer to 5 takes sample 10's place (the documented limit)."""
    def burst(named: bool) -> tuple[list[int], list[float | None], int]:
        d = Deadlines(2)
        for k in range(5):
            d.published(k, k * 1e-3)
            d.answered(k * 1e-3 + 2e-4, k if named else None)
            d.tick(k)
        for k in range(5, 11):  # one late tick integrates periods 5..10
            d.published(k, 10e-3)
            d.tick(k)
        d.published(11, 10e-3)
        labels, lats = [], []
        for k in range(5, 12):
            lats.append(d.answered(10.5e-3, k if named else None))
            labels.append(d.answer_k)
        return labels, lats, d.misses

    labels, lats, misses = burst(named=True)
    assert labels == [9, 9, 9, 9, 9, 10, 11]
    assert lats[:5] == [None] * 5 and lats[5:] == [pytest.approx(0.5e-3)] * 2
    assert misses == 5  # 5..9; sample 10 still had until tick 12
    labels, lats, _ = burst(named=False)
    assert labels == [10, 11, 11, 11, 11, 11, 11]


def test_named_answers_are_matched_by_stamp_behind_a_sensor_delay():
    """With one period of sensor delay step k carries the sample stamped k - 1; the answer
    naming stamp k - 1 answers step k, and a safe effort naming an answered stamp acts from
    the next tick on without taking a pending sample's place."""
    d = Deadlines(2)
    d.published(1, 1e-3, 0)
    d.published(2, 2e-3, 1)
    assert d.answered(2.3e-3, 1) == pytest.approx(0.3e-3) and d.answer_k == 2
    assert d.tick(2) == 1 and d.answer_k == 2  # step 1 (stamp 0) never answered
    assert d.answered(3.1e-3, 0) is None and d.answer_k == 2  # late: never goes back
    d.published(3, 3e-3, 2)
    assert d.answered(3.5e-3, 1) is None  # a safe effort naming stamp 1
    assert d.answered(3.6e-3, 2) == pytest.approx(0.6e-3) and d.answer_k == 3


def test_a_late_tick_integrates_every_period_that_ended_and_a_pause_none():
    """The world does not wait: the periods a stalled process missed are integrated at its
    next tick; a tick that a catch-up already covered integrates none."""
    now = [0.0]
    w = WallPeriods(1e-3, lambda: now[0])
    w.start()
    ticks = []
    for t in (1.00e-3, 2.01e-3, 3.0e-3, 7.4e-3, 8.0e-3):  # the tick at 7.4 ms is late
        now[0] = t
        ticks.append(w.due())
    assert ticks == [1, 1, 1, 4, 1] and w.late_ticks == 1 and w.caught_up == 3
    now[0] = 8.9999e-3  # the ROS timer's grid a hair earlier than the plant's: nothing yet
    assert w.due() == 0
    w.pause()
    now[0] = 60.0  # a minute paused, then the next tick: one period, on time
    assert w.due() == 1
    now[0] = 60.001
    assert w.due() == 1 and w.caught_up == 3


def test_the_measuring_process_yields_the_cpu_to_the_loop():
    """`run` (realtime) lowers its own threads' priority, those started later included; a
    process it started before keeps its own."""
    code = ("import os, subprocess, sys, threading\n"
            "child = subprocess.Popen([sys.executable, '-c', 'import time; time.sleep(5)'])\n"
            "from sliding_force.cli.session import yield_to_the_loop\n"
            "base = os.getpriority(0, 0)\n"
            "yield_to_the_loop(base + 7)\n"
            "later = []\n"
            "t = threading.Thread(target=lambda: later.append(os.getpriority(0, 0)))\n"
            "t.start(); t.join()\n"
            "print(os.getpriority(0, 0) - base, later[0] - base,\n"
            "      os.getpriority(0, child.pid) - base)\n"
            "child.kill()\n")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True).stdout.split()
    assert out == ["7", "7", "0"]


def test_a_start_from_an_earlier_sample_keeps_the_timers_phase():
    """The world's periods run from when sample 0 was taken (its stamp is the epoch); the
    timer starts at the first answer, 7.6 periods later: the first tick integrates the 8
    whole periods since, and every on-time tick after it exactly one (a grid 0.6 periods off
    the ticks would integrate 0 and 2 in turn)."""
    from sliding_force.nodes.stats import WallPeriods

    now = [10.0]
    w = WallPeriods(0.001, lambda: now[0])
    w.start(now[0] - 0.0076)
    got = []
    for _ in range(6):
        now[0] += 0.001 + 0.0002  # each tick a little late, as ROS timers are
        got.append(w.due())
        now[0] -= 0.0002
    assert got == [9, 1, 1, 1, 1, 1] and w.late_ticks == 1
