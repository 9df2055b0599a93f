"""Both nodes as processes over DDS: the loop closes, lockstep equals `simulate`, realtime
meets the headless accuracy when the machine meets its deadlines."""

from __future__ import annotations

import json

import numpy as np
import pytest

from ros_helpers import DDS_TIMING, EXAMPLE1, cli, next_domain
from sliding_force.core.scenario import load_scenario
from sliding_force.core.simulation import simulate, summary

pytestmark = DDS_TIMING

# Lockstep equals `simulate` bit for bit (see nodes_inproc_checks.py); stated tolerance 1e-12.
RTOL = 1e-12


def test_run_json_matches_simulate_metrics():
    d = next_domain()
    r = cli(d, "run", "--scenario", str(EXAMPLE1), "--duration", "2", "--json")
    assert r.returncode == 3, r.stderr  # 2 s are too short for example 1's claims (exit 3)
    assert "loop closed" in r.stderr
    assert "[ERROR]" not in r.stderr  # the end of a run is no fault (the controller idles)
    got = json.loads(r.stdout)
    assert got["claims_met"]["steady_state_error_pct"] is False
    want = summary(simulate(load_scenario(EXAMPLE1), duration=2.0))
    for g, w in zip(got["axes"], want["axes"], strict=True):
        for key in ("steady_state_error_pct", "settling_time_s", "chattering_pp_N"):
            assert g[key] == pytest.approx(w[key], rel=RTOL, abs=1e-12), key
    np.testing.assert_allclose(got["stiffness_estimate"], want["stiffness_estimate"], rtol=RTOL)
    assert got["ros"]["mode"] == "lockstep" and got["ros"]["incomplete_samples"] == 0


def test_realtime_meets_headless_accuracy():
    """Example 1 at 1 kHz wall clock. Missed deadlines change the loop (a held effort is a
    one-period delay), so the accuracy check applies when ≥ 99 % of periods were on time;
    otherwise the machine is too loaded and the test is skipped with the numbers."""
    d = next_domain()
    r = cli(d, "run", "--scenario", str(EXAMPLE1), "--duration", "3", "--mode", "realtime",
            "--json")
    assert r.returncode == 3, r.stderr  # 3 s: the steady-state claim is not met yet (exit 3)
    got = json.loads(r.stdout)
    met = got["ros"]["deadline_met_pct"]
    assert got["ros"]["deadline_misses"] is not None
    if met < 99.0:
        pytest.skip(f"only {met:.2f} % of periods on time on this machine now")
    want = summary(simulate(load_scenario(EXAMPLE1), duration=3.0))
    assert not got["diverged"]
    for g, w in zip(got["axes"], want["axes"], strict=True):
        # same accuracy class: within 0.1 percentage points of the headless error
        assert g["steady_state_error_pct"] <= w["steady_state_error_pct"] + 0.1
        assert g["settling_time_s"] == pytest.approx(w["settling_time_s"], abs=0.1)
