"""What `ros2 param load NODE FILE` does (ros2param's load verb, upstream): rclpy's
AsyncParameterClient.load_parameter_file over the node's parameter services. Prints one JSON
object: {name: [successful, reason]} per parameter of the file.

Usage: python test/tools/param_load.py NODE FILE
"""

from __future__ import annotations

import json
import sys

import rclpy
from rclpy.parameter import parameter_dict_from_yaml_file
from rclpy.parameter_client import AsyncParameterClient


def main() -> int:
    node_name, path = sys.argv[1], sys.argv[2]
    rclpy.init()
    node = rclpy.create_node("_param_load")
    try:
        client = AsyncParameterClient(node, node_name)
        if not client.wait_for_services(timeout_sec=20.0):
            print("Node not found", file=sys.stderr)
            return 1
        future = client.load_parameter_file(path, use_wildcard=True)
        names = list(parameter_dict_from_yaml_file(path, True))
        rclpy.spin_until_future_complete(node, future, timeout_sec=20.0)
        results = future.result().results
        print(json.dumps({n: [r.successful, r.reason] for n, r in zip(names, results,
                                                                      strict=True)}))
        return 0
    finally:
        node.destroy_node()
        rclpy.try_shutdown()


if __name__ == "__main__":
    sys.exit(main())
