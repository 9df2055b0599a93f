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
import subprocess
import sys

import numpy as np
import pytest

from ros_helpers import DDS_TIMING, ROOT, cli, next_domain, ros_env, start_cli, wait_for_line
from sliding_force.bag.reader import read_messages
from sliding_force.bag.suite import EPOCH_TOPIC, read_run
from sliding_force.core.summary import COLUMNS

pytestmark = DDS_TIMING

REAL_SENSOR = ROOT / "config" / "scenarios" / "example1_real_sensor.yaml"  # one-period delays
INSPECT = ROOT / "test" / "tools" / "inspect_graph.py"


@pytest.fixture(scope="module")
def inspected(tmp_path_factory) -> dict:
    """Two processes in realtime, recorded, inspected meanwhile: the real-sensor design, which
    declares the one-period actuation delay of a digital loop (PI, with gains for an
    undelayed sensor, diverges on it)."""
    tmp = tmp_path_factory.mktemp("rt")
    d = next_domain()
    run = start_cli(d, "run", "--scenario", str(REAL_SENSOR), "--mode", "realtime",
                    "--duration", "10", "--record", str(tmp / "rt"), "--json")
    try:
        wait_for_line(run.stderr, "loop closed", 60)
        inspect = subprocess.run([sys.executable, str(INSPECT), "7", "2"], env=ros_env(d),
                                 capture_output=True, text=True, timeout=90, cwd=ROOT)
        out, err = run.communicate(timeout=90)
    finally:
        if run.poll() is None:
            run.kill()
    assert run.returncode in (0, 3), err
    assert inspect.returncode == 0, inspect.stderr
    return {"run": json.loads(out), "stderr": err, "seen": json.loads(inspect.stdout),
            "bag": tmp / "rt", "tmp": tmp}


def test_inspection_of_a_realtime_run_sends_no_safe_effort(inspected: dict) -> None:
    seen, got = inspected["seen"], inspected["run"]
    # every round got both nodes' parameters and set one of each; a default-QoS (reliable)
    # subscriber received joint states in each of its one-second windows
    assert seen["rounds"] >= 3 and seen["gets"] == seen["sets"] == 2 * seen["rounds"], (
        seen, inspected["stderr"])
    assert seen["messages_min"] > 0, seen
    assert got["ros"]["controller"]["safe_events"] == 0, inspected["stderr"]
    assert "going safe" not in inspected["stderr"], inspected["stderr"]


def test_realtime_stamps_are_ros_time_and_its_bag_plots_every_panel(inspected: dict) -> None:
    bag, got = inspected["bag"], inspected["run"]
    assert not got["diverged"], got["divergence_reason"]
    (epoch,) = [m.message for m in read_messages(bag, topics=[EPOCH_TOPIC])]
    epoch_ns = epoch.sec * 1_000_000_000 + epoch.nanosec
    js = list(read_messages(bag, topics=["/joint_states"]))
    stamps = np.array([m.message.header.stamp.sec * 1_000_000_000
                       + m.message.header.stamp.nanosec for m in js])
    received = np.array([m.log_time_ns for m in js])
    # ROS time (the wall clock, as the receiver's): model time would be 56 years behind.
    # How close they are is measured, not asserted: bench/ros_loop.py's stamp age
    assert np.all(np.abs(received - stamps) < 10_000_000_000), (received - stamps).max()
    assert stamps[0] == epoch_ns and np.all(np.diff(stamps) == 1_000_000)  # epoch + k T
    run = read_run(bag)
    col = {c: i for i, c in enumerate(COLUMNS)}
    t = run.data[:, col["t"]]
    assert t[0] == 0.0 and abs(t[-1] - 10.0) < 1e-9  # model time from the epoch
    # the sensor's one-period delay keeps the last sample from the controller: it holds the
    # last effort and F_d (before, the idle zero effort took its place, and F_d was missing,
    # so plot drew the error panels empty)
    for c in ("Fd_x", "Fd_y", "tau_1", "tau_2"):
        assert np.isfinite(run.data[-1, col[c]]) and run.data[-1, col[c]] == run.data[-2, col[c]]
    assert not run.problems, run.problems
    p = cli(0, "plot", str(bag), "-o", str(inspected["tmp"] / "rt.png"), "--json")
    assert p.returncode in (0, 3), p.stderr
    assert json.loads(p.stdout)["incomplete"] is None
    assert "no final F_d" not in p.stderr
