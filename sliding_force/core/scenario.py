"""Scenario files: YAML with one section per part of the loop (see docs/scenarios.md).

``load_scenario(path)`` rejects unknown keys, wrong shapes and out-of-range values with a
``ScenarioError`` that names the file and the key, and builds the parameter sets
(core/params.py) and the environment, so that a non-passive environment is refused before
anything runs. Nothing here imports the kernel: a scenario loads without numba.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import yaml

from .environment import Environment, LinearStiffness, SaturatingStiffness, scale_environment
from .params import (
    AdmittanceParams,
    ArmParams,
    EstimatorParams,
    FaultParams,
    ObserverParams,
    PIParams,
    ReferenceProfile,
    SafetyParams,
    SensorParams,
    SlidingParams,
)
from .schema import BY_NAME, SECTIONS, defaults

TOP_LEVEL = ("name", "description", "claims")
CLAIM_KEYS = (
    "source", "window_s", "steady_state_error_pct", "settling_time_s", "chattering_pct",
    "stiffness_error_pct", "D_k_final", "tracking_rms_pct", "tracking_max_pct", "effort_pp_Nm",
    "effort_rate_max", "environment_velocity_pp",
)
# informational: printed, never judged (window_s sets the window of the judged ones)
CLAIM_NOTES = ("source", "window_s", "D_k_final")


class _Loader(yaml.SafeLoader):
    """SafeLoader that also reads 1e5 / 5.0e5 as floats (YAML 1.2; PyYAML needs 1.0e+5)."""


_Loader.add_implicit_resolver(
    "tag:yaml.org,2002:float",
    re.compile(r"^[-+]?(?:[0-9][0-9_]*)(?:\.[0-9_]*)?[eE][-+]?[0-9]+$"),
    list("-+0123456789"),
)


def read_yaml(text: str) -> Any:
    """Parse YAML with the float rule above (used for scenarios and parameter files)."""
    return yaml.load(text, Loader=_Loader)  # noqa: S506 - a SafeLoader subclass


class ScenarioError(ValueError):
    """A scenario that cannot be run; the message names the file and the key."""


@dataclass(frozen=True)
class Limits:
    """Physical bounds past which a run is declared diverged."""

    max_joint_speed: float = 50.0
    max_displacement: float = 0.5
    max_force: float = 1.0e5


@dataclass(frozen=True)
class Scenario:
    name: str
    arm: ArmParams
    sensor: SensorParams
    environment: Environment
    controller: SlidingParams
    reference: ReferenceProfile
    control_rate: float
    integration_step: float
    duration: float
    limits: Limits = field(default_factory=Limits)
    actuation_delay: int = 0
    description: str = ""
    claims: dict[str, Any] = field(default_factory=dict)
    values: dict[str, Any] = field(default_factory=dict, compare=False, repr=False)
    controller_type: str = "sliding"
    pi: PIParams = field(default_factory=PIParams)
    admittance: AdmittanceParams = field(default_factory=AdmittanceParams)
    safety: SafetyParams = field(default_factory=SafetyParams)
    faults: FaultParams = field(default_factory=FaultParams)

    @property
    def period(self) -> float:
        return 1.0 / self.control_rate

    @property
    def law_params(self) -> SlidingParams | PIParams | AdmittanceParams:
        """The parameters of the selected controller (what its ``set_params`` takes)."""
        return {"sliding": self.controller, "pi": self.pi,
                "admittance": self.admittance}[self.controller_type]


def flatten(doc: dict[str, Any], where: str) -> dict[str, Any]:
    """Nested sections -> dotted names; unknown sections or keys raise ScenarioError."""
    flat: dict[str, Any] = {}
    for section, body in doc.items():
        if section in TOP_LEVEL:
            continue
        if section not in SECTIONS:
            raise ScenarioError(
                f"{where}: {section}: unknown section (known: {', '.join(SECTIONS + TOP_LEVEL)})"
            )
        if not isinstance(body, dict):
            raise ScenarioError(f"{where}: {section}: expected a mapping of keys")
        for key, value in body.items():
            name = f"{section}.{key}"
            if name not in BY_NAME:
                known = ", ".join(s.key for s in BY_NAME.values() if s.section == section)
                raise ScenarioError(f"{where}: {name}: unknown key (known in {section}: {known})")
            flat[name] = value
    return flat


def validate_values(flat: dict[str, Any], where: str) -> dict[str, Any]:
    """Defaults overlaid with ``flat``, each value checked against its spec."""
    values = defaults()
    for name, value in flat.items():
        try:
            values[name] = BY_NAME[name].validate(value)
        except ValueError as exc:
            raise ScenarioError(f"{where}: {name}: {exc}") from None
    return values


def _section(where: str, key: str, build: Any) -> Any:
    try:
        return build()
    except (ValueError, ZeroDivisionError) as exc:
        raise ScenarioError(f"{where}: {key}: {exc}") from None


def build_environment(v: dict[str, Any]) -> Environment:
    if v["environment.stiffness_model"] == "linear":
        stiffness: Any = LinearStiffness(v["environment.stiffness"])
    else:
        stiffness = SaturatingStiffness(
            v["environment.slope"], v["environment.knee"], v["environment.plateau"],
            v["environment.coupling"],
        )
    return Environment(v["environment.inertia"], v["environment.damping"], stiffness)


def build_arm(v: dict[str, Any]) -> ArmParams:
    return ArmParams(v["arm.lengths"], v["arm.masses"], v["arm.mass_model"], v["arm.gravity"],
                     v["arm.initial_joint_positions"])


def build_sensor(v: dict[str, Any]) -> SensorParams:
    return SensorParams(v["sensor.stiffness"], v["sensor.angle"], v["sensor.noise_std"],
                        v["sensor.bias"], v["sensor.quantum"], v["sensor.seed"],
                        v["sensor.delay_periods"])


def build_estimator(v: dict[str, Any]) -> EstimatorParams:
    e = {s.key: v[s.name] for s in BY_NAME.values() if s.section == "estimator"}
    return EstimatorParams(**e)


def build_controller(v: dict[str, Any]) -> SlidingParams:
    c = {s.key: v[s.name] for s in BY_NAME.values()
         if s.section == "controller" and s.key != "type"}
    c["lam"] = c.pop("Lambda")
    o = ObserverParams(**{s.key: v[s.name] for s in BY_NAME.values() if s.section == "observer"})
    return SlidingParams(**c, estimator=build_estimator(v), observer=o)


def build_pi(v: dict[str, Any]) -> PIParams:
    return PIParams(**{s.key: v[s.name] for s in BY_NAME.values() if s.section == "pi"})


def build_admittance(v: dict[str, Any]) -> AdmittanceParams:
    return AdmittanceParams(**{s.key: v[s.name] for s in BY_NAME.values()
                               if s.section == "admittance"})


def build_reference(v: dict[str, Any]) -> ReferenceProfile:
    r = {s.key: v[s.name] for s in BY_NAME.values() if s.section == "reference"}
    return ReferenceProfile(**r)


def build_scenario(values: dict[str, Any], name: str = "scenario", where: str = "<values>",
                   description: str = "", claims: dict | None = None) -> Scenario:
    """A Scenario from validated dotted values; model errors name their section."""
    arm = _section(where, "arm", lambda: build_arm(values))
    environment = _section(where, "environment", lambda: build_environment(values))
    return Scenario(
        name=name,
        arm=arm,
        sensor=_section(where, "sensor", lambda: build_sensor(values)),
        environment=environment,
        controller=_section(where, "controller", lambda: build_controller(values)),
        reference=_section(where, "reference", lambda: build_reference(values)),
        control_rate=values["simulation.control_rate"],
        integration_step=values["simulation.integration_step"],
        duration=values["simulation.duration"],
        actuation_delay=values["simulation.actuation_delay_periods"],
        limits=Limits(values["limits.max_joint_speed"], values["limits.max_displacement"],
                      values["limits.max_force"]),
        description=description,
        claims=dict(claims or {}),
        values=dict(values),
        controller_type=values["controller.type"],
        pi=_section(where, "pi", lambda: build_pi(values)),
        admittance=_section(where, "admittance", lambda: build_admittance(values)),
        safety=_section(where, "safety", lambda: build_safety(values)),
        faults=_section(where, "fault", lambda: build_faults(values, environment)),
    )


def build_faults(v: dict[str, Any], env: Environment) -> FaultParams:
    """The fault section; a stiffness step must leave the environment passive."""
    fp = FaultParams.from_values(v)
    if fp.stiffness_step_time >= 0.0:
        scale_environment(env, fp.stiffness_step_factor)
    return fp


def build_safety(v: dict[str, Any]) -> SafetyParams:
    return SafetyParams(**{s.key: v[s.name] for s in BY_NAME.values() if s.section == "safety"})


def load_scenario(path: str | Path, overrides: dict[str, Any] | None = None) -> Scenario:
    """Read, validate and build a scenario file; ``overrides`` are dotted names."""
    path = Path(path)
    where = str(path)
    try:
        text = path.read_text()
    except OSError as exc:
        raise ScenarioError(f"{where}: cannot read: {exc.strerror}") from None
    try:
        doc = read_yaml(text)
    except yaml.YAMLError as exc:
        raise ScenarioError(f"{where}: not valid YAML: {exc}") from None
    if not isinstance(doc, dict):
        raise ScenarioError(f"{where}: expected a mapping of sections at the top level")
    flat = flatten(doc, where)
    flat.update(overrides or {})
    values = validate_values(flat, where)
    claims = doc.get("claims") or {}
    if not isinstance(claims, dict):
        raise ScenarioError(f"{where}: claims: expected a mapping")
    for key in claims:
        if key not in CLAIM_KEYS:
            known = ", ".join(CLAIM_KEYS)
            raise ScenarioError(f"{where}: claims.{key}: unknown key (known: {known})")
    return build_scenario(values, str(doc.get("name", path.stem)), where,
                          str(doc.get("description", "")), claims)
