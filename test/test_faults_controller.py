"""The controller under faults, with a real node and a scripted sensor over DDS:
sensor dropout (150 ms) → safe effort within the watchdog time and a smooth return; NaN and
impossible wrenches never reach the actuators; /diagnostics says what happened."""

from __future__ import annotations

import json
import math
import signal
import subprocess
import sys

import pytest

from ros_helpers import DDS_TIMING, ROOT, next_domain, ros_env

pytestmark = DDS_TIMING

FEED = ROOT / "test" / "tools" / "sensor_feed.py"
PARAMS = ROOT / "config" / "example1.yaml"


def _run_feed(*feed_args: str) -> dict:
    domain = next_domain()
    env = ros_env(domain)
    ctrl = subprocess.Popen(
        [sys.executable, "-m", "sliding_force.nodes.controller_node", "--ros-args",
         "--params-file", str(PARAMS), "-p", "mode:=realtime"],
        env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, cwd=ROOT)
    try:
        feed = subprocess.run([sys.executable, str(FEED), *feed_args], env=env,
                              capture_output=True, text=True, timeout=90, cwd=ROOT)
    finally:
        ctrl.send_signal(signal.SIGINT)
        _, err = ctrl.communicate(timeout=20)
    assert feed.returncode == 0, feed.stderr
    out = json.loads(feed.stdout)
    out["controller_log"] = err
    return out


@pytest.fixture(scope="module")
def dropout() -> dict:
    return _run_feed("--samples", "600", "--gap-at", "300", "--gap-ms", "150")


def test_dropout_sends_the_safe_effort_within_the_watchdog_time(dropout: dict) -> None:
    eff, marks = dropout["efforts"], dropout["marks"]
    g0, g1 = marks["gap_start"], marks["gap_end"]
    during = [e for e in eff if g0 < e[0] < g1]
    assert during, "nothing was sent while the sensor was silent"
    # timeout 20 periods + hold 10 ms, then a 20 ms decay: at 130 ms it is below 1 %
    last_real = [e for e in eff if e[0] <= g0][-1]
    late = [e for e in during if e[0] > g0 + 0.13]
    assert late and max(abs(late[-1][1]), abs(late[-1][2])) < 0.05 * max(
        abs(last_real[1]), abs(last_real[2]), 1e-9)
    levels = [(d[0], d[1]) for d in dropout["diagnostics"]]
    assert any(lv == 2 and g0 < t < g1 + 0.01 for t, lv in levels), levels
    assert any(lv == 0 and t > g1 for t, lv in levels), "diagnostics never went back to OK"
    assert "going safe" in dropout["controller_log"]
    assert "resuming" in dropout["controller_log"]


def test_dropout_recovery_has_no_jump(dropout: dict) -> None:
    eff, marks = dropout["efforts"], dropout["marks"]
    after = [e for e in eff if marks["gap_end"] < e[0] < marks["end"]]
    assert len(after) > 100
    steady = max(max(abs(e[1]), abs(e[2])) for e in after)
    steps = [max(abs(a[1] - b[1]), abs(a[2] - b[2])) for a, b in zip(after, after[1:],
                                                                      strict=False)]
    # blended over safety.blend_time = 50 ms: about steady/50 per period, never a jump
    assert max(steps) < 0.1 * steady + 1e-6


def test_nan_and_impossible_wrenches_never_reach_the_actuators() -> None:
    out = _run_feed("--samples", "400", "--nan-at", "150", "--huge-at", "250")
    values = [v for e in out["efforts"] for v in e[1:]]
    assert values and all(math.isfinite(v) for v in values)
    assert all(abs(v) < 1e3 for v in values)
    # one status per node, named by its fully qualified name (two suites stay apart)
    assert {(d[4], d[5]) for d in out["diagnostics"]} == {
        ("/sliding_force_controller: safety", "/sliding_force_controller")}
    dropped = [int(d[3]["dropped_samples"]) for d in out["diagnostics"]]
    assert dropped and max(dropped) >= 2
    assert "sample dropped: non-finite force" in out["controller_log"]
