"""Print the ROS graph's topics as one JSON object {name: most publishers seen}, watched until
SIGINT (or SECONDS): a test's view of which names a suite used while it ran.

    python test/tools/topics.py [SECONDS]
"""

from __future__ import annotations

import json
import signal
import sys
import time

import rclpy
from rclpy.signals import SignalHandlerOptions


def main() -> None:
    seconds = float(sys.argv[1]) if len(sys.argv) > 1 else 60.0
    stop: list[int] = []
    signal.signal(signal.SIGINT, lambda *_: stop.append(1))
    rclpy.init(signal_handler_options=SignalHandlerOptions.NO)
    node = rclpy.create_node("topics_probe")
    seen: dict[str, int] = {}
    end = time.monotonic() + seconds
    print("watching", file=sys.stderr, flush=True)
    while time.monotonic() < end and not stop:
        rclpy.spin_once(node, timeout_sec=0.2)
        for name, _ in node.get_topic_names_and_types():
            seen[name] = max(seen.get(name, 0), node.count_publishers(name))
    print(json.dumps(seen), flush=True)
    node.destroy_node()
    rclpy.try_shutdown()


if __name__ == "__main__":
    main()
