"""Lockstep nodes over DDS against ``simulate``, over the schema's choices.

Each case groups several choices so that every law option, every controller type, the
sensor model, every plant-side fault and the effort limits run at least once through the two
node processes; the same cases run one choice at a time, compiled against interpreted, in
test_kernel.py. The recorded ground truth and the final estimates must equal the headless
run's to 1e-12.
"""

from __future__ import annotations

import json
import subprocess
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import numpy as np
import pytest

from ros_helpers import DDS_TIMING, EXAMPLE1, cli, next_domain
from sliding_force.bag.suite import load_run
from sliding_force.core.scenario import load_scenario, read_yaml
from sliding_force.core.simulation import COLUMNS, SimResult, simulate, summary

pytestmark = DDS_TIMING
RTOL = 1e-12
DURATION = 0.6

REAL_SENSOR = EXAMPLE1.parent / "example1_real_sensor.yaml"
CASES = {
    "real_sensor": {},  # the observer, predictor and filtered estimator; one sample of delay
    "law_options": {
        "controller": {"switching": "sign", "bound": "paper", "absorption": "paper",
                       "force_rate_cutoff_hz": 200.0},
        "estimator": {"structure": "symmetric"},
        "sensor": {"noise_std": 0.002, "bias": [0.01, -0.01], "quantum": 0.001},
        "safety": {"max_effort": [40.0, 40.0], "max_effort_rate": [0.5, 0.5]},
    },
    "faults_sliding": {
        "controller": {"absorption": "off"},
        "fault": {"noise_start": 0.1, "noise_std": 0.01, "noise_duration": 0.05,
                  "stiffness_step_time": 0.3, "stiffness_step_factor": 2.0},
    },
    "pi_dropout": {
        "controller": {"type": "pi"},
        "simulation": {"actuation_delay_periods": 1},
        "fault": {"dropout_start": 0.2, "dropout_duration": 0.03},
    },
    "admittance_delays": {
        "controller": {"type": "admittance"},
        "sensor": {"delay_periods": 1},
        "fault": {"delay_start": 0.2, "delay_duration": 0.1, "delay_periods": 2},
    },
}


def _scenario_file(tmp_path: Path, name: str) -> Path:
    base = REAL_SENSOR if name == "real_sensor" else EXAMPLE1
    doc = read_yaml(base.read_text())
    doc.pop("claims", None)
    for section, values in CASES[name].items():
        doc.setdefault(section, {}).update(values)
    path = tmp_path / f"{name}.yaml"
    path.write_text(json.dumps(doc))  # JSON is YAML
    return path


def _run_case(tmp: Path, name: str) -> tuple[Path, Path, subprocess.CompletedProcess]:
    """One case's `run --record`: (scenario file, bag, process)."""
    path, bag = _scenario_file(tmp, name), tmp / "bag"
    return path, bag, cli(next_domain(), "run", "--scenario", str(path), "--mode", "lockstep",
                          "--duration", str(DURATION), "--record", str(bag), "--json",
                          timeout=180)


@pytest.fixture(scope="module")
def runs(tmp_path_factory) -> dict[str, tuple[Path, Path, subprocess.CompletedProcess]]:
    """Every case's run, two at a time: each is deterministic lockstep, so running beside
    another changes its wall time only. A test takes its case out, so a rerun runs anew."""
    with ThreadPoolExecutor(2) as pool:
        return dict(zip(CASES, pool.map(
            lambda name: _run_case(tmp_path_factory.mktemp(name), name), CASES), strict=True))


@pytest.mark.parametrize("name", list(CASES))
def test_lockstep_equals_simulate(runs, tmp_path, name):
    """The recorded ground truth (true force, deformation: every sample, whatever the faults
    suppressed) and the controller's final estimates equal the headless run's."""
    path, bag, r = runs.pop(name, None) or _run_case(tmp_path, name)
    assert r.returncode in (0, 3), r.stderr   # 3: 0.6 s is too short for the claims
    rows, _ = load_run(bag)
    # every message the nodes say they published arrived (lockstep is reliable): the
    # sensor's pairs (fewer under a dropout or a sensor delay), the ground truth of every
    # sample, the controller's state of every sample it ran
    ros = json.loads(r.stdout)["ros"]
    pub = ros["published"]
    assert ros["undelivered"] == {}, (name, ros["undelivered"])
    assert pub["/joint_states"] == pub["/ft_sensor/wrench"] == ros["received"]["js"], pub
    assert pub["/plant_sim/ground_truth/wrench"] == rows.shape[0], pub
    assert (pub["/sliding_force_controller/state/stiffness_estimate"]
            == ros["controller"]["samples"] == ros["received"]["Khat"]), (pub, ros)
    want = simulate(load_scenario(path), duration=DURATION)
    # the desired force the controller published is the profile at each sample it ran
    # (not its prediction lead); the samples it did not run (a dropout, the last under a
    # delay) have none
    fd = [COLUMNS.index("Fd_x"), COLUMNS.index("Fd_y")]
    asked = np.isfinite(rows[:, fd[0]])
    np.testing.assert_array_equal(rows[asked][:, fd], want.data[asked][:, fd], err_msg=name)
    # the metrics run streams as it goes equal those of the headless series, judged on the
    # same desired force
    seen = want.data.copy()
    seen[~asked, fd[0]:fd[1] + 1] = np.nan
    got, ref = json.loads(r.stdout), summary(SimResult(want.scenario, seen))
    for g, w in zip(got["axes"], ref["axes"], strict=True):
        for key in ("steady_state_error_pct", "chattering_pp_N", "overshoot_pct",
                    "desired_N", "tracking_rms_N", "tracking_max_N"):
            if w[key] is None:  # 0.6 s: the ramp still moves, no set-point metric yet
                assert g[key] is None, (name, key, g[key])
            else:
                assert g[key] == pytest.approx(w[key], rel=RTOL, abs=1e-12), (name, key)
    assert not want.diverged and rows.shape == want.data.shape
    # the normal end is no fault, sensor delay or not: the controller never went safe
    assert got["ros"]["controller"]["safe_events"] == 0, (name, got["ros"]["controller"])
    for col in ("F_x", "F_y", "xe_x", "xe_y", "dxe_x", "dxe_y"):
        i = COLUMNS.index(col)
        np.testing.assert_allclose(rows[:, i], want.data[:, i], rtol=RTOL, atol=1e-12,
                                   err_msg=f"{name}: {col}")
    if want.scenario.controller_type == "sliding":
        for col in ("Khat_11", "Khat_12", "Khat_22", "Dk_11", "Dk_22"):
            i = COLUMNS.index(col)
            last = rows[np.isfinite(rows[:, i]), i][-1]  # an unanswered last sample has none
            assert last == pytest.approx(want.data[-1, i], rel=RTOL), (name, col)
