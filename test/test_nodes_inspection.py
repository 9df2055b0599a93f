"""Inspecting a realtime run does not disturb it (issue 26): a second process that, every two
seconds from a new DDS participant (as each `ros2` command is), subscribes to joint_states
with the default QoS, lists the graph and lists, gets and sets both nodes' parameters. Before,
each parameter answer to a new participant held the loop's thread for up to 0.1 s (the rmw
waits for the client's reader; nodes/param_thread.py) and the controller went safe."""

from __future__ import annotations

import json
import subprocess
import sys

from ros_helpers import (
    DDS_TIMING,
    EXAMPLE1,
    ROOT,
    next_domain,
    ros_env,
    start_cli,
    wait_for_line,
)

pytestmark = DDS_TIMING

INSPECT = ROOT / "test" / "tools" / "inspect_graph.py"


def test_inspection_of_a_realtime_run_sends_no_safe_effort(tmp_path):
    # the PI baseline stays bounded through a loaded box's deadline misses: the point is the
    # controller's inputs, which the watchdog judges whatever the law
    scenario = tmp_path / "pi.yaml"
    scenario.write_text(EXAMPLE1.read_text().replace("controller:\n",
                                                     "controller:\n  type: pi\n", 1))
    d = next_domain()
    run = start_cli(d, "run", "--scenario", str(scenario), "--mode", "realtime",
                    "--duration", "12", "--json")
    try:
        wait_for_line(run.stderr, "loop closed", 60)
        inspect = subprocess.run([sys.executable, str(INSPECT), "9", "2"], env=ros_env(d),
                                 capture_output=True, text=True, timeout=90, cwd=ROOT)
        out, err = run.communicate(timeout=90)
    finally:
        if run.poll() is None:
            run.kill()
    assert inspect.returncode == 0, inspect.stderr
    seen = json.loads(inspect.stdout)
    # every round got both nodes' parameters and set one of each; a default-QoS (reliable)
    # subscriber received joint states in each of its one-second windows
    assert seen["rounds"] >= 3 and seen["gets"] == seen["sets"] == 2 * seen["rounds"], seen
    assert seen["messages_min"] > 0, seen
    got = json.loads(out)
    assert got["ros"]["controller"]["safe_events"] == 0, err
    assert "going safe" not in err, err
