"""A scripted sensor for controller tests: publishes joint states and wrenches at 1 kHz of
wall time (a test tool, so it paces itself with sleep), with a gap and bad samples where
asked, and prints what came back (efforts, diagnostics) as one JSON object.

    python test/tools/sensor_feed.py --samples 600 --gap-at 300 --gap-ms 100 --nan-at 150

``--best-effort`` publishes with the sensor-data QoS profile, as real F/T drivers do.
"""

from __future__ import annotations

import argparse
import json
import math
import time

import rclpy
from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import WrenchStamped
from rclpy.qos import QoSProfile, ReliabilityPolicy, qos_profile_sensor_data
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64MultiArray

from sliding_force.core.arm import Arm, ArmParams
from sliding_force.core.mat2 import solve, sub
from sliding_force.messages import stamp_ns

K_E, K_S = 1.0e3, 1.0e4  # example 1's environment and sensor (N/m)


def static_pose(force: float) -> tuple[float, float]:
    """Joint angles where a static force ``force`` (N, both axes) is consistent with
    example 1: x_e = F/K_e, x_r = x_e + F/K_s (Newton on the forward kinematics)."""
    arm = Arm(ArmParams())
    target = tuple(x + force / K_E + force / K_S for x in arm.x0)
    q = arm.params.q0
    for _ in range(20):
        dq = solve(arm.jacobian(q), sub(target, arm.fk(q)))
        q = (q[0] + dq[0], q[1] + dq[1])
    return q


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--samples", type=int, default=600)
    ap.add_argument("--gap-at", type=int, default=-1)
    ap.add_argument("--gap-ms", type=float, default=100.0)
    ap.add_argument("--nan-at", type=int, default=-1)
    ap.add_argument("--huge-at", type=int, default=-1)
    ap.add_argument("--force", type=float, default=5.0)
    ap.add_argument("--best-effort", action="store_true", help="sensor-data QoS publishers")
    args = ap.parse_args()
    rclpy.init()
    node = rclpy.create_node("sensor_feed")
    qos = QoSProfile(depth=100, reliability=ReliabilityPolicy.RELIABLE)
    sensor_qos = qos_profile_sensor_data if args.best_effort else qos
    pub_js = node.create_publisher(JointState, "joint_states", sensor_qos)
    pub_w = node.create_publisher(WrenchStamped, "ft_sensor/wrench", sensor_qos)
    efforts: list[list[float]] = []
    diags: list[list] = []
    sub_eff = node.create_subscription(Float64MultiArray, "effort_controller/commands",
                             lambda m: efforts.append([time.monotonic(), *m.data]), qos)
    node.create_subscription(DiagnosticArray, "/diagnostics", lambda m: diags.append(
        [time.monotonic(), int.from_bytes(m.status[0].level, "little") if isinstance(
            m.status[0].level, bytes) else int(m.status[0].level), m.status[0].message,
         {kv.key: kv.value for kv in m.status[0].values}, m.status[0].name,
         m.status[0].hardware_id]), 10)
    deadline = time.monotonic() + 20.0
    while time.monotonic() < deadline and (pub_js.get_subscription_count() == 0
                                           or pub_w.get_subscription_count() == 0
                                           or sub_eff.get_publisher_count() == 0):
        rclpy.spin_once(node, timeout_sec=0.05)
    time.sleep(0.5)
    pose = static_pose(args.force)
    marks: dict[str, float] = {}
    t0 = time.monotonic()
    offset = 0.0
    for k in range(args.samples):
        if k == args.gap_at:
            marks["gap_start"] = time.monotonic()
            end = marks["gap_start"] + args.gap_ms * 1e-3
            while time.monotonic() < end:
                rclpy.spin_once(node, timeout_sec=0.0005)
            marks["gap_end"] = time.monotonic()
            offset += args.gap_ms * 1e-3
        due = t0 + offset + k * 1e-3
        while time.monotonic() < due:
            rclpy.spin_once(node, timeout_sec=max(0.0, due - time.monotonic()))
        st = stamp_ns(k * 1_000_000)
        js = JointState(name=["joint1", "joint2"], position=list(pose), velocity=[0.0, 0.0])
        js.header.stamp = st
        w = WrenchStamped()
        w.header.stamp = st
        f = args.force
        if k == args.nan_at:
            f = math.nan
            marks["nan_sent"] = time.monotonic()
        if k == args.huge_at:
            f = 1.0e9
        w.wrench.force.x = w.wrench.force.y = f
        pub_js.publish(js)
        pub_w.publish(w)
    marks["end"] = time.monotonic()
    end = time.monotonic() + 1.5
    while time.monotonic() < end:
        rclpy.spin_once(node, timeout_sec=0.01)
    print(json.dumps({"efforts": efforts, "diagnostics": diags, "marks": marks}))
    node.destroy_node()
    rclpy.try_shutdown()


if __name__ == "__main__":
    main()
