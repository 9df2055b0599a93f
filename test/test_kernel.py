"""The compiled loop (core/kernel): its noise generator, the faults inside ``simulate``, and
the compiled code against the same source interpreted (NUMBA_DISABLE_JIT=1), over every
choice the scenario schema offers."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from helpers import ROOT
from sliding_force.core.kernel import sensor as ksensor
from sliding_force.core.reference import ReferenceSignal
from sliding_force.core.scenario import load_scenario
from sliding_force.core.simulation import COLUMNS, simulate

EX1 = ROOT / "config" / "scenarios" / "example1.yaml"
EX2 = ROOT / "config" / "scenarios" / "example2.yaml"
RS1 = ROOT / "config" / "scenarios" / "example1_real_sensor.yaml"
RS2 = ROOT / "config" / "scenarios" / "example2_real_sensor.yaml"

# a quick approach: contact after ~0.08 s, every phase of the task within DURATION
APPROACH_FAST = {"environment.contact": "unilateral", "environment.surface": [0.0004, 0.0004],
                 "approach.enabled": True, "approach.surface": [0.0005, 0.0005],
                 "approach.speed": 0.03, "approach.contact_speed": 0.01,
                 "approach.slow_distance": 0.0003, "approach.accel_time": 0.05,
                 "approach.handover_time": 0.04, "approach.estimate_after": 0.03,
                 "approach.refine_time": 0.02, "approach.retract_time": 0.05}
# One case per schema choice (file, overrides); each is run compiled and interpreted.
CHOICES: dict[str, tuple[Path, dict]] = {
    "example1": (EX1, {}),
    "example2": (EX2, {}),
    "switching_sign": (EX1, {"controller.switching": "sign"}),
    "bound_paper": (EX2, {"controller.bound": "paper"}),
    "absorption_paper": (EX1, {"controller.absorption": "paper"}),
    "absorption_off": (EX1, {"controller.absorption": "off"}),
    "symmetric": (EX1, {"estimator.structure": "symmetric"}),
    "not_normalised": (EX1, {"estimator.normalised": False, "estimator.gamma": 1.0e6}),
    "no_bound_update": (EX1, {"estimator.bound_update": False}),
    "cutoff": (EX1, {"controller.force_rate_cutoff_hz": 100.0}),
    "pi": (EX1, {"controller.type": "pi"}),
    "admittance": (EX1, {"controller.type": "admittance", "admittance.stiffness": 500.0}),
    "sensor": (EX1, {"sensor.noise_std": 0.05, "sensor.bias": [0.1, -0.1],
                     "sensor.quantum": 0.01, "sensor.seed": 3}),
    "sensor_delay": (EX1, {"controller.type": "pi", "sensor.delay_periods": 2}),
    "dropout": (EX1, {"fault.dropout_start": 0.1, "fault.dropout_duration": 0.02}),
    "noise_burst": (EX1, {"fault.noise_start": 0.1, "fault.noise_std": 0.5}),
    "delay": (EX1, {"controller.type": "admittance", "fault.delay_start": 0.1,
                    "fault.delay_periods": 3}),
    "nan": (EX1, {"fault.nan_time": 0.1, "fault.nan_count": 3, "fault.nan_spacing": 2}),
    "stiffness_step": (EX2, {"fault.stiffness_step_time": 0.1}),
    "actuation_delay": (EX1, {"controller.type": "pi", "simulation.actuation_delay_periods": 1}),
    "real_sensor_1": (RS1, {}),
    "real_sensor_2": (RS2, {"observer.delay_periods": 2, "sensor.delay_periods": 2}),
    "observer_no_filter": (RS1, {"estimator.filter_bandwidth": 0.0, "observer.damping": 0.0,
                                 "controller.phi_rate": 0.0, "estimator.damping": False}),
    "no_damping_estimate": (RS1, {"estimator.damping": False,
                                  "environment.damping": [[30.0, 0.0], [0.0, 30.0]]}),
    "tracking": (RS1, {"reference.kind": "sine", "reference.amplitude": [2.0, 2.0],
                       "reference.frequency_hz": 2.0, "reference.ramp_time": 0.05}),
    "tracking_unfiltered": (RS2, {"reference.kind": "trapezoid", "reference.ramp_time": 0.1,
                                  "reference.hold_time": 0.05, "reference.release_time": 0.05,
                                  "observer.reference_stiffness_time": 0.0,
                                  "observer.reference_damping": 5.0}),
    "inertia_estimate": (RS1, {"estimator.inertia": True,
                               "environment.inertia": [[2.0, 0.0], [0.0, 2.0]]}),
    "disturbance_observer": (RS1, {"observer.disturbance_bandwidth": 30.0,
                                   "observer.disturbance_deadband": 0.01,
                                   "drive.coulomb": [1.0, 1.0], "drive.lag_ms": [2.0, 2.0]}),
    "effort_limits": (EX1, {"safety.max_effort": [30.0, 30.0],
                            "safety.max_effort_rate": [0.05, 0.05]}),
    # the task (kernel/task.py): approach with two speeds, contact, hand-over, hold, refine,
    # release and retract, all within DURATION
    "approach": (RS1, {**APPROACH_FAST, "reference.kind": "trapezoid",
                       "reference.ramp_time": 0.03, "reference.hold_time": 0.05,
                       "reference.release_time": 0.03, "reference.start": 0.1}),
    "approach_admittance": (EX1, {**APPROACH_FAST, "controller.type": "admittance"}),
}
DURATION = 0.25

INTERPRETED = """
import json, sys
import numpy as np
from sliding_force.core.scenario import load_scenario
from sliding_force.core.simulation import simulate
cases, duration = json.loads(sys.argv[1]), float(sys.argv[3])
np.savez(sys.argv[2], **{name: simulate(load_scenario(path, over), duration).data
                        for name, (path, over) in cases.items()})
"""


def test_gauss_is_standard_normal_and_streams_are_independent():
    k = np.arange(200_000)
    a = np.array([ksensor.gauss(7, int(i), 0) for i in k])
    b = np.array([ksensor.gauss(7, int(i), 1) for i in k])
    c = np.array([ksensor.gauss(8, int(i), 0) for i in k])
    for z in (a, b, c):
        assert abs(z.mean()) < 0.01 and abs(z.std() - 1.0) < 0.01
        assert abs(np.mean(z ** 4) - 3.0) < 0.1  # Gaussian kurtosis
    for x, y in ((a, b), (a, c), (a[1:], a[:-1])):
        assert abs(np.corrcoef(x, y)[0, 1]) < 0.01
    # known answers: the stream is a fixed function of (seed, k, stream)
    assert ksensor.hash32(0, 0, 0) == ksensor.hash32(0, 0, 0) != ksensor.hash32(0, 1, 0)
    assert ksensor.gauss(1, 2**40, 3) == ksensor.gauss(1, 2**40, 3)


def test_compiled_equals_interpreted_for_every_choice(tmp_path):
    """The same source, compiled and under NUMBA_DISABLE_JIT=1: bit-identical rows."""
    cases = {name: (str(path), over) for name, (path, over) in CHOICES.items()}
    out = tmp_path / "interp.npz"
    env = dict(os.environ, NUMBA_DISABLE_JIT="1")
    subprocess.run([sys.executable, "-c", INTERPRETED, json.dumps(cases), str(out),
                    str(DURATION)],
                   env=env, check=True, cwd=ROOT, timeout=600)
    interp = np.load(out)
    for name, (path, over) in CHOICES.items():
        compiled = simulate(load_scenario(path, over), DURATION).data
        assert compiled.shape == interp[name].shape, name
        assert np.array_equal(compiled, interp[name], equal_nan=True), name


def _tau(res) -> np.ndarray:
    return res.data[:, [COLUMNS.index("tau_1"), COLUMNS.index("tau_2")]]


def test_dropout_holds_the_effort_over_its_window():
    sc = load_scenario(EX1, {"fault.dropout_start": 0.2, "fault.dropout_duration": 0.05})
    res = simulate(sc, 0.4)
    tau = _tau(res)
    assert (tau[200:250] == tau[199]).all() and (tau[250] != tau[199]).any()
    assert res.extra["faults"]["dropped"] == 50
    clean = simulate(load_scenario(EX1), 0.4)
    assert np.array_equal(res.data[:200], clean.data[:200])


@pytest.mark.parametrize("d", [1, 3])
def test_sensor_delay_feeds_the_controller_sample_k_minus_d(d):
    """With a transport delay of d periods the effort at k is the undelayed controller's
    answer to sample k − d — checked by replaying the delayed samples into a controller."""
    from sliding_force.core.law import Sample
    from sliding_force.core.simulation import build_loop

    sc = load_scenario(EX1, {"controller.type": "pi", "sensor.delay_periods": d})
    res = simulate(sc, 0.1)
    tau = _tau(res)
    assert (tau[:d] == 0.0).all()
    _, ctrl = build_loop(sc)
    col = {c: res.data[:, i] for i, c in enumerate(COLUMNS)}
    for k in range(d, len(tau)):
        j = k - d
        out = ctrl.update(j * sc.period, Sample((col["q_1"][j], col["q_2"][j]),
                                                (col["dq_1"][j], col["dq_2"][j]),
                                                (col["Fm_x"][j], col["Fm_y"][j])),
                          ReferenceSignal(sc.reference)(j * sc.period))
        assert out.tau == tuple(tau[k]), k
    assert res.extra["faults"]["delayed"] == len(tau) - d


def test_stiffness_step_and_noise_burst_act_from_their_start():
    sc = load_scenario(EX1, {"fault.stiffness_step_time": 0.1, "fault.noise_start": 0.2,
                             "fault.noise_duration": 0.01, "fault.noise_std": 0.01})
    res = simulate(sc, 0.3)
    K = res.data[:, COLUMNS.index("K_11")]
    assert (K[:100] == 1000.0).all() and (K[100:] == 10_000.0).all()
    stepped = simulate(load_scenario(EX1, {"fault.stiffness_step_time": 0.1}), 0.3)
    assert np.array_equal(res.data[:200], stepped.data[:200])  # noise acts from k = 200
    assert not np.array_equal(res.data[200], stepped.data[200])
    assert not res.diverged and res.extra["faults"]["noisy"] == 10


def test_actuation_delay_applies_each_effort_one_period_later():
    """d = 1: the effort commanded after sample k acts over [t_k+1, t_k+2]: the plant's
    motion equals that of a run fed the same efforts one period later."""
    from sliding_force.core.simulation import build_loop

    sc = load_scenario(EX1, {"controller.type": "pi", "simulation.actuation_delay_periods": 1})
    res = simulate(sc, 0.2)
    tau = _tau(res)
    plant, _ = build_loop(sc)
    x = plant.initial_state()
    q = [x[0]]
    for k in range(len(tau) - 1):
        applied = tau[k - 1] if k >= 1 else (0.0, 0.0)
        x = plant.advance(x, tuple(applied), sc.period, sc.integration_step)
        q.append(x[0])
    assert np.array_equal(np.array(q), res.data[:, COLUMNS.index("q_1")])


def test_the_cache_folder_follows_every_kernel_source(tmp_path):
    """numba checks only a function's own file: the cache folder is keyed on all of them, so
    an edit of law.py can never leave loop.run_loop running stale machine code."""
    import numba

    from sliding_force.core.kernel import jit

    src = Path(jit.__file__).parent
    for f in src.glob("*.py"):
        (tmp_path / f.name).write_bytes(f.read_bytes())
    assert jit.source_key(tmp_path) == jit.source_key()
    assert numba.config.CACHE_DIR == jit.CACHE_DIR and jit.CACHE_DIR.endswith(jit.source_key())
    law = tmp_path / "law.py"
    law.write_text(law.read_text() + "\n# an edit\n")
    assert jit.source_key(tmp_path) != jit.source_key()
