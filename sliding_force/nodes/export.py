"""Generated files: node parameter YAML from a scenario, and docs/parameters.md.

``sliding-force param export SCENARIO -o FILE`` and ``sliding-force param docs -o FILE``
call these; tests check that the committed files equal their output.
"""

from __future__ import annotations

import textwrap
from pathlib import Path
from typing import Any

import yaml

from sliding_force.core import schema
from sliding_force.core.scenario import Scenario, load_scenario
from sliding_force.core.schema import CONTROLLER, PLANT
from sliding_force.nodes.params import NODE_SPECS, TYPE_NAME, node_specs, to_ros

NODES = (PLANT, CONTROLLER)


def _nest(flat: dict[str, Any]) -> dict[str, Any]:
    out: dict[str, Any] = {}
    for name, value in flat.items():
        d = out
        *parents, leaf = name.split(".")
        for p in parents:
            d = d.setdefault(p, {})
        d[leaf] = value
    return out


class _Dumper(yaml.SafeDumper):
    """Block mappings, flow lists (``[1.0, 0.0]``), as ROS parameter files are written; no
    anchors for a value both nodes share (rcl's parser refuses aliases)."""

    def ignore_aliases(self, data: object) -> bool:
        return True


_Dumper.add_representer(
    list, lambda d, v: d.represent_sequence("tag:yaml.org,2002:seq", v, flow_style=True))


def params_document(values: dict[str, Any], node_values: dict[str, Any] | None = None
                    ) -> dict[str, Any]:
    """``{/**/node: {ros__parameters: {...}}}`` for both nodes (in any namespace) from validated
    scenario values; ``node_values`` sets node-level parameters (mode, executor, paused,
    use_sim_time...)."""
    node_values = node_values or {}
    doc: dict[str, Any] = {}
    for node in NODES:
        flat: dict[str, Any] = {}
        for spec in node_specs(node):
            if spec.name in values:
                flat[spec.name] = to_ros(spec, values[spec.name])
            elif spec.name in node_values:
                flat[spec.name] = node_values[spec.name]
            else:
                flat[spec.name] = to_ros(spec, spec.default)
        for k, v in node_values.items():
            if k not in flat and (k == "use_sim_time" or k not in {s.name for s in NODE_SPECS}):
                flat[k] = v
        doc[f"/**/{node}"] = {"ros__parameters": _nest(flat)}  # in any namespace (__ns)
    return doc


def params_yaml(scenario: Scenario, source: str = "", node_values: dict | None = None) -> str:
    head = (f"# Node parameters for scenario '{scenario.name}'"
            + (f" (generated from {source} by `sliding-force param export`; do not edit)"
               if source else "") + "\n")
    body = yaml.dump(params_document(scenario.values, node_values), Dumper=_Dumper,
                     sort_keys=False, default_flow_style=False, width=100)
    return head + body


def default_mode(scenario: Scenario) -> tuple[str, str]:
    """(the timing mode a node file of ``scenario`` defaults to, why): realtime only for a
    design that declares an actuation delay, i.e. gives a late effort a period to arrive;
    one that declares none needs every effort within its own period, which lockstep
    guarantees and a wall clock on a shared machine does not."""
    d = scenario.actuation_delay
    if d > 0:
        return "realtime", (f"realtime: the design declares {d} period{'s' if d > 1 else ''} "
                            f"of actuation delay, so an effort has {d + 1} periods to arrive")
    return "lockstep", ("lockstep: the design declares no actuation delay "
                        "(simulation.actuation_delay_periods: 0), so one late effort is a "
                        "delay it was not designed for; in realtime it can diverge "
                        "(docs/usage.md). Override with mode:=realtime to try")


def export_scenario(path: str | Path) -> str:
    """The parameter file text for a scenario file (path shown relative as given), in the
    mode its design holds (:func:`default_mode`)."""
    scenario = load_scenario(path)
    mode, why = default_mode(scenario)
    text = params_yaml(scenario, f"config/scenarios/{Path(path).name}", {"mode": mode})
    head, _, body = text.partition("\n")
    why = "\n".join(textwrap.wrap(f"mode {why}", 96, initial_indent="# ",
                                   subsequent_indent="# "))
    return f"{head}\n{why}\n{body}"


def parameters_markdown() -> str:
    """docs/parameters.md: every declared parameter of both nodes."""
    lines = [
        "# Node parameters",
        "",
        "Generated from `sliding_force.core.schema.SPECS` and `sliding_force.core.schema."
        "NODE_SPECS` by `sliding-force param docs -o docs/parameters.md`; do not edit.",
        "",
        "Dotted names are nested YAML under `ros__parameters` (e.g. `controller.Lambda` is "
        "`controller: {Lambda: [...]}`). Types: 2x2 matrices are row-major double arrays of "
        "4. Read-only parameters can only be set at start (`--params-file`, `-p`); "
        "`restart` marks an initial state (estimator, filter): set at start, a live set is "
        "refused with the reason (restart the node). "
        "Nodes: P = `plant_sim`, C = `sliding_force_controller`.",
        "",
        "| name | type | unit | default | range | read-only | node | description |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for spec in (*schema.SPECS, *NODE_SPECS):
        default = to_ros(spec, spec.default)
        if isinstance(default, list):
            default = "[" + ", ".join(f"{v:g}" if isinstance(v, float) else str(v)
                                      for v in default) + "]"
        elif isinstance(default, bool):
            default = str(default).lower()
        elif isinstance(default, float):
            default = f"{default:g}"
        nodes = "".join("P" if n == PLANT else "C" for n in NODES if n in spec.nodes)
        desc = spec.description.replace("|", "\\|")
        lines.append(f"| `{spec.name}` | {TYPE_NAME[spec.kind]} | {spec.unit} | {default} | "
                     f"{spec.range_text().replace('|', '/')} | "
                     f"{'yes' if spec.read_only else 'restart' if spec.restart_only else ''} | "
                     f"{nodes} | {desc} |")
    return "\n".join(lines) + "\n"
