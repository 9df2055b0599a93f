"""Small builders shared by the core tests."""

from pathlib import Path

from sliding_force.core.scenario import Scenario, build_scenario, validate_values

ROOT = Path(__file__).resolve().parents[1]
SCENARIOS = ROOT / "config" / "scenarios"


def scenario(**overrides: object) -> Scenario:
    """Defaults overlaid with dotted overrides given as keyword args (dots as '__')."""
    flat = {k.replace("__", "."): v for k, v in overrides.items()}
    return build_scenario(validate_values(flat, "test"), "test")
