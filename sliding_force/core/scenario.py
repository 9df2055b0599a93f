"""Scenario files: YAML with one section per part of the loop (see docs/scenarios.md).

``load_scenario(path)`` rejects unknown keys, wrong shapes and out-of-range values with a
``ScenarioError`` that names the file and the key, and builds the parameter sets
(core/params.py) and the environment, so that a non-passive environment is refused before
anything runs. Nothing here imports the kernel: a scenario loads without numba.
"""

from __future__ import annotations

import re
from collections.abc import Callable
from dataclasses import dataclass, field
from functools import lru_cache
from pathlib import Path
from typing import Any

import yaml

from .environment import Environment, LinearStiffness, SaturatingStiffness, scale_environment
from .params import (
    AdmittanceParams,
    ApproachParams,
    ArmParams,
    DriveParams,
    EstimatorParams,
    FaultParams,
    ModelParams,
    ObserverParams,
    PIParams,
    ReferenceProfile,
    SafetyParams,
    SensorParams,
    SlidingParams,
)
from .schema import BY_NAME, IN_SECTION, SECTIONS, defaults

TOP_LEVEL = ("name", "description", "claims")
CLAIM_KEYS = (
    "source", "window_s", "steady_state_error_pct", "settling_time_s", "chattering_pct",
    "stiffness_error_pct", "D_k_final", "tracking_rms_pct", "tracking_max_pct", "effort_pp_Nm",
    "effort_rate_max", "environment_velocity_pp", "contact_overshoot_pct", "contact_bounces",
    "contact_settling_s", "impact_effort_max_Nm", "impact_effort_rate_max",
    "release_undershoot_pct", "contact_at_end",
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
    drive: DriveParams = field(default_factory=DriveParams)
    model: ModelParams = field(default_factory=ModelParams)
    approach: ApproachParams = field(default_factory=ApproachParams)

    @property
    def period(self) -> float:
        return 1.0 / self.control_rate

    @property
    def model_arm(self) -> ArmParams:
        """The arm the controller's model has (``model`` section: factors on ``arm``)."""
        return self.model.arm(self.arm)

    @property
    def model_sensor(self) -> SensorParams:
        """The sensor the controller's model has (its stiffness)."""
        return self.model.sensor(self.sensor)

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


def build_environment(v: dict[str, Any]) -> Environment:
    if v["environment.stiffness_model"] == "linear":
        stiffness: Any = LinearStiffness(v["environment.stiffness"])
    else:
        stiffness = SaturatingStiffness(
            v["environment.slope"], v["environment.knee"], v["environment.plateau"],
            v["environment.coupling"],
        )
    return Environment(v["environment.inertia"], v["environment.damping"], stiffness,
                       v["environment.contact"], v["environment.surface"])


def build_arm(v: dict[str, Any]) -> ArmParams:
    return ArmParams(v["arm.lengths"], v["arm.masses"], v["arm.mass_model"], v["arm.gravity"],
                     v["arm.initial_joint_positions"], v["arm.payload"])


def build_approach(v: dict[str, Any]) -> ApproachParams:
    return ApproachParams(**_fields(v, "approach"))


def build_drive(v: dict[str, Any]) -> DriveParams:
    return DriveParams(**_fields(v, "drive"))


def build_model(v: dict[str, Any]) -> ModelParams:
    return ModelParams(**_fields(v, "model"))


def build_sensor(v: dict[str, Any]) -> SensorParams:
    return SensorParams(v["sensor.stiffness"], v["sensor.angle"], v["sensor.noise_std"],
                        v["sensor.bias"], v["sensor.quantum"], v["sensor.seed"],
                        v["sensor.delay_periods"])


def _fields(v: dict[str, Any], section: str, skip: tuple[str, ...] = ()) -> dict[str, Any]:
    """A section's values by key (the dataclass's field names)."""
    return {s.key: v[s.name] for s in IN_SECTION[section] if s.key not in skip}


def build_estimator(v: dict[str, Any]) -> EstimatorParams:
    return EstimatorParams(**_fields(v, "estimator"))


def build_controller(v: dict[str, Any]) -> SlidingParams:
    c = _fields(v, "controller", skip=("type",))
    c["lam"] = c.pop("Lambda")
    o = ObserverParams(**_fields(v, "observer"))
    return SlidingParams(**c, estimator=build_estimator(v), observer=o)


def build_pi(v: dict[str, Any]) -> PIParams:
    return PIParams(**_fields(v, "pi"))


def build_admittance(v: dict[str, Any]) -> AdmittanceParams:
    return AdmittanceParams(**_fields(v, "admittance"))


def build_reference(v: dict[str, Any]) -> ReferenceProfile:
    return ReferenceProfile(**_fields(v, "reference"))


def build_faults(v: dict[str, Any], env: Environment) -> FaultParams:
    """The fault section; a stiffness step must leave the environment passive."""
    fp = FaultParams.from_values(v)
    if fp.stiffness_step_time >= 0.0:
        scale_environment(env, fp.stiffness_step_factor)
    return fp


def build_safety(v: dict[str, Any]) -> SafetyParams:
    return SafetyParams(**_fields(v, "safety"))


# The parts of a scenario, each built from the sections it reads and nothing else (the law
# from controller, observer and estimator; the faults from fault and the environment they
# scale). Built parts are frozen, so scenarios that agree on a part's sections share it:
# sweeps and tunes build thousands that differ in a few keys (_part caches them).
PARTS: dict[str, tuple[tuple[str, ...], Callable[[dict[str, Any]], Any]]] = {
    "arm": (("arm",), build_arm),
    "drive": (("drive",), build_drive),
    "approach": (("approach",), build_approach),
    "model": (("model",), build_model),
    "environment": (("environment",), build_environment),
    "sensor": (("sensor",), build_sensor),
    "controller": (("controller", "observer", "estimator"), build_controller),
    "reference": (("reference",), build_reference),
    "pi": (("pi",), build_pi),
    "admittance": (("admittance",), build_admittance),
    "safety": (("safety",), build_safety),
    "fault": (("fault", "environment"), lambda v: build_faults(v, build_environment(v))),
}
PART_NAMES = {part: tuple(s.name for sec in secs for s in IN_SECTION[sec])
              for part, (secs, _) in PARTS.items()}


@lru_cache(maxsize=1024)
def _part(part: str, key: tuple[Any, ...]) -> Any:
    return PARTS[part][1](dict(zip(PART_NAMES[part], key, strict=True)))


def _built(values: dict[str, Any], part: str, where: str) -> Any:
    """The part of a scenario from validated values; its model errors name the part."""
    try:
        return _part(part, tuple(values[n] for n in PART_NAMES[part]))
    except (ValueError, ZeroDivisionError) as exc:
        raise ScenarioError(f"{where}: {part}: {exc}") from None


def build_scenario(values: dict[str, Any], name: str = "scenario", where: str = "<values>",
                   description: str = "", claims: dict | None = None) -> Scenario:
    """A Scenario from validated dotted values; model errors name their section."""
    return Scenario(
        name=name,
        arm=_built(values, "arm", where),
        sensor=_built(values, "sensor", where),
        environment=_built(values, "environment", where),
        controller=_built(values, "controller", where),
        reference=_built(values, "reference", where),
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
        pi=_built(values, "pi", where),
        admittance=_built(values, "admittance", where),
        safety=_built(values, "safety", where),
        faults=_built(values, "fault", where),
        drive=_built(values, "drive", where),
        model=_built(values, "model", where),
        approach=_built(values, "approach", where),
    )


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
