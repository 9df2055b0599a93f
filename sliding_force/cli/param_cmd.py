"""`sliding-force param`: what `ros2 param list|get|set|dump|describe` do, same output.

Talks to the node's standard parameter services (rclpy's AsyncParameterClient). Values of
`set` are parsed as YAML like `ros2 param set`; for the node's convenience a number is
converted to the declared double / double array type (`1` → `1.0`, `[1, 2]` → `[1.0, 2.0]`,
`[[a, b], [c, d]]` → row-major 4). Also `param export SCENARIO` (a parameter file for both
nodes) and `param docs` (docs/parameters.md), the generators of the committed files.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

VERBS = ("list", "get", "set", "dump", "describe")


def add_parser(sub: argparse._SubParsersAction) -> argparse.ArgumentParser:
    p = sub.add_parser("param", help="list/get/set/dump node parameters (as `ros2 param`), "
                       "export parameter files, generate docs/parameters.md")
    verbs = p.add_subparsers(dest="verb", metavar="VERB", required=True)
    for verb in VERBS:
        v = verbs.add_parser(verb, help=f"as `ros2 param {verb}`")
        v.add_argument("node", help="node name, e.g. plant_sim or /sliding_force_controller")
        if verb in ("get", "describe"):
            v.add_argument("name")
        if verb == "set":
            v.add_argument("name")
            v.add_argument("value", help="YAML value, e.g. 2.0 or '[2.0, 2.0]'")
        v.add_argument("--timeout", type=float, default=5.0,
                       help="seconds to wait for the node (default %(default)s)")
    e = verbs.add_parser("export", help="node parameter file (both nodes) from a scenario")
    e.add_argument("scenario")
    e.add_argument("-o", "--output", help="file to write (default: stdout)")
    d = verbs.add_parser("docs", help="docs/parameters.md from the declarations")
    d.add_argument("-o", "--output", help="file to write (default: stdout)")
    return p


def _write(text: str, output: str | None) -> int:
    if output:
        Path(output).write_text(text)
    else:
        sys.stdout.write(text)
    return 0


def main(args: argparse.Namespace) -> int:
    # rclpy and the schema are imported only by the verb that needs them (`param --help`
    # stays light); a ScenarioError is one line, exit 2 (cli/main.py)
    if args.verb == "export":
        from sliding_force.nodes.export import export_scenario

        return _write(export_scenario(args.scenario), args.output)
    if args.verb == "docs":
        from sliding_force.nodes.export import parameters_markdown

        return _write(parameters_markdown(), args.output)
    from sliding_force.cli.param_client import call

    return call(args)
