"""What the node adapters cost per sample, without DDS wake-ups: both nodes in this process,
real publishers, no spinning; the plant's samples are serialised and fed to the controller.

    chrt -f 50 taskset -c 1 python bench/node_overhead.py [--samples 3000] [--markers]

Prints p50/p99 (µs) of ``PlantNode._step`` (integration + sample publish) and of the
controller's two callbacks per sample (parse, bookkeeping, law, effort publish), and the same
minus the maths (``plant.advance``, ``ctrl.update``, p50 difference): the adapters' own cost.
With ``--markers`` a subscriber to the plant's ``~/markers`` exists, so every
round(1000 / viz.rate) samples a MarkerArray is built and published; the mean per sample and
the cost of those samples' ``viz.sample`` are printed (without it: the listener check only).
"""

from __future__ import annotations

import argparse
import os
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))


def timed(fn, out: list[float]):
    def wrapper(*args, **kwargs):
        t0 = time.perf_counter()
        r = fn(*args, **kwargs)
        out.append(time.perf_counter() - t0)
        return r
    return wrapper


def q(values: list[float], p: float) -> float:
    s = sorted(values)
    return s[int(p / 100 * (len(s) - 1))] * 1e6


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--samples", type=int, default=3000)
    ap.add_argument("--markers", action="store_true", help="subscribe to ~/markers")
    args = ap.parse_args()
    n = args.samples
    os.environ.setdefault("AMENT_PREFIX_PATH", sys.prefix)
    os.environ.setdefault("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
    import rclpy
    from geometry_msgs.msg import WrenchStamped
    from rclpy.serialization import deserialize_message, serialize_message
    from sensor_msgs.msg import JointState

    from sliding_force.core.scenario import load_scenario
    from sliding_force.nodes.export import params_yaml

    sc = load_scenario(ROOT / "config" / "scenarios" / "example1.yaml")
    f = Path(tempfile.mkdtemp()) / "p.yaml"
    f.write_text(params_yaml(sc, node_values={"mode": "realtime"}))
    rclpy.init(args=["x", "--ros-args", "--params-file", str(f), "--log-level", "warn"])
    from sliding_force.nodes.controller_node import ControllerNode
    from sliding_force.nodes.plant_node import PlantNode

    plant, ctrl = PlantNode(), ControllerNode()
    raw: list[tuple[type, bytes]] = []
    for pub, kind in ((plant.pub_js, JointState), (plant.pub_wrench, WrenchStamped)):
        pub.publish = (lambda m, _p=pub.publish, _k=kind:
                       (raw.append((_k, serialize_message(m))), _p(m)))
    if args.markers:
        from rclpy.qos import qos_profile_sensor_data  # what a viewer subscribes with
        from visualization_msgs.msg import MarkerArray

        ctrl.create_subscription(MarkerArray, "/plant_sim/markers", lambda m: None,
                                 qos_profile_sensor_data)
        t_end = time.monotonic() + 5.0
        while plant.viz.pub.get_subscription_count() < 1 and time.monotonic() < t_end:
            time.sleep(0.05)
        assert plant.viz.pub.get_subscription_count() >= 1, "the subscriber never matched"
    t_viz: list[float] = []
    plant.viz.sample = timed(plant.viz.sample, t_viz)
    plant.started = True
    t_adv: list[float] = []
    t_step: list[float] = []
    plant.plant.advance = timed(plant.plant.advance, t_adv)
    step = timed(plant._step, t_step)
    for _ in range(n):
        step()
    msgs = [deserialize_message(b, k) for k, b in raw]
    t_upd: list[float] = []
    t_cb: list[float] = []
    ctrl.ctrl.update = timed(ctrl.ctrl.update, t_upd)
    for i in range(n):
        t0 = time.perf_counter()
        ctrl._on_joint_states(msgs[2 * i])
        ctrl._on_wrench(msgs[2 * i + 1])
        t_cb.append(time.perf_counter() - t0)
    for name, v in (("plant per sample", t_step), ("  plant.advance", t_adv),
                    ("controller per sample", t_cb), ("  ctrl.update", t_upd)):
        print(f"{name:24s} p50 {q(v, 50):7.1f} us  p99 {q(v, 99):7.1f} us")
    every = max(1, round(sc.control_rate / plant.values["viz.rate"]))
    # _step publishes samples 1..n: call i is sample i + 1, a display sample if it divides
    drawn = [v for i, v in enumerate(t_viz) if (i + 1) % every == 0]
    other = [v for i, v in enumerate(t_viz) if (i + 1) % every]
    print(f"plant mean per sample {sum(t_step) / n * 1e6:.1f} us; markers "
          f"{'subscribed' if args.markers else 'not subscribed'}: viz.sample on the "
          f"{len(drawn)} display samples p50 {q(drawn, 50):.1f} us, p99 {q(drawn, 99):.1f} us, "
          f"on the others p50 {q(other, 50):.2f} us; per sample on average "
          f"{sum(t_viz) / n * 1e6:.2f} us")
    print(f"adapters without the maths (p50): plant {q(t_step, 50) - q(t_adv, 50):.1f} us, "
          f"controller {q(t_cb, 50) - q(t_upd, 50):.1f} us")
    plant.destroy_node()
    ctrl.destroy_node()
    rclpy.try_shutdown()
    return 0


if __name__ == "__main__":
    sys.exit(main())
