"""The parameter-service side of `sliding-force param` (needs rclpy)."""

from __future__ import annotations

import argparse
import os
import sys
import time
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from typing import Any

import rclpy
import yaml
from rcl_interfaces.msg import Parameter as ParameterMsg
from rcl_interfaces.msg import ParameterType, ParameterValue
from rclpy.node import Node
from rclpy.parameter import get_parameter_value, parameter_value_to_python
from rclpy.parameter_client import AsyncParameterClient
from rclpy.signals import SignalHandlerOptions

GET_LABEL = {
    ParameterType.PARAMETER_BOOL: ("Boolean value is:", "bool_value"),
    ParameterType.PARAMETER_INTEGER: ("Integer value is:", "integer_value"),
    ParameterType.PARAMETER_DOUBLE: ("Double value is:", "double_value"),
    ParameterType.PARAMETER_STRING: ("String value is:", "string_value"),
    ParameterType.PARAMETER_BYTE_ARRAY: ("Byte values are:", "byte_array_value"),
    ParameterType.PARAMETER_BOOL_ARRAY: ("Boolean values are:", "bool_array_value"),
    ParameterType.PARAMETER_INTEGER_ARRAY: ("Integer values are:", "integer_array_value"),
    ParameterType.PARAMETER_DOUBLE_ARRAY: ("Double values are:", "double_array_value"),
    ParameterType.PARAMETER_STRING_ARRAY: ("String values are:", "string_array_value"),
}
TYPE_NAMES = {
    ParameterType.PARAMETER_NOT_SET: "not set", ParameterType.PARAMETER_BOOL: "boolean",
    ParameterType.PARAMETER_INTEGER: "integer", ParameterType.PARAMETER_DOUBLE: "double",
    ParameterType.PARAMETER_STRING: "string", ParameterType.PARAMETER_BYTE_ARRAY: "byte array",
    ParameterType.PARAMETER_BOOL_ARRAY: "boolean array",
    ParameterType.PARAMETER_INTEGER_ARRAY: "integer array",
    ParameterType.PARAMETER_DOUBLE_ARRAY: "double array",
    ParameterType.PARAMETER_STRING_ARRAY: "string array",
}


def _wait(node: Node, future: Any, timeout: float) -> Any:
    rclpy.spin_until_future_complete(node, future, timeout_sec=timeout)
    if not future.done():
        raise TimeoutError("service call timed out")
    return future.result()


def coerce(text: str, declared: int) -> ParameterValue:
    """`ros2 param set`'s YAML parse, plus int → double for double-typed parameters."""
    value = get_parameter_value(string_value=text)
    try:
        raw = yaml.safe_load(text)
    except yaml.YAMLError:
        return value
    if declared == ParameterType.PARAMETER_DOUBLE and isinstance(raw, int) \
            and not isinstance(raw, bool):
        return ParameterValue(type=ParameterType.PARAMETER_DOUBLE, double_value=float(raw))
    if declared == ParameterType.PARAMETER_DOUBLE_ARRAY and isinstance(raw, list):
        flat = [x for row in raw for x in (row if isinstance(row, list) else [row])]
        if flat and all(isinstance(x, int | float) and not isinstance(x, bool) for x in flat):
            return ParameterValue(type=ParameterType.PARAMETER_DOUBLE_ARRAY,
                                  double_array_value=[float(x) for x in flat])
    return value


@contextmanager
def client_node(kind: str) -> Iterator[Node]:
    """A throwaway node for one CLI call (rclpy without its signal handlers), shut down after."""
    os.environ.setdefault("AMENT_PREFIX_PATH", sys.prefix)
    rclpy.init(args=[], signal_handler_options=SignalHandlerOptions.NO)
    node = Node(f"_sliding_force_{kind}_{os.getpid()}")
    try:
        yield node
    finally:
        node.destroy_node()
        rclpy.try_shutdown()


def absolute(name: str) -> str:
    """A node name as a fully qualified one."""
    return name if name.startswith("/") else "/" + name


def wait_ready(node: Node, ready: Callable[[], bool], deadline: float) -> bool:
    """Spin ``node`` until ``ready()`` or the monotonic ``deadline`` (s); whether it got ready."""
    while not ready():
        if time.monotonic() > deadline:
            return False
        rclpy.spin_once(node, timeout_sec=0.05)
    return True


def call(args: argparse.Namespace) -> int:
    with client_node("param") as node:
        target = absolute(args.node)
        client = AsyncParameterClient(node, target)
        if not wait_ready(node, client.services_are_ready, time.monotonic() + args.timeout):
            print("Node not found", file=sys.stderr)
            return 1
        try:
            return VERB[args.verb](node, client, target, args)
        except TimeoutError as exc:
            print(f"Exception while calling the parameter service of '{args.node}': {exc}",
                  file=sys.stderr)
            return 1


def _list(node: Node, client: AsyncParameterClient, target: str, args: Any) -> int:
    res = _wait(node, client.list_parameters(), args.timeout)
    for name in sorted(res.result.names):
        print(f"  {name}")
    return 0


def _get(node: Node, client: AsyncParameterClient, target: str, args: Any) -> int:
    res = _wait(node, client.get_parameters([args.name]), args.timeout)
    if not res.values:
        print("Parameter not set", file=sys.stderr)
        return 1
    pv = res.values[0]
    if pv.type == ParameterType.PARAMETER_NOT_SET:
        print("Parameter not set.")
        return 0
    label, field = GET_LABEL[pv.type]
    print(label, getattr(pv, field))
    return 0


def _set(node: Node, client: AsyncParameterClient, target: str, args: Any) -> int:
    types = _wait(node, client.get_parameter_types([args.name]), args.timeout)
    declared = types.types[0] if types.types else ParameterType.PARAMETER_NOT_SET
    msg = ParameterMsg(name=args.name, value=coerce(args.value, declared))
    res = _wait(node, client.set_parameters([msg]), args.timeout)
    r = res.results[0]
    if r.successful:
        print("Set parameter successful" + (f": {r.reason}" if r.reason else ""))
        return 0
    print("Setting parameter failed" + (f": {r.reason}" if r.reason else ""), file=sys.stderr)
    return 1


def _dump(node: Node, client: AsyncParameterClient, target: str, args: Any) -> int:
    names = sorted(_wait(node, client.list_parameters(), args.timeout).result.names)
    res = _wait(node, client.get_parameters(names), args.timeout)
    values = {n: parameter_value_to_python(v) for n, v in zip(names, res.values, strict=True)}
    print(dump_yaml(target, values))
    return 0


def _describe(node: Node, client: AsyncParameterClient, target: str, args: Any) -> int:
    res = _wait(node, client.describe_parameters([args.name]), args.timeout)
    for d in res.descriptors:
        print(f"Parameter name: {d.name}")
        print(f"  Type: {TYPE_NAMES.get(d.type, d.type)}")
        if d.description:
            print(f"  Description: {d.description}")
        print("  Constraints:")
        if d.read_only:
            print("    Read only: true")
        for r in d.floating_point_range or d.integer_range:
            print(f"    Min value: {r.from_value}")
            print(f"    Max value: {r.to_value}")
            if r.step:
                print(f"    Step: {r.step}")
        if d.additional_constraints:
            print(f"    Additional constraints: {d.additional_constraints}")
    return 0


VERB = {"list": _list, "get": _get, "set": _set, "dump": _dump, "describe": _describe}


def insert_nested(d: dict[str, Any], name: str, value: Any) -> None:
    """`ros2 param dump`'s nesting of dotted names."""
    head, _, rest = name.partition(".")
    if rest:
        insert_nested(d.setdefault(head, {}), rest, value)
    else:
        d[name] = value


def dump_yaml(node_name: str, values: dict[str, Any]) -> str:
    out: dict[str, Any] = {node_name: {"ros__parameters": {}}}
    for name in sorted(values):
        insert_nested(out[node_name]["ros__parameters"], name, values[name])
    return yaml.dump(out, default_flow_style=False)
