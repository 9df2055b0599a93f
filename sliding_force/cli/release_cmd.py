"""`sliding-force release [NODE]`: what `ros2 service call NODE/release std_srvs/srv/Trigger`
does: the controller's task lets go (the retract of kernel/task.py; docs/contact.md).

Prints the service's answer; exit 0 when the release was taken, 1 when the node refused it
(its task has no approach) or did not answer within ``--timeout``.
"""

from __future__ import annotations

import argparse
import sys
import time


def add_parser(sub: argparse._SubParsersAction) -> argparse.ArgumentParser:
    p = sub.add_parser("release", help="let the controller's task go (its ~/release "
                       "service, as `ros2 service call`)")
    p.add_argument("node", nargs="?", default="sliding_force_controller",
                   help="controller node, e.g. /arm1/sliding_force_controller (default "
                   "%(default)s)")
    p.add_argument("--timeout", type=float, default=5.0,
                   help="seconds to wait for the service (default %(default)s)")
    return p


def main(args: argparse.Namespace) -> int:
    import rclpy
    from std_srvs.srv import Trigger

    from sliding_force.cli.param_client import absolute, client_node, wait_ready

    with client_node("release") as node:
        target = absolute(args.node)
        client = node.create_client(Trigger, f"{target}/release")
        deadline = time.monotonic() + args.timeout
        if not wait_ready(node, client.service_is_ready, deadline):
            print(f"{target}/release: no such service (is the controller running?)",
                  file=sys.stderr)
            return 1
        future = client.call_async(Trigger.Request())
        rclpy.spin_until_future_complete(node, future, timeout_sec=max(
            0.1, deadline - time.monotonic()))
        if not future.done():
            print(f"{target}/release: no answer within {args.timeout:g} s", file=sys.stderr)
            return 1
        res = future.result()
        print(("released: " if res.success else "refused: ") + res.message)
        return 0 if res.success else 1
