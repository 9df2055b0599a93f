"""`sliding-force replay BAG [--rate R] [--topics …] [--clock] [--loop]`: republish a bag
with its recorded timing (like `ros2 bag play`), so the controller can be rerun against
recorded sensor data. ``--rate 0`` publishes as fast as possible; ``--clock`` publishes
/clock from the messages' log times (run the controller with use_sim_time)."""

from __future__ import annotations

import argparse
import signal
import sys
import time

from sliding_force.cli.flags import number_flag


def add_parser(sub: argparse._SubParsersAction) -> argparse.ArgumentParser:
    p = sub.add_parser("replay", help="republish a bag with its recorded timing")
    p.add_argument("bag", help="bag folder or .mcap file")
    p.add_argument("--rate", type=number_flag(min=0.0), default=1.0,
                   help="speed factor (0: as fast as possible; default 1)")
    p.add_argument("--topics", nargs="+", help="only these topics")
    p.add_argument("--clock", action="store_true", help="publish /clock from the log times")
    p.add_argument("--loop", action="store_true", help="start again at the end")
    p.add_argument("--wait", type=number_flag(min=0.0), default=2.0,
                   help="wait up to this long (s) for a subscriber on every topic before "
                   "starting (default 2)")
    return p


def main(args: argparse.Namespace) -> int:
    from sliding_force.bag import BagError, bag_info, message_class, read_messages

    try:
        info = bag_info(args.bag)
        messages = list(read_messages(args.bag, topics=args.topics, decode=False))
    except BagError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    types = {t["name"]: t["type"] for t in info["topics"]}
    if not messages:
        print(f"error: {args.bag}: nothing to replay", file=sys.stderr)
        return 2

    import rclpy
    from rclpy.executors import ExternalShutdownException
    from rosgraph_msgs.msg import Clock

    from sliding_force.bag.recorder import QOS

    def on_term(signum: int, frame: object) -> None:
        raise KeyboardInterrupt

    signal.signal(signal.SIGTERM, on_term)
    published = 0
    try:
        rclpy.init(args=[sys.argv[0]])
        node = rclpy.create_node("sliding_force_replay")
        pubs = {t: node.create_publisher(message_class(types[t]), t, QOS)
                for t in sorted({m.topic for m in messages})}
        clock = node.create_publisher(Clock, "/clock", 10) if args.clock else None
        deadline = time.monotonic() + args.wait
        while time.monotonic() < deadline and any(
                p.get_subscription_count() == 0 for p in pubs.values()):
            rclpy.spin_once(node, timeout_sec=0.05)
        while True:
            t_first = messages[0].log_time_ns
            wall0 = time.perf_counter()
            for m in messages:
                if args.rate > 0:
                    due = wall0 + (m.log_time_ns - t_first) * 1e-9 / args.rate
                    wait = due - time.perf_counter()
                    if wait > 0:
                        time.sleep(wait)  # a player paces itself by the wall clock
                if clock is not None:
                    clock.publish(Clock(clock=_stamp(m.log_time_ns)))
                pubs[m.topic].publish(m.data)
                published += 1
            if not args.loop:
                break
        for p in pubs.values():
            p.wait_for_all_acked(rclpy.duration.Duration(seconds=2.0))
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        rclpy.try_shutdown()
    print(f"replayed {published} messages from {args.bag}")
    return 0


def _stamp(ns: int):
    from builtin_interfaces.msg import Time

    return Time(sec=ns // 1_000_000_000, nanosec=ns % 1_000_000_000)
