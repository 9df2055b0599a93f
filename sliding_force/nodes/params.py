"""ROS parameters from ``core.schema``: declaration, reading, and validated live sets.

Each :class:`ParamSpec` becomes one ROS parameter of the same dotted name (nested YAML under
``ros__parameters``). Types: float → double, int → integer, bool, str → string,
vec2 / mat2 → double array of length 2 / 4 (mat2 row-major), strlist → string array.
``schema.NODE_SPECS`` adds the node-level parameters (timing mode, executor, ...) that are
not part of a scenario.
"""

from __future__ import annotations

import math
import re
from collections.abc import Callable
from typing import Any

from rcl_interfaces.msg import (
    FloatingPointRange,
    IntegerRange,
    ParameterDescriptor,
    ParameterType,
    SetParametersResult,
)
from rclpy.exceptions import InvalidParameterTypeException, ParameterException
from rclpy.node import Node
from rclpy.parameter import Parameter

from sliding_force.core import scenario as sc_mod
from sliding_force.core import schema
from sliding_force.core.schema import NODE_SPECS, ParamSpec

NODE_BY_NAME = {s.name: s for s in NODE_SPECS}

ROS_TYPE = {
    "float": ParameterType.PARAMETER_DOUBLE, "int": ParameterType.PARAMETER_INTEGER,
    "bool": ParameterType.PARAMETER_BOOL, "str": ParameterType.PARAMETER_STRING,
    "vec2": ParameterType.PARAMETER_DOUBLE_ARRAY, "mat2": ParameterType.PARAMETER_DOUBLE_ARRAY,
    "strlist": ParameterType.PARAMETER_STRING_ARRAY,
    "intlist": ParameterType.PARAMETER_INTEGER_ARRAY,
    "waypoints": ParameterType.PARAMETER_DOUBLE_ARRAY,
}
TYPE_NAME = {"float": "double", "int": "integer", "bool": "bool", "str": "string",
             "vec2": "double[2]", "mat2": "double[4] (row-major 2x2)", "strlist": "string[2]",
             "intlist": "integer[]", "waypoints": "double[3n] (t, F_x, F_y per waypoint)"}


def node_specs(node: str) -> list[ParamSpec]:
    """Every parameter ``node`` declares: the scenario's, then the node-level ones."""
    return schema.specs_for(node) + [s for s in NODE_SPECS if node in s.nodes]


def scenario_of(values: dict[str, Any], node: str) -> sc_mod.Scenario:
    """The scenario that ``node``'s parameter values (by dotted name) describe: the scenario
    keys among them validated and built, named after the node (raises ScenarioError, a
    ValueError, naming the parameter)."""
    flat = {k: v for k, v in values.items() if k in sc_mod.BY_NAME}
    return sc_mod.build_scenario(sc_mod.validate_values(flat, node), node, node)


def to_ros(spec: ParamSpec, value: Any) -> Any:
    """A normalised spec value as the Python value of its ROS parameter."""
    if spec.kind in ("vec2", "mat2"):
        return [float(v) for v in value]
    if spec.kind == "strlist":
        return [str(v) for v in value]
    if spec.kind == "intlist":
        return [int(v) for v in value]
    if spec.kind == "waypoints":
        return [float(x) for w in value for x in w]
    return value


def from_ros(spec: ParamSpec, value: Any) -> Any:
    """A ROS parameter value in the form ``spec.validate`` expects (raises ValueError)."""
    if spec.kind == "mat2":
        v = list(value)
        if len(v) != 4:
            raise ValueError(f"expected 4 numbers (row-major 2x2), got {len(v)}")
        return [[v[0], v[1]], [v[2], v[3]]]
    if spec.kind == "waypoints":
        v = list(value)
        if len(v) % 3:
            raise ValueError(f"expected 3 numbers per waypoint (t, F_x, F_y), got {len(v)}")
        return [v[i:i + 3] for i in range(0, len(v), 3)]
    if spec.kind in ("vec2", "strlist", "intlist"):
        return list(value)
    return value


def descriptor(spec: ParamSpec) -> ParameterDescriptor:
    """Description with unit, type, range (scalars), read-only and restart-only flags."""
    unit = f" [{spec.unit}]" if spec.unit else ""
    restart = " (restart-only: set at start, refused live)" if spec.restart_only else ""
    d = ParameterDescriptor(name=spec.name, type=ROS_TYPE[spec.kind], read_only=spec.read_only,
                            description=f"{spec.description}{unit}{restart}")
    rng = spec.range_text()
    if rng:
        d.additional_constraints = rng
    if spec.kind == "float" and (spec.min is not None or spec.max is not None):
        lo = -math.inf if spec.min is None else spec.min
        hi = math.inf if spec.max is None else spec.max
        d.floating_point_range = [FloatingPointRange(from_value=lo, to_value=hi, step=0.0)]
    elif spec.kind == "int" and (spec.min is not None or spec.max is not None):
        lo = -(2**63) if spec.min is None else int(spec.min)
        hi = 2**63 - 1 if spec.max is None else int(spec.max)
        d.integer_range = [IntegerRange(from_value=lo, to_value=hi, step=0)]
    return d


def declare_all(node: Node, specs: list[ParamSpec]) -> dict[str, Any]:
    """Declare ``specs`` on ``node`` (overrides from --params-file / -p apply) and return the
    validated values by dotted name. Raises ValueError naming the parameter."""
    values: dict[str, Any] = {}
    for spec in specs:
        default = to_ros(spec, spec.default)
        try:
            if default == [] and spec.kind == "intlist":
                _declare_empty_intlist(node, spec)
            else:
                node.declare_parameter(spec.name, default, descriptor(spec))
        except InvalidParameterTypeException as exc:
            got = re.search(r"to '(.*)' of type '(\w+)'", str(exc))
            raise ValueError(
                f"parameter {spec.name}: expected {TYPE_NAME[spec.kind]}{_range_clause(spec)}"
                + (f", got {got[2].lower()} {got[1]}" if got else "")
                + (" (write 250.0 for a double, not 250)" if spec.kind == "float" else "")
            ) from None
        except ParameterException as exc:  # rclpy refused the override: outside the range
            got = re.search(r"value \((.*)\) for parameter", str(exc))
            raise ValueError(f"parameter {spec.name}: {got[1] if got else 'value'} is out of "
                             f"range{_range_clause(spec)}") from None
        raw = node.get_parameter(spec.name).value
        try:
            values[spec.name] = spec.validate(from_ros(spec, raw))
        except ValueError as exc:
            raise ValueError(f"parameter {spec.name}: {exc}") from None
    return values


def _declare_empty_intlist(node: Node, spec: ParamSpec) -> None:
    """An integer list defaulting to []: rclpy infers no type from [] and a file's ``[]``
    leaves the parameter unset, which ``ros2 param get/dump`` cannot show. Declared typed,
    then set to [] when unset; the descriptor is writable for that one set, and
    :func:`on_set_callback` refuses later sets of a read-only spec."""
    d = descriptor(spec)
    d.read_only = False
    node.declare_parameter(spec.name, Parameter.Type.INTEGER_ARRAY, d)
    if node.get_parameters_by_prefix("")[spec.name].type_ == Parameter.Type.NOT_SET:
        node.set_parameters([Parameter(spec.name, Parameter.Type.INTEGER_ARRAY, [])])


def _range_clause(spec: ParamSpec) -> str:
    rng = spec.range_text()
    return f" ({rng})" if rng else ""


Builder = Callable[[dict[str, Any], set[str]], Callable[[], None]]


def on_set_callback(node: Node, specs: list[ParamSpec], values: dict[str, Any],
                    build: Builder, defer: Callable[[Callable[[], None]], None] | None = None
                    ) -> Callable[[list[Parameter]], SetParametersResult]:
    """An ``add_on_set_parameters_callback`` callback.

    Each new value is validated with its spec and overlaid on the values accepted so far;
    ``build(new_values, changed_names)`` must construct every affected model object (raising
    ValueError/ScenarioError with the reason) and return a function that installs them. The
    install runs, and ``values`` is updated, only if everything succeeded: a rejected set
    changes nothing. With ``defer`` (the parameter services answer on their own thread,
    nodes/param_thread.py) the install and the update are handed to it, to run on the loop's
    thread at its next sample; a later set builds on the accepted ones meanwhile.
    """
    by_name = {s.name: s for s in specs}
    staged = dict(values)  # values with every accepted set, installed or not yet

    def callback(params: list[Parameter]) -> SetParametersResult:
        new = dict(staged)
        changed: set[str] = set()
        for p in params:
            spec = by_name.get(p.name)
            if spec is None:  # e.g. use_sim_time: rclpy handles it
                continue
            if spec.read_only:  # rclpy refuses these itself, except an empty intlist's
                return SetParametersResult(
                    successful=False, reason=f"Trying to set a read-only parameter: {p.name}.")
            try:
                new[p.name] = spec.validate(from_ros(spec, p.value))
            except (ValueError, TypeError) as exc:
                return SetParametersResult(successful=False, reason=f"{p.name}: {exc}")
            if new[p.name] != staged[p.name]:
                changed.add(p.name)
        if not changed:
            return SetParametersResult(successful=True)
        try:
            install = build(new, changed)
        except ValueError as exc:
            return SetParametersResult(successful=False, reason=str(exc))
        staged.update(new)
        changes = {name: new[name] for name in changed}

        def apply() -> None:
            install()
            values.update(changes)
            node.get_logger().info("parameters changed: " + ", ".join(sorted(changed)))

        if defer is None:
            apply()
        else:
            defer(apply)
        return SetParametersResult(successful=True)

    return callback


def _number(text: str) -> float | None:
    try:
        return float(text)
    except ValueError:
        return None


def coerce(spec: ParamSpec, p: Parameter) -> Parameter:
    """``p`` in ``spec``'s declared type where the tools lose it: ``ros2 param load`` (rclpy's
    ``parameter_dict_from_yaml_file``) re-parses ``str(value)``, so a double whose repr has no
    point (``1e-05``) comes as a string, an empty list as a bool array; ``ros2 param set``
    sends ``250`` as an integer. Anything else is left for the type check to refuse."""
    t, v = p.type_, p.value
    if spec.kind == "float":
        if t == Parameter.Type.INTEGER:
            return Parameter(p.name, Parameter.Type.DOUBLE, float(v))
        if t == Parameter.Type.STRING and _number(v) is not None:
            return Parameter(p.name, Parameter.Type.DOUBLE, _number(v))
    elif spec.kind in ("vec2", "mat2"):
        if t == Parameter.Type.INTEGER_ARRAY or (t == Parameter.Type.BOOL_ARRAY and not v):
            return Parameter(p.name, Parameter.Type.DOUBLE_ARRAY, [float(x) for x in v])
    elif spec.kind == "intlist" and t == Parameter.Type.BOOL_ARRAY and not v:
        return Parameter(p.name, Parameter.Type.INTEGER_ARRAY, [])
    return p


def pre_set_callback(specs: list[ParamSpec]) -> Callable[[list[Parameter]], list[Parameter]]:
    """An ``add_pre_set_parameters_callback`` callback (it runs before rclpy's type check):
    :func:`coerce` for every declared parameter, so a dump loads back (docs/nodes.md)."""
    by_name = {s.name: s for s in specs}

    def callback(params: list[Parameter]) -> list[Parameter]:
        return [coerce(by_name[p.name], p) if p.name in by_name else p for p in params]

    return callback


def start_validation(node: Node, specs: list[ParamSpec], values: dict[str, Any],
                     rebuild: Callable, defer: Callable[[Callable[[], None]], None] | None = None
                     ) -> tuple[str, str]:
    """What both nodes do once their parameters are declared: coerce what the tools send
    (:func:`coerce`), validate live sets through ``rebuild`` (installed through ``defer``,
    see :func:`on_set_callback`), and in lockstep run on /clock. Returns (mode, executor
    kind)."""
    node.add_pre_set_parameters_callback(pre_set_callback(specs))
    mode = values["mode"]
    if mode == "lockstep" and not node.get_parameter("use_sim_time").value:
        node.set_parameters([Parameter("use_sim_time", value=True)])
    node.add_on_set_parameters_callback(on_set_callback(node, specs, values, rebuild, defer))
    return mode, values["executor"]
