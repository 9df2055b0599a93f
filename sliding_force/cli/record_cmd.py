"""`sliding-force record [--topics …] [--duration S] BAG`: a recorder node, like
`ros2 bag record`; Ctrl-C (or SIGTERM) closes the bag properly."""

from __future__ import annotations

import argparse
import signal
import sys

from sliding_force.cli.flags import number_flag


def add_parser(sub: argparse._SubParsersAction) -> argparse.ArgumentParser:
    p = sub.add_parser("record", help="record topics into a rosbag2 bag (MCAP)")
    p.add_argument("bag", help="bag folder to create (e.g. bags/run1)")
    p.add_argument("--topics", nargs="+", help="topics to record (default: every topic)")
    p.add_argument("--duration", type=number_flag(min=0.0, exclusive_min=True),
                   help="stop after this many seconds (> 0)")
    return p


def main(args: argparse.Namespace) -> int:
    from sliding_force.bag import BagError
    from sliding_force.bag.recorder import Recorder
    from sliding_force.nodes.runtime import run_node

    def on_term(signum: int, frame: object) -> None:
        raise KeyboardInterrupt

    signal.signal(signal.SIGTERM, on_term)
    try:
        return run_node(lambda: Recorder(args.bag, args.topics, args.duration), [sys.argv[0]])
    except BagError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
