"""`sliding-force`: the project's command line (what `ros2 run/param/bag` would do).

Each subcommand lives in its own module exposing ``add_parser(subparsers)`` and
``main(args) -> int``; a module that is missing is simply not offered.
"""

from __future__ import annotations

import argparse
import importlib
import os
import sys

COMMANDS = ("simulate", "demo", "run", "param", "record", "bag", "replay", "plot", "compare",
            "sweep")


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="sliding-force",
        description="Sliding-mode force control with adaptive estimation: simulate, run the "
        "ROS 2 nodes, tune, record and plot.",
    )
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    for name in COMMANDS:
        try:
            module = importlib.import_module(f"sliding_force.cli.{name}_cmd")
        except ModuleNotFoundError as exc:
            if exc.name == f"sliding_force.cli.{name}_cmd":
                continue
            raise
        p = module.add_parser(sub)
        p.set_defaults(_main=module.main)
    return parser


def main(argv: list[str] | None = None) -> int:
    # ROS wheels in a venv: ament_index finds share/ only through AMENT_PREFIX_PATH.
    if not os.environ.get("AMENT_PREFIX_PATH"):
        os.environ["AMENT_PREFIX_PATH"] = sys.prefix
    parser = build_parser()
    args = parser.parse_args(argv)
    if not getattr(args, "_main", None):
        parser.print_help()
        return 2
    try:
        return int(args._main(args) or 0)
    except KeyboardInterrupt:
        print("interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:  # output piped into head & co.
        sys.stderr.close()
        return 0


if __name__ == "__main__":
    sys.exit(main())
