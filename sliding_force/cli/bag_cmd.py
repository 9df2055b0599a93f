"""`sliding-force bag info|repair BAG`: what `ros2 bag info` shows, and recovery of a bag
whose writer was killed.

`info` ends with loud warnings (also on stderr) for a truncated or repaired bag and for a
suite bag lacking a topic the metrics need. `repair` of an intact bag says so and writes
nothing.
"""

from __future__ import annotations

import argparse
import sys

from sliding_force.bag import bag_info, format_info, repair_bag
from sliding_force.bag.suite import metric_gaps


def add_parser(sub: argparse._SubParsersAction) -> argparse.ArgumentParser:
    p = sub.add_parser("bag", help="inspect or repair a rosbag2 bag")
    verbs = p.add_subparsers(dest="verb", metavar="VERB", required=True)
    info = verbs.add_parser("info", help="topics, types, counts, duration, storage")
    info.add_argument("bag", help="bag folder or .mcap file")
    rep = verbs.add_parser("repair", help="rebuild the summary and metadata.yaml of a bag "
                           "whose writer was killed")
    rep.add_argument("bag", help="bag folder or .mcap file")
    return p


def _info(path: str) -> int:
    info = bag_info(path)  # BagError: one line, exit 2 (cli/main.py)
    text = format_info(info)  # ends with a Warning line per truncated file
    gaps = metric_gaps({t["name"]: t["message_count"] for t in info["topics"]})
    warnings = [f"WARNING: {path}: {g}" for g in gaps]
    if info["truncated"]:
        warnings.append(f"WARNING: {path}: TRUNCATED (writer killed?): only its complete "
                        "chunks are readable; `sliding-force bag repair` rebuilds it")
    if info["repaired"]:
        warnings.append(f"WARNING: {path}: REPAIRED after its writer died: the data may end "
                        "before the recording did")
    print(text, end="")
    for w in warnings:
        print(w, file=sys.stderr)
    return 0


def main(args: argparse.Namespace) -> int:
    if args.verb == "info":
        return _info(args.bag)
    result = repair_bag(args.bag)
    if result["intact"]:
        print(f"{result['path']}: intact, nothing to repair ({result['message_count']} "
              "messages); nothing written")
        return 0
    what = ", ".join(f"{e['path']}: {e['problem']}" for e in result["files"] if e["repaired"])
    print(f"repaired {result['path']}: {result['message_count']} messages"
          + (f" ({what})" if what else " (metadata.yaml rebuilt)"))
    for topic, n in sorted(result["topics"].items()):
        print(f"  {topic}: {n}")
    return 0
