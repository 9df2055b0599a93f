"""Digests of the rows of the shipped designs, for test_model_error.py's check that every
switch of issue 24's robust design, left off, changes nothing (test/fixtures/golden_rows.json).

    .venv/bin/python test/tools/golden_rows.py [--write]

Each case is a shipped scenario (or a baseline on one) simulated for 1 s; the digest is the
SHA-256 of its rows' float64 bytes. The file was written from main without the switches
(29b5af3, whose rows are 52f2d37's with the contact columns added); a change that is meant
to move a shipped design, or adds a column, writes it again (``--write``) and says so in its
commit.
"""

from __future__ import annotations

import argparse
import hashlib
import json
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[2]
FIXTURE = ROOT / "test" / "fixtures" / "golden_rows.json"
SC = ROOT / "config" / "scenarios"
CASES: dict[str, tuple[str, dict]] = {
    "example1": ("example1.yaml", {}),
    "example2": ("example2.yaml", {}),
    "example1_real_sensor": ("example1_real_sensor.yaml", {}),
    "example2_real_sensor": ("example2_real_sensor.yaml", {}),
    "example1_real_sensor_friction": ("example1_real_sensor.yaml",
                                      {"drive.coulomb": [1.0, 1.0], "drive.lag_ms": [2.0, 2.0],
                                       "environment.inertia": [[2.0, 0.0], [0.0, 2.0]]}),
    "pi": ("example1_real_sensor.yaml", {"controller.type": "pi"}),
    "admittance": ("example1_real_sensor.yaml", {"controller.type": "admittance"}),
}
DURATION = 1.0


def digests() -> dict[str, str]:
    """case → SHA-256 of its rows."""
    from sliding_force.core.scenario import load_scenario
    from sliding_force.core.simulation import simulate

    out = {}
    for name, (file, over) in CASES.items():
        rows = simulate(load_scenario(SC / file, over), DURATION).data
        out[name] = hashlib.sha256(np.ascontiguousarray(rows, dtype=np.float64)).hexdigest()
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--write", action="store_true", help=f"write {FIXTURE.name}")
    args = ap.parse_args()
    d = digests()
    print(json.dumps(d, indent=1))
    if args.write:
        FIXTURE.write_text(json.dumps(d, indent=1) + "\n")


if __name__ == "__main__":
    main()
