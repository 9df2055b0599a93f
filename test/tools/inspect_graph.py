"""Inspect a running suite as `ros2 topic echo/hz`, `ros2 node list` and `ros2 param` do, each
round from a new DDS participant (a new process's node): subscribe to joint_states with the
default (reliable) QoS for a second, list the graph, list, get and set parameters of both
nodes. Prints one JSON object: rounds done, messages received, parameter calls answered.

Usage: python test/tools/inspect_graph.py SECONDS [EVERY_S]
"""

from __future__ import annotations

import json
import sys
import time

import rclpy
from rcl_interfaces.msg import Parameter as ParameterMsg
from rclpy.executors import SingleThreadedExecutor
from rclpy.parameter import get_parameter_value
from rclpy.parameter_client import AsyncParameterClient
from sensor_msgs.msg import JointState

NODES = ("/plant_sim", "/sliding_force_controller")
SETS = {"/plant_sim": ("viz.rate", "30.0"),
        "/sliding_force_controller": ("reference_timeout_periods", "100")}


def _call(executor, future, timeout: float = 5.0):
    executor.spin_until_future_complete(future, timeout_sec=timeout)
    return future.result() if future.done() else None


def one_round(stats: dict) -> None:
    ctx = rclpy.Context()
    rclpy.init(context=ctx)
    node = rclpy.create_node(f"_inspect_{time.monotonic_ns()}", context=ctx)
    executor = SingleThreadedExecutor(context=ctx)
    executor.add_node(node)
    try:
        got = []
        node.create_subscription(JointState, "joint_states", got.append, 10)  # default QoS
        end = time.monotonic() + 1.0
        while time.monotonic() < end:
            executor.spin_once(timeout_sec=0.05)
        stats["messages"] += len(got)
        stats["messages_min"] = min(stats.get("messages_min", len(got)), len(got))
        stats["topics"] = max(stats["topics"], len(node.get_topic_names_and_types()))
        node.get_node_names_and_namespaces()
        for target in NODES:
            client = AsyncParameterClient(node, target)
            if not client.wait_for_services(timeout_sec=1.0):  # not up (yet, or any more)
                continue
            names = _call(executor, client.list_parameters())
            if names is None:
                continue
            listed = sorted(names.result.names)
            if _call(executor, client.get_parameters(listed)) is not None:
                stats["gets"] += 1
            name, text = SETS[target]
            res = _call(executor, client.set_parameters(
                [ParameterMsg(name=name, value=get_parameter_value(string_value=text))]))
            stats["sets"] += bool(res and res.results[0].successful)
    finally:
        executor.shutdown(timeout_sec=0.5)
        node.destroy_node()
        rclpy.shutdown(context=ctx)
    stats["rounds"] += 1


def main() -> int:
    seconds = float(sys.argv[1])
    every = float(sys.argv[2]) if len(sys.argv) > 2 else 2.0
    stats = {"rounds": 0, "messages": 0, "topics": 0, "gets": 0, "sets": 0}
    end = time.monotonic() + seconds
    while time.monotonic() < end:
        t0 = time.monotonic()
        one_round(stats)
        time.sleep(max(0.0, every - (time.monotonic() - t0)))
    print(json.dumps(stats))
    return 0


if __name__ == "__main__":
    sys.exit(main())
