"""Parameters: declared from the schema, live sets through `sliding-force param` (valid,
invalid, non-passive, read-only), and a gain change that keeps the controller's state."""

from __future__ import annotations

import signal
import time

import pytest
import rclpy
from geometry_msgs.msg import WrenchStamped
from rclpy.parameter import Parameter
from sensor_msgs.msg import JointState

from ros_helpers import (
    EXAMPLE1,
    alive,
    children,
    cli,
    kill_all,
    next_domain,
    start_cli,
    use_domain,
    wait_for_line,
)
from sliding_force.core.law import Sample
from sliding_force.core.scenario import build_controller, load_scenario
from sliding_force.core.simulation import build_loop, simulate
from sliding_force.nodes import runtime


def test_live_sets_through_the_param_command():
    d = next_domain()
    run = start_cli(d, "run", "--scenario", str(EXAMPLE1), "--duration", "60",
                    "--mode", "realtime")
    kids: list[int] = []
    try:
        wait_for_line(run.stderr, "loop closed", 30)
        kids = children(run.pid)
        assert len(kids) == 2
        c = "sliding_force_controller"
        r = cli(d, "param", "set", c, "controller.Lambda", "[2.0, 2.0]")
        assert (r.returncode, r.stdout.strip()) == (0, "Set parameter successful"), r.stderr
        r = cli(d, "param", "set", c, "controller.Lambda", "[-1.0, 2.0]")
        assert r.returncode == 1
        assert r.stderr.startswith("Setting parameter failed: controller.Lambda: -1 is out of "
                                   "range"), r.stderr
        r = cli(d, "param", "get", c, "controller.Lambda")
        assert r.stdout.strip() == "Double values are: array('d', [2.0, 2.0])"
        r = cli(d, "param", "set", "plant_sim", "environment.stiffness", "[[-5, 0], [0, 100]]")
        assert r.returncode == 1 and "Setting parameter failed: " in r.stderr
        assert "environment" in r.stderr, r.stderr
        r = cli(d, "param", "get", "plant_sim", "environment.stiffness")
        assert "[1000.0, 0.0, 0.0, 1000.0]" in r.stdout
        r = cli(d, "param", "set", "plant_sim", "arm.lengths", "[2.0, 2.0]")
        assert r.stderr.strip() == ("Setting parameter failed: Trying to set a read-only "
                                    "parameter: arm.lengths.")
        r = cli(d, "param", "dump", "plant_sim")
        assert r.stdout.startswith("/plant_sim:\n  ros__parameters:\n") and "stiffness" in r.stdout
        r = cli(d, "param", "list", c)
        assert "  controller.Lambda" in r.stdout.splitlines()
        assert run.poll() is None, "run ended while being tuned"
        run.send_signal(signal.SIGINT)  # Ctrl-C
        _, err = run.communicate(timeout=20)
        assert run.returncode == 130
        assert "Traceback" not in err
        time.sleep(0.5)
        assert not [p for p in kids if alive(p)], "orphan node processes"
    finally:
        if run.poll() is None:
            run.kill()
        kill_all(kids)


def _js(k: int, q, dq) -> JointState:
    m = JointState()
    m.header.stamp = runtime.stamp_of(k, 1000.0)
    m.name = ["joint1", "joint2"]
    m.position, m.velocity = list(q), list(dq)
    return m


def _w(k: int, F) -> WrenchStamped:
    m = WrenchStamped()
    m.header.stamp = runtime.stamp_of(k, 1000.0)
    m.wrench.force.x, m.wrench.force.y = F
    return m


@pytest.fixture
def controller_node(monkeypatch, tmp_path):
    use_domain(monkeypatch, next_domain())
    from sliding_force.nodes.export import params_yaml

    f = tmp_path / "p.yaml"
    f.write_text(params_yaml(load_scenario(EXAMPLE1)))
    rclpy.init(args=["x", "--ros-args", "--params-file", str(f)])
    from sliding_force.nodes.controller_node import ControllerNode

    node = ControllerNode()
    yield node
    node.destroy_node()
    rclpy.try_shutdown()


def test_gain_change_keeps_state_and_applies_next_sample(controller_node):
    """Feed the node the headless run's samples; change Λ at sample 500 through the
    parameter API. Its efforts must equal a core controller given set_params at the same
    sample (estimator and derivative filters kept), i.e. no jump beyond the new gain's."""
    node = controller_node
    sc = load_scenario(EXAMPLE1)
    rows = simulate(sc, duration=0.6).data
    sent: list[tuple[float, float]] = []
    node.pub_effort.publish = lambda msg: sent.append(tuple(msg.data))
    _, ref_ctrl = build_loop(sc)
    want = []
    new_lam = (2.5, 2.5)
    for k, row in enumerate(rows):
        q, dq, F = (row[15], row[16]), (row[17], row[18]), (row[3], row[4])
        if k == 500:
            res = node.set_parameters([Parameter("controller.Lambda", value=list(new_lam))])
            assert res[0].successful, res[0].reason
            bad = node.set_parameters([Parameter("controller.delta", value=-1.0)])
            assert not bad[0].successful
            values = dict(sc.values, **{"controller.Lambda": new_lam})
            ref_ctrl.set_params(build_controller(values))
        node._on_joint_states(_js(k, q, dq))
        node._on_wrench(_w(k, F))
        want.append(ref_ctrl.update(k * sc.period, Sample(q, dq, F), sc.reference(k * sc.period)).tau)
    assert sent == want
    # before the change the node reproduced the headless efforts exactly
    assert [s for s in sent[:500]] == [tuple(r[13:15]) for r in rows[:500]]
