"""Time over DDS (issue 26, issue 23): realtime header stamps are the node's ROS clock, not
model time; the plant's latched epoch gives the model time back, so a realtime recording
plots every panel, and the controller's end-of-run efforts never enter the metrics."""

from __future__ import annotations

import json

import numpy as np

from ros_helpers import DDS_TIMING, ROOT, cli, next_domain
from sliding_force.bag.reader import read_messages
from sliding_force.bag.suite import EPOCH_TOPIC, read_run
from sliding_force.core.simulation import COLUMNS

pytestmark = DDS_TIMING

REAL_SENSOR = ROOT / "config" / "scenarios" / "example1_real_sensor.yaml"  # one-period delays


def test_realtime_stamps_are_ros_time_and_its_bag_plots_every_panel(tmp_path):
    """The real sensor's one-period delay, with the PI baseline (it stays bounded through
    the deadline misses of a loaded box; the point is time, not the law)."""
    bag = tmp_path / "rt"
    scenario = tmp_path / "pi.yaml"
    scenario.write_text(REAL_SENSOR.read_text().replace("controller:\n",
                                                        "controller:\n  type: pi\n", 1))
    r = cli(next_domain(), "run", "--scenario", str(scenario), "--mode", "realtime",
            "--composed", "--duration", "1.5", "--record", str(bag), "--json", timeout=120)
    assert r.returncode in (0, 3), r.stderr
    got = json.loads(r.stdout)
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
    assert t[0] == 0.0 and abs(t[-1] - 1.5) < 1e-9  # model time from the epoch
    # the sensor's one-period delay keeps the last sample from the controller: it holds the
    # last effort and F_d (before, the idle zero effort took its place, and F_d was missing,
    # so plot drew the error panels empty)
    for c in ("Fd_x", "Fd_y", "tau_1", "tau_2"):
        assert np.isfinite(run.data[-1, col[c]]) and run.data[-1, col[c]] == run.data[-2, col[c]]
    assert not run.problems, run.problems
    p = cli(0, "plot", str(bag), "-o", str(tmp_path / "rt.png"), "--json")
    assert p.returncode in (0, 3), p.stderr
    assert json.loads(p.stdout)["incomplete"] is None
    assert "no final F_d" not in p.stderr
