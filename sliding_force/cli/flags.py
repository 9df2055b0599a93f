"""argparse ``type=`` checkers that validate a flag with the scenario schema's own rules
(``ParamSpec.validate``: a number, finite, in range), so a bad flag is one line and exit 2
before anything runs."""

from __future__ import annotations

import argparse
from collections.abc import Callable
from typing import Any

from sliding_force.core import schema
from sliding_force.core.schema import ParamSpec


def _checker(spec: ParamSpec) -> Callable[[str], Any]:
    def parse(text: str) -> Any:
        try:
            value: Any = int(text) if spec.kind == "int" else float(text)
        except ValueError:
            what = "an integer" if spec.kind == "int" else "a number"
            raise argparse.ArgumentTypeError(f"expected {what}, got {text!r}") from None
        try:
            return spec.validate(value)
        except ValueError as exc:
            raise argparse.ArgumentTypeError(str(exc)) from None

    parse.__name__ = spec.kind
    return parse


def scenario_flag(name: str) -> Callable[[str], Any]:
    """A flag that sets the scenario value ``name`` (e.g. ``simulation.duration``)."""
    return _checker(schema.BY_NAME[name])


def node_flag(name: str) -> Callable[[str], Any]:
    """A flag that sets the node parameter ``name`` (e.g. ``thread_priority``)."""
    from sliding_force.nodes.params import NODE_BY_NAME

    return _checker(NODE_BY_NAME[name])


def number_flag(kind: str = "float", min: float | None = None, max: float | None = None,
                exclusive_min: bool = False) -> Callable[[str], Any]:
    """A flag that is not a scenario value: a finite number (``kind`` float or int) in
    [min, max] (``exclusive_min``: > min)."""
    return _checker(ParamSpec("flag", kind, None, "", "", min=min, max=max,
                              exclusive_min=exclusive_min))


def rates_flag(text: str) -> list[float]:
    """Comma-separated control rates (Hz), each checked as ``simulation.control_rate``."""
    parse = scenario_flag("simulation.control_rate")
    rates = [parse(r.strip()) for r in text.split(",") if r.strip()]
    if not rates:
        raise argparse.ArgumentTypeError(f"expected comma-separated rates in Hz, got {text!r}")
    return rates
