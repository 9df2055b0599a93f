"""`sliding-force run`: both nodes over DDS, as two processes or composed in one
(``--composed``), metrics as `simulate`.

Sequence: write one parameter file for both nodes (plant ``paused``), start the two
processes, wait until this process's monitor sees every topic, un-pause the plant through
its parameter service, wait for the loop to close, show progress, and when the plant
reaches the scenario's duration (or diverges) stop the controller. A node that dies stops
the rest and is named with its last output lines. Exit (cli/exits.py): 0 completed and the
claims met, 1 a node failed or the loop did not close, 2 bad input (an existing --record
bag is refused before anything starts), 3 diverged or a claim not met, 130 Ctrl-C.
"""

from __future__ import annotations

import argparse
import json
import tempfile
from pathlib import Path
from typing import Any

from yaml import YAMLError

from sliding_force.cli.exits import NOT_MET, UsageError, verdict
from sliding_force.cli.flags import node_flag, number_flag, scenario_flag
from sliding_force.core import schema
from sliding_force.core.scenario import (
    Scenario,
    ScenarioError,
    build_scenario,
    load_scenario,
    read_yaml,
    validate_values,
)
from sliding_force.core.schema import CONTROLLER, PLANT
from sliding_force.core.summary import summary
from sliding_force.nodes.export import params_yaml
from sliding_force.nodes.params import NODE_BY_NAME

DEFAULT_SCENARIO = Path(__file__).resolve().parents[2] / "config" / "scenarios" / "example1.yaml"


def add_parser(sub: argparse._SubParsersAction) -> argparse.ArgumentParser:
    p = sub.add_parser("run", help="run a scenario through the two ROS 2 nodes")
    src = p.add_mutually_exclusive_group()
    src.add_argument("--scenario", help="scenario YAML (default: config/scenarios/example1.yaml "
                     "if present, else the schema defaults)")
    src.add_argument("--params", nargs="+", metavar="FILE",
                     help="node parameter files (node: ros__parameters: form), merged in order")
    p.add_argument("--mode", choices=("realtime", "lockstep"), help="timing mode (default: "
                   "the parameter files' mode, else lockstep)")
    p.add_argument("--executor", choices=("events", "single"), help="rclpy executor of both "
                   "nodes (default events)")
    p.add_argument("--thread-priority", type=node_flag("thread_priority"), metavar="P",
                   help="SCHED_FIFO priority of both nodes' threads (the thread_priority "
                   "parameter; 0: off, the default)")
    p.add_argument("--duration", type=scenario_flag("simulation.duration"),
                   help="model time to run (s, > 0)")
    p.add_argument("--composed", action="store_true", help="both nodes in one process on one "
                   "executor (sliding_force_composed) instead of two processes")
    p.add_argument("--record", metavar="BAG", help="record every suite topic into this bag")
    p.add_argument("--namespace", metavar="NS", default="/", help="run the suite in this ROS "
                   "namespace (topics, nodes, and /clock remapped into it), so suites run side "
                   "by side in one domain")
    p.add_argument("--foxglove", metavar="PORT", nargs="?", const=8765,
                   type=number_flag("int", min=1, max=65535),
                   help="serve the suite's topics on a Foxglove WebSocket at localhost:PORT "
                   "(default 8765) while it runs")
    p.add_argument("--json", action="store_true", help="print one JSON object instead")
    return p


def _flatten(d: dict[str, Any], prefix: str = "") -> dict[str, Any]:
    out: dict[str, Any] = {}
    for k, v in d.items():
        name = f"{prefix}{k}"
        if isinstance(v, dict):
            out.update(_flatten(v, name + "."))
        else:
            out[name] = v
    return out


def read_param_files(paths: list[str]) -> tuple[dict[str, Any], dict[str, Any]]:
    """(scenario values by dotted name, node-level values) from node parameter files."""
    flat: dict[str, Any] = {}
    for path in paths:
        try:
            doc = read_yaml(Path(path).read_text())
        except (OSError, YAMLError) as exc:
            raise ScenarioError(f"{path}: cannot read: {exc}") from None
        if not isinstance(doc, dict):
            raise ScenarioError(f"{path}: expected `node_name: ros__parameters:` mappings")
        for node, body in doc.items():
            params = (body or {}).get("ros__parameters") if isinstance(body, dict) else None
            name = node.removeprefix("/**/").lstrip("/")
            if name not in (PLANT, CONTROLLER, "**") or not isinstance(params, dict):
                raise ScenarioError(f"{path}: {node}: expected {PLANT} or {CONTROLLER} with "
                                    "ros__parameters")
            flat.update(_flatten(params))
    scen = {k: _from_file(k, v) for k, v in flat.items() if k in schema.BY_NAME}
    node = {k: v for k, v in flat.items() if k in NODE_BY_NAME}
    unknown = sorted(set(flat) - set(scen) - set(node) - {"use_sim_time"})
    if unknown:
        raise ScenarioError(f"{', '.join(paths)}: unknown parameters: {', '.join(unknown)}")
    return scen, node


def _from_file(name: str, value: Any) -> Any:
    if schema.BY_NAME[name].kind == "mat2" and isinstance(value, list) and len(value) == 4:
        return [value[:2], value[2:]]
    return value


def load(args: argparse.Namespace) -> tuple[Scenario, dict[str, Any]]:
    node_values: dict[str, Any] = {}
    if args.params:
        flat, node_values = read_param_files(args.params)
        where = ", ".join(args.params)
        scenario = build_scenario(validate_values(flat, where), Path(args.params[0]).stem,
                                  where)
    elif args.scenario or DEFAULT_SCENARIO.exists():
        scenario = load_scenario(args.scenario or DEFAULT_SCENARIO)
    else:
        scenario = build_scenario(validate_values({}, "defaults"), "defaults", "defaults")
    if args.duration is not None:
        values = dict(scenario.values, **{"simulation.duration": args.duration})
        scenario = build_scenario(validate_values(values, "--duration"), scenario.name,
                                  "--duration", scenario.description, scenario.claims)
    node_values["mode"] = args.mode or node_values.get("mode", "lockstep")
    if args.executor:
        node_values["executor"] = args.executor
    if args.thread_priority is not None:
        node_values["thread_priority"] = args.thread_priority
    return scenario, node_values


def _print_metrics(summ: dict[str, Any], claims: dict[str, Any], as_json: bool) -> None:
    try:
        from sliding_force.analysis.report import check_claims, format_table
    except ImportError:
        check_claims = format_table = None
    if as_json:
        summ["claims"] = claims
        if check_claims is not None:
            summ["claims_met"] = check_claims(summ, claims)
        print(json.dumps(summ))
    elif format_table is not None:
        print(format_table(summ, claims))
    else:  # fallback until sliding_force.analysis.report exists
        print(f"scenario {summ['scenario']}: {summ['duration_s']:g} s at "
              f"{summ['control_rate_hz']:g} Hz, diverged={summ['diverged']}")
        for ax in summ["axes"]:
            print("  " + "  ".join(f"{k}={v}" for k, v in ax.items()))


def main(args: argparse.Namespace) -> int:
    scenario, node_values = load(args)  # a ScenarioError: one line, exit 2 (cli/main.py)
    if args.record and Path(args.record).exists() and (
            not Path(args.record).is_dir() or any(Path(args.record).iterdir())):
        raise UsageError(f"--record {args.record}: exists; refusing to overwrite a bag "
                         "(choose a new path)")
    if args.foxglove is not None:
        _check_port(args.foxglove)
    from sliding_force.cli.session import Session  # rclpy: only when a run starts

    with tempfile.TemporaryDirectory(prefix="sliding_force_run_") as tmp:
        pfile = Path(tmp) / "params.yaml"
        pfile.write_text(params_yaml(scenario, node_values={**node_values, "paused": True}))
        session = Session(scenario, pfile, node_values["mode"], record=args.record,
                          composed=args.composed, namespace=args.namespace,
                          foxglove=args.foxglove)
        code, result = session.run()
    if result is not None:
        # the metrics streamed during the run (its result keeps no series); a stand-in
        # session without them gives its result's series
        summ = getattr(session, "metrics", None) or summary(result)
        _print_metrics(summ, scenario.claims, args.json)
        if code == 0:
            code = verdict(summ, scenario.claims)
        if code == 0 and getattr(session, "undelivered", None):
            code = NOT_MET  # the claims were checked on incomplete data
    return code


def _check_port(port: int) -> None:
    """Refuse a --foxglove port that cannot be served, before any node starts."""
    import socket

    from sliding_force.cli.live_view import HOST

    with socket.socket() as s:
        try:
            s.bind((HOST, port))
        except OSError as exc:
            raise UsageError(f"--foxglove {port}: cannot serve on {HOST}:{port} "
                             f"({exc.strerror or exc})") from None
