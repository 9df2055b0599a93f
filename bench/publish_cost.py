"""What one publish costs: a typed WrenchStamped against the same message as raw CDR bytes
(nodes/wire.py), with no reader and with a best-effort reader in another process (issue 11;
docs/benchmarks_earlier.md, "Raw CDR for the loop's messages").

    ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST ROS_DOMAIN_ID=94 .venv/bin/python \\
        bench/publish_cost.py [--count 5000] [--rounds 3]

One publish every 0.5 ms (busy-waited, so the publisher's thread stays on its core); the
time of the publish calls alone, per call, median of the rounds. Last lines:
``<typed|raw>_<none|remote>_us=<number>``.
"""

from __future__ import annotations

import argparse
import statistics
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

READER = """
import rclpy
from geometry_msgs.msg import WrenchStamped
from rclpy.qos import qos_profile_sensor_data
rclpy.init()
node = rclpy.create_node("publish_cost_reader")
node.create_subscription(WrenchStamped, "publish_cost", lambda m: None,
                         qos_profile_sensor_data, raw=True)
try:
    rclpy.spin(node)
except BaseException:
    pass
"""


def per_call_us(pub, msg, count: int) -> float:
    spent = 0.0
    for _ in range(count):
        t0 = time.perf_counter()
        pub.publish(msg)
        spent += time.perf_counter() - t0
        end = time.perf_counter() + 0.0005
        while time.perf_counter() < end:
            pass
    return 1e6 * spent / count


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--count", type=int, default=5000)
    ap.add_argument("--rounds", type=int, default=3)
    args = ap.parse_args()
    import rclpy
    from geometry_msgs.msg import WrenchStamped
    from rclpy.qos import qos_profile_sensor_data

    from sliding_force.nodes import runtime, wire

    rclpy.init()
    node = rclpy.create_node("publish_cost")
    pub = node.create_publisher(WrenchStamped, "publish_cost", qos_profile_sensor_data)
    typed = runtime.wrench_message()
    typed.wrench.force.x, typed.wrench.force.y = 1.0, 2.0
    raw = wire.CdrTemplate(runtime.wrench_message(), ["wrench.force.x", "wrench.force.y"]
                           ).fill((1.0, 2.0), 3, 4)
    out = {}
    reader = None
    try:
        for readers in ("none", "remote"):
            if readers == "remote":
                reader = subprocess.Popen([sys.executable, "-c", READER])
                deadline = time.monotonic() + 20
                while pub.get_subscription_count() < 1 and time.monotonic() < deadline:
                    time.sleep(0.1)
                time.sleep(1.0)  # discovery settles both ways
            for kind, msg in (("typed", typed), ("raw", raw)):
                out[f"{kind}_{readers}_us"] = statistics.median(
                    per_call_us(pub, msg, args.count) for _ in range(args.rounds))
    finally:
        if reader is not None:
            reader.kill()
        node.destroy_node()
        rclpy.try_shutdown()
    for k, v in out.items():
        print(f"{k}={v:.1f}")


if __name__ == "__main__":
    main()
