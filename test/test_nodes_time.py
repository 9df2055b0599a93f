"""A realtime run as a ROS user sees it (issue 26, issue 23), one run for all: its header
stamps are the node's ROS clock, not model time, and the plant's latched epoch gives the
model time back, so its recording plots every panel and the controller's end-of-run efforts
never enter the metrics; and inspecting it does not disturb it: a second process that, every
two seconds from a new DDS participant (as each `ros2` command is), subscribes to
joint_states with the default QoS, lists the graph and lists, gets and sets both nodes'
parameters. Before, each parameter answer to a new participant held the loop's thread for
up to 0.1 s (the rmw waits for the client's reader; nodes/param_thread.py) and the
controller went safe."""

from __future__ import annotations

import json
import signal
import subprocess
import sys

import numpy as np
import pytest

from ros_helpers import DDS_TIMING, ROOT, cli, next_domain, ros_env, start_cli
from sliding_force.bag.reader import read_messages
from sliding_force.bag.suite import EPOCH_TOPIC, read_run
from sliding_force.core.scenario import load_scenario
from sliding_force.core.summary import COLUMNS

pytestmark = DDS_TIMING

INSPECT = ROOT / "test" / "tools" / "inspect_graph.py"
REAL_SENSOR = ROOT / "config" / "scenarios" / "example1_real_sensor.yaml"
RUN_S = 6.0  # s of model time (realtime): 5 inspection rounds at most


def _realtime_run(tmp, inspect: bool) -> dict:
    """A realtime run, recorded (and with ``inspect``, two processes inspected meanwhile): the
    real-sensor design of example 1, which declares the period an effort may come late
    (example 1's ideal-sensor design, with PI or the sliding law, declares none and diverged
    in 1 of 3 inspected runs at load 1.5 on this box). The inspector runs until the run is
    over."""
    d = next_domain()
    procs = []
    if inspect:
        # the inspector starts first: a Python process's start-up is a CPU second that
        # would starve a realtime loop on 2 cores (what is tested is the services' wait)
        procs.append(subprocess.Popen([sys.executable, str(INSPECT), "60", "2"],
                                      env=ros_env(d), stdout=subprocess.PIPE,
                                      stderr=subprocess.PIPE, text=True, cwd=ROOT))
    # the watchdog at 60 ms: a parameter answer held the loop 100 ms (the defect tested),
    # while five processes on 2 cores starve a loop thread of ordinary priority for 20 ms
    # now and then (1 of 3 inspected runs at load 1.5 went safe on the default 20 ms)
    scenario = tmp / "rt.yaml"
    scenario.write_text(REAL_SENSOR.read_text() + "\nsafety:\n  timeout_periods: 60\n")
    # composed when only recorded: the recorder in run's process takes most of a core, and
    # two node processes beside it kept 81-90 % of their periods on time (2 of 3 such runs
    # diverged under pytest on 2026-12-21); composed 95-97 %. Inspected: two processes
    layout = [] if inspect else ["--composed"]
    run = start_cli(d, "run", "--scenario", str(scenario), "--mode", "realtime", *layout,
                    "--duration", str(RUN_S), "--record", str(tmp / "rt"), "--json")
    procs.insert(0, run)
    seen = "{}"
    try:
        out, err = run.communicate(timeout=120)
        if inspect:
            procs[1].send_signal(signal.SIGINT)  # the run is over: this round is the last
            seen, why = procs[1].communicate(timeout=60)
            assert procs[1].returncode == 0, why
    finally:
        for p in procs:
            if p.poll() is None:
                p.kill()
    assert "loop closed" in err, err
    assert run.returncode in (0, 3), err
    return {"run": json.loads(out), "stderr": err, "seen": json.loads(seen),
            "bag": tmp / "rt", "tmp": tmp}


@pytest.fixture(scope="module")
def recorded(tmp_path_factory) -> dict:
    return _realtime_run(tmp_path_factory.mktemp("rt"), inspect=False)


@pytest.fixture(scope="module")
def inspected(tmp_path_factory) -> dict:
    return _realtime_run(tmp_path_factory.mktemp("inspected"), inspect=True)


# slow: on this 2-core box 1 of 3 inspected, recorded runs still lost the wrench for
# 60-160 ms with the reliable sensor streams (0 of 3 with best effort): docs/nodes.md
@pytest.mark.slow
def test_inspection_of_a_realtime_run_sends_no_safe_effort(inspected: dict) -> None:
    seen, got = inspected["seen"], inspected["run"]
    # rounds while the nodes were up got both nodes' parameters and set one of each (rounds
    # before the run started find no node); a default-QoS (reliable) subscriber received
    # joint states in one-second windows
    assert seen["rounds_up"] >= 2, seen
    # (the round the run ends in may get and not set)
    assert seen["gets"] >= 4 and seen["sets"] >= seen["gets"] - 2, (seen, inspected["stderr"])
    assert seen["messages"] > 0, seen
    assert got["ros"]["controller"]["safe_events"] == 0, inspected["stderr"]
    assert "going safe" not in inspected["stderr"], inspected["stderr"]


def test_realtime_stamps_are_ros_time_and_its_bag_plots_every_panel(recorded: dict) -> None:
    bag, got = recorded["bag"], recorded["run"]
    # (what is tested is time and the recording: a run that a stall on this shared 2-core box
    # made diverge, as 1 of 6 recorded realtime runs on 2026-12-21 did, still has both; it
    # ends at its divergence)
    end = got["diverged_at_s"] if got["diverged"] else RUN_S
    (epoch,) = [m.message for m in read_messages(bag, topics=[EPOCH_TOPIC])]
    epoch_ns = epoch.sec * 1_000_000_000 + epoch.nanosec
    js = list(read_messages(bag, topics=["/joint_states"]))
    stamps = np.array([m.message.header.stamp.sec * 1_000_000_000
                       + m.message.header.stamp.nanosec for m in js])
    received = np.array([m.log_time_ns for m in js])
    # ROS time (the wall clock, as the receiver's): model time would be 56 years behind.
    # How close they are is measured, not asserted: bench/ros_loop.py's stamp age
    assert np.all(np.abs(received - stamps) < 10_000_000_000), (received - stamps).max()
    # epoch + k T: a realtime plant that catches up after a late tick publishes the newest
    # sample only, so k may skip, never move back or leave the grid
    steps = np.diff(stamps)
    assert stamps[0] == epoch_ns and np.all(steps > 0) and np.all(steps % 1_000_000 == 0)
    run = read_run(bag)
    col = {c: i for i, c in enumerate(COLUMNS)}
    t = run.data[:, col["t"]]
    assert t[0] == 0.0 and abs(t[-1] - end) < 2e-3  # model time from the epoch
    # the last sample's own effort, not the idle zero effort that followed it (the effort
    # holding the arm is never exactly 0); F_d for every sample the controller ran: all but
    # the last the sensor's delay kept from it and those a catching-up plant never
    # published (the sample a measurement was taken at: delay periods before its stamp)
    delay = int(load_scenario(REAL_SENSOR).values["sensor.delay_periods"])
    fd = run.data[:, [col["Fd_x"], col["Fd_y"]]]
    published = set(((stamps - epoch_ns) // 1_000_000).tolist())
    missing = [k for k in np.flatnonzero(np.isnan(fd).any(axis=1)).tolist()
               if k < len(fd) - delay and all(j in published for j in range(k - delay, k + 1))]
    assert not missing, missing[:20]
    assert np.all(np.isnan(fd[len(fd) - delay:]))
    assert np.isfinite(fd).all(axis=1).mean() > 0.9  # plot has an F_d to scale by
    assert np.isfinite(run.data[-1, col["tau_1"]]) and run.data[-1, col["tau_1"]] != 0.0
    ended_early = got["diverged"]  # its samples end at the divergence, as the bag says
    assert not [p for p in run.problems if not (ended_early and "samples end at" in p)], \
        run.problems
    p = cli(0, "plot", str(bag), "-o", str(recorded["tmp"] / "rt.png"), "--json")
    assert p.returncode in (0, 3), p.stderr
    assert json.loads(p.stdout)["incomplete"] is None
    assert "no final F_d" not in p.stderr
