"""A headless run (``simulate``) as a rosbag2 bag with the nodes' topics, the markers and the
URDF, stamped with model time (the epoch is 0)."""

from __future__ import annotations

import time
from pathlib import Path

from sensor_msgs.msg import JointState
from std_msgs.msg import Float64MultiArray, String

from sliding_force.core.arm import Arm
from sliding_force.core.scene import drawn_surface, scene
from sliding_force.core.summary import COLUMNS, SimResult
from sliding_force.core.urdf import arm_urdf
from sliding_force.markers import marker_array
from sliding_force.messages import matrix2, stamp_ns, vector3, wrench

from .suite import (
    BY_NAME_NODE,
    DESCRIPTION_TOPIC,
    EPOCH_TOPIC,
    FRAME,
    MARKERS_TOPIC,
    SCENARIO_TOPIC,
    SUITE,
    WALL_CLOCK_KEY,
    C,
    P,
    scenario_message,
)
from .writer import BagWriter


def write_result_bag(result: SimResult, path: str | Path, chunk_size: int = 1 << 20) -> Path:
    """A headless run as a rosbag2 bag with the nodes' topics (the markers and the URDF
    too), stamped with model time (log time = model time, so `replay --clock` matches the
    stamps), and its outcome."""
    sc = result.scenario
    names = list(sc.values.get("arm.joint_names", ("joint1", "joint2")))
    outcome = {"diverged_at_s": result.diverged_at, "reason": result.divergence_reason or None}
    # no wall clock ran the model: when it was computed is metadata, not a time base
    made = {WALL_CLOCK_KEY: str(time.time_ns())}
    with BagWriter(path, chunk_size=chunk_size, custom_data=made) as bag:
        bag.add_topic(SCENARIO_TOPIC, "std_msgs/msg/String")
        bag.add_topic(EPOCH_TOPIC, "builtin_interfaces/msg/Time")
        for topic, (type_name, *_rest) in SUITE.items():
            bag.add_topic(topic, type_name)
        bag.add_topic(MARKERS_TOPIC, "visualization_msgs/msg/MarkerArray")
        bag.add_topic(DESCRIPTION_TOPIC, "std_msgs/msg/String")
        bag.write(SCENARIO_TOPIC, scenario_message(sc, outcome), 0)
        bag.write(EPOCH_TOPIC, stamp_ns(0), 0)  # stamps are model time
        bag.write(DESCRIPTION_TOPIC, String(data=arm_urdf(sc.arm, names)), 0)
        arm = Arm(sc.arm)
        surface = drawn_surface(sc.environment)
        every = max(1, round(sc.control_rate / BY_NAME_NODE["viz.rate"].default))
        col = {c: result.col(c) for c in COLUMNS}
        prev_tau = (0.0, 0.0)
        for k in range(len(result.data)):
            ns = round(float(col["t"][k]) * 1e9)
            st = stamp_ns(ns)

            row = {c: float(col[c][k]) for c in COLUMNS}
            v = row.__getitem__
            js = JointState()
            js.header.stamp = st
            js.name = names
            js.position = [v("q_1"), v("q_2")]
            js.velocity = [v("dq_1"), v("dq_2")]
            js.effort = list(prev_tau)
            bag.write("/joint_states", js, ns)
            bag.write("/ft_sensor/wrench", wrench(st, FRAME, (v("Fm_x"), v("Fm_y"))),
                      ns)
            bag.write(f"{P}/ground_truth/wrench",
                      wrench(st, FRAME, (v("F_x"), v("F_y"))), ns)
            bag.write(f"{P}/ground_truth/deformation",
                      vector3(st, "environment", (v("xe_x"), v("xe_y"))), ns)
            bag.write(f"{P}/ground_truth/deformation_rate",
                      vector3(st, "environment", (v("dxe_x"), v("dxe_y"))), ns)
            bag.write(f"{P}/ground_truth/stiffness",
                      matrix2(v(c) for c in ("K_11", "K_12", "K_21", "K_22")), ns)
            bag.write(f"{P}/ground_truth/contact",
                      vector3(st, "environment", (v("contact_x"), v("contact_y"))), ns)
            tau = [v("tau_1"), v("tau_2")]
            bag.write("/effort_controller/commands", Float64MultiArray(data=tau), ns)
            for topic, cols in ((f"{C}/state/desired_force", ("Fd_x", "Fd_y")),
                                (f"{C}/state/sliding_surface", ("s_x", "s_y")),
                                (f"{C}/state/estimator_error", ("e_x", "e_y")),
                                (f"{C}/state/task", ("task_phase", "task_losses"))):
                bag.write(topic, vector3(st, FRAME, (v(cols[0]), v(cols[1]))), ns)
            bag.write(f"{C}/state/stiffness_estimate",
                      matrix2(v(c) for c in ("Khat_11", "Khat_12", "Khat_21", "Khat_22")), ns)
            bag.write(f"{C}/state/uncertainty_bound",
                      matrix2(v(c) for c in ("Dk_11", "Dk_12", "Dk_21", "Dk_22")), ns)
            prev_tau = tuple(tau)
            if k % every == 0:  # the plant's markers at its default viz.* values
                drawn = scene(arm, (v("q_1"), v("q_2")), (v("xe_x"), v("xe_y")),
                              (v("Fm_x"), v("Fm_y")), (v("Fd_x"), v("Fd_y")),
                              surface=surface)
                bag.write(MARKERS_TOPIC, marker_array(
                    drawn, st, BY_NAME_NODE["viz.force_scale"].default), ns)
    return Path(path)
