"""Where a display sample's time goes: the scene, writing it into the reused MarkerArray,
building a new one, and rclpy's publish of it (against a JointState's), no subscriber.

    ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST python bench/markers_cost.py [--n 300]
"""

from __future__ import annotations

import argparse
import os
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))


def per_call_us(fn, n: int) -> float:
    fn()  # first call: loading, compiling
    t0 = time.perf_counter()
    for _ in range(n):
        fn()
    return (time.perf_counter() - t0) / n * 1e6


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, default=300)
    n = ap.parse_args().n
    os.environ.setdefault("AMENT_PREFIX_PATH", sys.prefix)
    import rclpy
    from builtin_interfaces.msg import Time
    from rclpy.qos import qos_profile_sensor_data
    from sensor_msgs.msg import JointState
    from visualization_msgs.msg import MarkerArray

    from sliding_force.core.arm import Arm
    from sliding_force.core.scenario import load_scenario
    from sliding_force.core.scene import scene
    from sliding_force.markers import SceneMarkers, marker_array

    arm = Arm(load_scenario(ROOT / "config" / "scenarios" / "example1.yaml").arm)
    args = (arm, (0.01, 1.56), (0.004, 0.003), (10.0, 9.0), (10.0, 10.0))
    sc, stamp, reused = scene(*args), Time(), SceneMarkers()
    rclpy.init()
    node = rclpy.create_node("markers_cost")
    pub = node.create_publisher(MarkerArray, "markers", qos_profile_sensor_data)
    pub_js = node.create_publisher(JointState, "joint_states", qos_profile_sensor_data)
    msg = reused.update(sc, stamp, 0.02)
    js = JointState(name=["joint1", "joint2"], position=[0.0, 0.0], velocity=[0.0, 0.0],
                    effort=[0.0, 0.0])
    for name, fn in (("scene", lambda: scene(*args)),
                     ("SceneMarkers.update (reused)", lambda: reused.update(sc, stamp, 0.02)),
                     ("marker_array (new message)", lambda: marker_array(sc, stamp, 0.02)),
                     ("publish MarkerArray", lambda: pub.publish(msg)),
                     ("publish JointState", lambda: pub_js.publish(js))):
        print(f"{name:30s} {per_call_us(fn, n):8.1f} us")
    node.destroy_node()
    rclpy.try_shutdown()
    return 0


if __name__ == "__main__":
    sys.exit(main())
