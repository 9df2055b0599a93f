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

from ros_helpers import DDS_TIMING, EXAMPLE1, ROOT, cli, next_domain, ros_env, start_cli
from sliding_force.bag.reader import read_messages
from sliding_force.bag.suite import EPOCH_TOPIC, read_run
from sliding_force.core.summary import COLUMNS

pytestmark = DDS_TIMING

INSPECT = ROOT / "test" / "tools" / "inspect_graph.py"


@pytest.fixture(scope="module")
def inspected(tmp_path_factory) -> dict:
    """Two processes in realtime, recorded, inspected meanwhile. Example 1 with the PI
    baseline, which stays bounded through a loaded box's deadline misses (the real-sensor
    design diverged in 3 of 4 such runs at load 5-6 on this box, as main's did): the point is
    time and the controller's inputs, which the watchdog judges whatever the law. The end of
    a run with a sensor delay is tested without DDS (test_run_stream.py)."""
    tmp = tmp_path_factory.mktemp("rt")
    d = next_domain()
    # the inspector starts first: a Python process's start-up is a CPU second that would
    # starve a realtime loop on 2 cores (what is tested is the parameter services' wait)
    inspect = subprocess.Popen([sys.executable, str(INSPECT), "12", "2"], env=ros_env(d),
                               stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                               cwd=ROOT)
    scenario = tmp / "pi.yaml"
    scenario.write_text(EXAMPLE1.read_text().replace("controller:\n",
                                                     "controller:\n  type: pi\n", 1))
    run = start_cli(d, "run", "--scenario", str(scenario), "--mode", "realtime",
                    "--duration", "10", "--record", str(tmp / "rt"), "--json")
    try:
        out, err = run.communicate(timeout=120)
        seen, why = inspect.communicate(timeout=60)
    finally:
        for p in (run, inspect):
            if p.poll() is None:
                p.kill()
    assert "loop closed" in err, err
    assert run.returncode in (0, 3), err
    assert inspect.returncode == 0, why
    return {"run": json.loads(out), "stderr": err, "seen": json.loads(seen),
            "bag": tmp / "rt", "tmp": tmp}


def test_inspection_of_a_realtime_run_sends_no_safe_effort(inspected: dict) -> None:
    seen, got = inspected["seen"], inspected["run"]
    # rounds while the nodes were up got both nodes' parameters and set one of each (rounds
    # before the run started find no node); a default-QoS (reliable) subscriber received
    # joint states in one-second windows
    assert seen["gets"] >= 6 and seen["sets"] == seen["gets"], (seen, inspected["stderr"])
    assert seen["messages"] > 0, seen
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
    # the last sample's own effort and F_d, not the idle zero effort that followed it (the
    # PI effort is never exactly 0); F_d for every sample, so plot draws every panel
    assert np.all(np.isfinite(run.data[:, [col["Fd_x"], col["Fd_y"]]]))
    assert np.isfinite(run.data[-1, col["tau_1"]]) and run.data[-1, col["tau_1"]] != 0.0
    assert not run.problems, run.problems
    p = cli(0, "plot", str(bag), "-o", str(inspected["tmp"] / "rt.png"), "--json")
    assert p.returncode in (0, 3), p.stderr
    assert json.loads(p.stdout)["incomplete"] is None
    assert "no final F_d" not in p.stderr
