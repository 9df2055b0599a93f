"""Checks that run rclpy inside the test process; collected only through
``test_nodes_params.test_in_process_checks`` (a fresh interpreter), so no DDS threads are
left in the main pytest process (a later fork there could hang)."""

from __future__ import annotations

import tempfile
from pathlib import Path

import numpy as np
import pytest
import rclpy
from geometry_msgs.msg import WrenchStamped
from rclpy.parameter import Parameter
from rclpy.serialization import serialize_message
from sensor_msgs.msg import JointState

from ros_helpers import EXAMPLE1, next_domain, use_domain
from sliding_force.bag import cdr
from sliding_force.core.law import Sample
from sliding_force.core.reference import ReferenceSignal
from sliding_force.core.scenario import build_controller, build_scenario, load_scenario
from sliding_force.core.simulation import build_loop, simulate
from sliding_force.nodes import runtime, wire
from sliding_force.nodes.export import params_yaml

# Lockstep runs the same float64 arithmetic as `simulate` on the same inputs (messages carry
# doubles, the controller's time is k·T from the stamp): the streams are expected to be
# bit-identical; the stated tolerance is 1e-12 (relative) on every column.
RTOL = 1e-12


def _run_full(scenario, monkeypatch, composed: bool = False) -> np.ndarray:
    """One lockstep run with every column monitored (joint states, wrench, ground truth,
    efforts and the controller's state: the whole message stream); two node processes, or
    both nodes composed in one."""
    from sliding_force.cli.session import Session

    use_domain(monkeypatch, next_domain())
    with tempfile.TemporaryDirectory() as tmp:
        pfile = Path(tmp) / "p.yaml"
        pfile.write_text(params_yaml(scenario, node_values={"mode": "lockstep",
                                                            "paused": True}))
        code, result = Session(scenario, pfile, "lockstep", full=True,
                               composed=composed).run()
    assert code == 0 and result is not None
    assert result.extra["ros"]["incomplete_samples"] == 0, result.extra["ros"]["received"]
    return result.data


def _one_second():
    sc = load_scenario(EXAMPLE1)
    return build_scenario(dict(sc.values, **{"simulation.duration": 1.0}), sc.name)


@pytest.fixture(scope="module")
def two_process_run() -> np.ndarray:
    """One 1 s two-process lockstep run of example 1 (shared by the two tests below)."""
    with pytest.MonkeyPatch.context() as mp:
        return _run_full(_one_second(), mp)


def test_lockstep_is_deterministic_and_equals_simulate(two_process_run, monkeypatch):
    sc = _one_second()
    a = two_process_run
    b = _run_full(sc, monkeypatch)
    ref = simulate(sc).data
    assert a.shape == ref.shape == (1001, ref.shape[1])
    assert np.array_equal(a, b), "two lockstep runs gave different message streams"
    np.testing.assert_allclose(a, ref, rtol=RTOL, atol=1e-12)


def test_composed_lockstep_equals_the_two_processes(two_process_run, monkeypatch):
    """Both nodes in one process on one executor: the same message stream, bit for bit
    (1 s, against the two-process run of the test above)."""
    b = _run_full(_one_second(), monkeypatch, composed=True)
    assert two_process_run.shape == b.shape == (1001, b.shape[1])
    assert np.array_equal(two_process_run, b), "composed and two-process lockstep runs differ"


def _js(k: int, q, dq) -> bytes:
    """Joint state k as its subscription hands it over (raw CDR, as serialized by rclpy)."""
    m = JointState()
    m.header.stamp = runtime.stamp_of(k, 1000.0)
    m.name = ["joint1", "joint2"]
    m.position, m.velocity = list(q), list(dq)
    return serialize_message(m)


def _w(k: int, F) -> bytes:
    m = WrenchStamped()
    m.header.stamp = runtime.stamp_of(k, 1000.0)
    m.wrench.force.x, m.wrench.force.y = F
    return serialize_message(m)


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
    answered: list[tuple[int, int] | None] = []
    node.pub_effort.publish = lambda raw: (sent.append(wire.effort(raw)[0]),
                                           answered.append(wire.effort(raw)[1]))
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
        t = k * sc.period
        want.append(ref_ctrl.update(t, Sample(q, dq, F), ReferenceSignal(sc.reference)(t)).tau)
    assert sent == want
    # each effort names the sample it answers (the plant's deadline matching)
    assert answered == [runtime.stamp_parts(k, sc.control_rate) for k in range(len(rows))]
    # before the change the node reproduced the headless efforts exactly
    assert [s for s in sent[:500]] == [tuple(r[13:15]) for r in rows[:500]]


def test_restart_only_parameters_are_refused_live_and_described(controller_node):
    """The schema's restart_only specs (initial estimator/filter state): the descriptor says
    so, a live set is refused with the reason and the value is unchanged."""
    from sliding_force.nodes.params import to_ros

    node = controller_node
    names = [s.name for s in node.specs if s.restart_only]
    assert set(names) == {"controller.K_e_hat", "controller.D_k",
                          "controller.force_rate_cutoff_hz",
                          "observer.disturbance_bandwidth"}
    for spec in (s for s in node.specs if s.restart_only):
        before = node.get_parameter(spec.name).value
        new = [2 * v + 1 for v in to_ros(spec, spec.default)] if spec.kind == "mat2" else 5.0
        res = node.set_parameters([Parameter(spec.name, value=new)])
        assert not res[0].successful and "restart the node" in res[0].reason, res[0].reason
        assert np.array_equal(np.asarray(node.get_parameter(spec.name).value),
                              np.asarray(before))
        desc = node.describe_parameters([spec.name])[0]
        assert "restart-only" in desc.description and not desc.read_only


def test_reference_override_lasts_its_timeout(controller_node):
    node = controller_node
    fd: list[tuple[float, float]] = []
    node.pub_fd.get_subscription_count = lambda: 1  # unread state topics are skipped
    node.pub_fd.publish = lambda raw: fd.append(cdr.stamped_xy(raw)[2:])  # raw CDR bytes
    node.pub_effort.publish = lambda m: None
    node.values["reference_timeout_periods"] = 3
    ref = WrenchStamped()
    ref.wrench.force.x, ref.wrench.force.y = 4.0, -2.0
    q, dq = (0.0, 1.5707963267948966), (0.0, 0.0)
    for k in range(6):
        if k == 1:
            node._on_reference(ref)
        node._on_joint_states(_js(k, q, dq))
        node._on_wrench(_w(k, (0.0, 0.0)))
    profile = ReferenceSignal(load_scenario(EXAMPLE1).reference)
    assert fd[1:4] == [(4.0, -2.0)] * 3
    assert fd[4] == tuple(profile(4 * 1e-3).F_d) and fd[0] == tuple(profile(0.0).F_d)


def test_plant_rejects_bad_effort_commands(monkeypatch, tmp_path):
    from std_msgs.msg import Float64MultiArray

    from sliding_force.nodes.export import params_yaml

    use_domain(monkeypatch, next_domain())
    f = tmp_path / "p.yaml"
    f.write_text(params_yaml(load_scenario(EXAMPLE1)))
    rclpy.init(args=["x", "--ros-args", "--params-file", str(f)])
    try:
        from sliding_force.nodes.plant_node import PlantNode

        node = PlantNode()
        node._on_effort(serialize_message(Float64MultiArray(data=[1.0, 2.0])))
        for bad in ([1.0], [1.0, 2.0, 3.0], [float("nan"), 0.0], [0.0, float("inf")]):
            node._on_effort(serialize_message(Float64MultiArray(data=bad)))
        assert node.tau == (1.0, 2.0) and node.rejected == 4 and node.handshake.efforts == 1
        node.destroy_node()
    finally:
        rclpy.try_shutdown()
