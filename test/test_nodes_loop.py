"""Both nodes as processes over DDS: the loop closes, lockstep equals `simulate`, realtime
is paced by the wall clock and accounts for every period."""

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
    # K̂_e's error over the last second: the run's last sample has no estimate, and the true
    # K_e is not on the topics it reads (it comes from the scenario)
    for key in ("stiffness_error_mean_pct", "stiffness_error_max_pct"):
        assert got[key] is not None and got[key] == pytest.approx(want[key], rel=1e-9), key
    assert got["ros"]["mode"] == "lockstep" and got["ros"]["incomplete_samples"] == 0


def test_realtime_run_is_paced_by_the_wall_clock_and_counts_its_deadlines(tmp_path):
    """Example 1 at 1 kHz wall clock, with the PI baseline (it stays bounded through the
    deadline misses of a loaded box). What holds on any box: the run ends, the model
    stays bounded, the plant is paced by the wall clock (never faster than real time) and
    every period is counted as on time or missed. Whether realtime meets the headless
    accuracy depends on the box's load: bench/realtime_runs.py measures it (its
    ``sse_minus_headless``), docs/benchmarks_earlier.md ("Realtime runs in a row")."""
    scenario = tmp_path / "pi.yaml"
    scenario.write_text(EXAMPLE1.read_text().replace("controller:\n",
                                                     "controller:\n  type: pi\n", 1))
    r = cli(next_domain(), "run", "--scenario", str(scenario), "--duration", "2",
            "--mode", "realtime", "--json")
    assert r.returncode == 3, r.stderr  # 2 s are too short for example 1's claims
    assert "loop closed (realtime)" in r.stderr
    # example 1 declares no actuation delay: the plant says once what a late effort means
    assert r.stderr.count("declares no actuation delay") == 1, r.stderr
    got = json.loads(r.stdout)
    ros = got["ros"]
    assert (ros["mode"], ros["layout"], ros["deadline_periods"]) == ("realtime", "processes", 1)
    assert not got["diverged"], got["divergence_reason"]
    # the environment's oscillation is measured in realtime too (it read None without --record)
    assert all(a["velocity_pp_mps"] is not None for a in got["environment_oscillation"]), got
    assert ros["realtime_factor"] <= 1.01, ros  # lockstep runs ~5x faster on an idle box
    misses = ros["deadline_misses"]
    assert isinstance(misses, int) and 0 <= misses <= 2000, misses
    assert ros["deadline_met_pct"] == pytest.approx(100.0 * (1.0 - misses / 2000), abs=1e-9)
    assert ros["unnamed_efforts"] == 0  # every effort named its sample across DDS
    # the plant's joint states are read at their offsets, whatever their padding holds
    assert ros["controller"]["joint_states_decoded_in_full"] == 0
