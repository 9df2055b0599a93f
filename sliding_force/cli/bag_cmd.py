"""`sliding-force bag info|repair BAG`: what `ros2 bag info` shows, and recovery of a bag
whose writer was killed."""

from __future__ import annotations

import argparse
import sys

from sliding_force.bag import BagError, bag_info, format_info, repair_bag


def add_parser(sub: argparse._SubParsersAction) -> argparse.ArgumentParser:
    p = sub.add_parser("bag", help="inspect or repair a rosbag2 bag")
    verbs = p.add_subparsers(dest="verb", metavar="VERB", required=True)
    info = verbs.add_parser("info", help="topics, types, counts, duration, storage")
    info.add_argument("bag", help="bag folder or .mcap file")
    rep = verbs.add_parser("repair", help="rebuild the summary and metadata.yaml of a bag "
                           "whose writer was killed")
    rep.add_argument("bag", help="bag folder")
    return p


def main(args: argparse.Namespace) -> int:
    try:
        if args.verb == "info":
            print(format_info(bag_info(args.bag)))
            return 0
        result = repair_bag(args.bag)
    except BagError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    print(f"repaired {result['path']}: {result['message_count']} messages")
    for topic, n in sorted(result["topics"].items()):
        print(f"  {topic}: {n}")
    return 0
