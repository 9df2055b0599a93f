"""A subscriber process for the fault tests: prints, as one JSON object on stdout, the
sample index and force of every joint_states and ft_sensor/wrench message it received
(lockstep QoS: reliable, transient-local).

Usage: python test/stamp_listener.py LAST_K TIMEOUT_S
It prints "listening" once subscribed and "matched" once it knows the plant's three
writers (on stderr). It stops once the plant's ground truth reached sample LAST_K (then 1 s
more to drain), or after TIMEOUT_S s. Runs in its own process so no DDS threads live in
the pytest process.
"""

from __future__ import annotations

import json
import sys
import time

import rclpy
from geometry_msgs.msg import WrenchStamped
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy
from sensor_msgs.msg import JointState

from sliding_force.nodes.runtime import sample_index

QOS = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=5000,
                 reliability=ReliabilityPolicy.RELIABLE,
                 durability=DurabilityPolicy.TRANSIENT_LOCAL)


def main() -> None:
    last_k, timeout = int(sys.argv[1]), float(sys.argv[2])
    rclpy.init()
    node = rclpy.create_node("fault_test_listener")
    got: dict[str, list] = {"js": [], "wrench": [], "gt": []}

    def on_js(m: JointState) -> None:
        got["js"].append(sample_index(m.header.stamp, 1000.0))

    def on_w(m: WrenchStamped) -> None:
        got["wrench"].append([sample_index(m.header.stamp, 1000.0), m.wrench.force.x,
                              m.wrench.force.y])

    def on_gt(m: WrenchStamped) -> None:
        got["gt"].append(sample_index(m.header.stamp, 1000.0))

    node.create_subscription(JointState, "joint_states", on_js, QOS)
    node.create_subscription(WrenchStamped, "ft_sensor/wrench", on_w, QOS)
    node.create_subscription(WrenchStamped, "plant_sim/ground_truth/wrench", on_gt, QOS)
    print("listening", file=sys.stderr, flush=True)
    end = time.monotonic() + timeout
    done_at = None
    matched = False
    topics = ("joint_states", "ft_sensor/wrench", "plant_sim/ground_truth/wrench")
    while time.monotonic() < end:
        rclpy.spin_once(node, timeout_sec=0.05)
        if not matched and all(node.count_publishers(t) for t in topics):
            matched = True  # the plant's writers are known: a paused plant may start
            print("matched", file=sys.stderr, flush=True)
        if done_at is None and got["gt"] and got["gt"][-1] >= last_k:
            done_at = time.monotonic()
        if done_at is not None and time.monotonic() - done_at > 1.0:
            break
    # json has no NaN literal by the standard, but Python's json reads its own output
    print(json.dumps(got), flush=True)
    node.destroy_node()
    rclpy.try_shutdown()


if __name__ == "__main__":
    main()
