"""What a ROS user expects, with real processes: namespaces and remaps move every topic, a
best-effort sensor connects, a run ends by itself without an ERROR, the controller is idle
before the first sample, and a bad parameter at start is one FATAL line."""

from __future__ import annotations

import json
import re
import subprocess
import sys
import time
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest

from ros_helpers import DDS_TIMING, EXAMPLE1, ROOT, next_domain, ros_env, start_cli, wait_for_line
from sliding_force.bag import read_messages
from sliding_force.core.arm import Arm
from sliding_force.core.scenario import build_scenario, load_scenario
from sliding_force.core.simulation import simulate, summary
from sliding_force.nodes.export import params_yaml

pytestmark = DDS_TIMING

PARAMS = ROOT / "config" / "example1.yaml"
NODES = {"plant_sim": "sliding_force.nodes.plant_node",
         "sliding_force_controller": "sliding_force.nodes.controller_node"}


def _node(name: str, domain: int, *ros_args: str) -> subprocess.Popen:
    return subprocess.Popen([sys.executable, "-m", NODES[name], "--ros-args", *ros_args],
                            env=ros_env(domain), stdout=subprocess.PIPE,
                            stderr=subprocess.STDOUT, text=True, cwd=ROOT,
                            start_new_session=True)


def _stop(proc: subprocess.Popen) -> str:
    if proc.poll() is None:
        proc.send_signal(2)
    try:
        out, _ = proc.communicate(timeout=20)
    except subprocess.TimeoutExpired:
        proc.kill()
        out, _ = proc.communicate()
    return out


def test_two_namespaced_lockstep_suites_share_a_domain_without_cross_talk(tmp_path: Path):
    """Side by side in one domain; arm1 records with `run --record`, arm2 is recorded by
    `sliding-force record` (adaptive QoS): both keep every lockstep sample."""
    d = next_domain()
    probe = subprocess.Popen([sys.executable, str(ROOT / "test" / "tools" / "topics.py")],
                             env=ros_env(d), stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                             text=True, cwd=ROOT)
    rec = start_cli(d, "record", str(tmp_path / "arm2"), "--topics", "/arm2/joint_states",
                    "/arm2/effort_controller/commands")
    runs: dict[str, subprocess.Popen] = {}
    try:
        wait_for_line(probe.stderr, "watching", 30)
        runs = {ns: start_cli(d, "run", "--scenario", str(EXAMPLE1), "--duration", "1.0",
                              "--mode", "lockstep", "--namespace", ns, "--json",
                              *(("--record", str(tmp_path / "arm1")) if ns == "arm1" else ()))
                for ns in ("arm1", "arm2")}
        results = {ns: run.communicate(timeout=120) for ns, run in runs.items()}
        for p in (probe, rec):
            p.send_signal(2)
        topics = json.loads(probe.communicate(timeout=20)[0])
        rec.communicate(timeout=20)
    finally:
        for p in (probe, rec, *runs.values()):
            if p.poll() is None:
                p.kill()
    for ns in runs:
        for rel in ("joint_states", "ft_sensor/wrench", "effort_controller/commands",
                    "clock", "plant_sim/done"):
            assert f"/{ns}/{rel}" in topics, (rel, sorted(topics))
    # nothing of either suite in the root namespace: /clock is remapped, data is relative
    assert not [t for t in topics if t.count("/") == 1 and topics[t]
                and t not in ("/rosout", "/parameter_events", "/diagnostics")], topics
    want = summary(simulate(load_scenario(EXAMPLE1), duration=1.0))
    for ns, run in runs.items():
        out, err = results[ns]
        assert run.returncode == 3, err  # 1 s is too short for example 1's claims (exit 3)
        got = json.loads(out)
        assert got["ros"]["incomplete_samples"] == 0
        # each monitor saw its own suite only: one message per sample (+ the idle zero effort)
        assert got["ros"]["received"]["F"] == 1001 and got["ros"]["received"]["tau"] <= 1002
        for g, w in zip(got["axes"], want["axes"], strict=True):
            for key in ("steady_state_error_pct", "tracking_rms_N", "chattering_pp_N"):
                if w[key] is None:  # 1 s: the 1 s ramp still moves, no set-point metric yet
                    assert g[key] is None, (ns, key, g[key])
                else:
                    assert g[key] == pytest.approx(w[key], rel=1e-12), (ns, key)
    for ns in runs:
        counts: dict[str, int] = {}
        for m in read_messages(tmp_path / ns, decode=False):
            counts[m.topic] = counts.get(m.topic, 0) + 1
        assert counts[f"/{ns}/joint_states"] == 1001, counts
        assert counts[f"/{ns}/effort_controller/commands"] >= 1001, counts
    _check_markers(tmp_path / "arm1", "/arm1")


def _check_markers(bag: Path, ns: str) -> None:
    """The recorded ~/markers put the end point where forward kinematics of the joint state
    of the same stamp does, at viz.rate (30 Hz: every 33rd sample), with the desired-force
    arrow once the controller's F_d arrived; robot_description is the scenario's URDF."""
    arm = Arm(load_scenario(EXAMPLE1).arm)
    q = {}
    markers = []
    for m in read_messages(bag, topics=[f"{ns}/joint_states", f"{ns}/plant_sim/markers",
                                        f"{ns}/robot_description"]):
        if m.topic.endswith("joint_states"):
            st = m.message.header.stamp
            q[(st.sec, st.nanosec)] = tuple(m.message.position)
        elif m.topic.endswith("markers"):
            markers.append(m.message)
        else:
            urdf = ET.fromstring(m.message.data)
    assert len(markers) == 31  # samples 0, 33, ..., 990 of 1001
    for arr in markers:
        by_ns = {mk.ns: mk for mk in arr.markers}
        end = by_ns["end_effector"]
        assert end.header.frame_id == "world"
        st = end.header.stamp
        want = arm.fk(q[(st.sec, st.nanosec)])
        assert (end.pose.position.x, end.pose.position.y) == pytest.approx(want, abs=1e-12)
        assert by_ns["links"].points[-1].x == end.pose.position.x
    assert {mk.ns for mk in markers[-1].markers} >= {"force", "sensor_spring", "environment"}
    fd = next(mk for mk in markers[-1].markers if mk.ns == "desired_force")
    assert fd.action == fd.ADD and fd.points[1].x > fd.points[0].x  # F_d > 0 drawn
    assert [j.get("name") for j in urdf.iter("joint") if j.get("type") == "continuous"] == [
        "joint1", "joint2"]


def test_a_best_effort_sensor_closes_the_loop_with_the_controller():
    d = next_domain()
    ctrl = _node("sliding_force_controller", d, "--params-file", str(PARAMS),
                 "-p", "mode:=realtime")
    try:
        feed = subprocess.run([sys.executable, str(ROOT / "test" / "tools" / "sensor_feed.py"),
                               "--samples", "400", "--best-effort"], env=ros_env(d),
                              capture_output=True, text=True, timeout=90, cwd=ROOT)
    finally:
        log = _stop(ctrl)
    assert feed.returncode == 0, feed.stderr
    efforts = json.loads(feed.stdout)["efforts"]
    # one effort per sample (best effort on loopback may drop a few), all finite, not zero
    assert len(efforts) >= 360, (len(efforts), log)
    assert any(abs(e[1]) > 1e-6 for e in efforts)
    assert "incompatible QoS" not in log + feed.stderr


@pytest.mark.parametrize("mode, law", [("lockstep", "sliding"), ("realtime", "pi")])
def test_a_run_ends_by_itself_without_an_error(mode: str, law: str, tmp_path: Path):
    """plant + controller as `ros2 launch` starts them (exit_when_plant_done): the plant
    finishes, the controller goes idle with one zero effort and exits 0, no ERROR line.
    (Realtime with the PI baseline, which tolerates the deadline misses of a loaded box.)"""
    d = next_domain()
    sc = load_scenario(EXAMPLE1)
    sc = build_scenario(dict(sc.values, **{"simulation.duration": 0.5,
                                           "controller.type": law}), sc.name)
    pfile = tmp_path / "p.yaml"
    pfile.write_text(params_yaml(sc, node_values={"mode": mode}))
    ctrl = _node("sliding_force_controller", d, "--params-file", str(pfile),
                 "-p", "exit_when_plant_done:=true")
    plant = _node("plant_sim", d, "--params-file", str(pfile))
    try:
        plant_out, _ = plant.communicate(timeout=60)
        ctrl_out, _ = ctrl.communicate(timeout=20)
    finally:
        for p in (plant, ctrl):
            if p.poll() is None:
                p.kill()
    assert (plant.returncode, ctrl.returncode) == (0, 0), plant_out + ctrl_out
    idle = re.search(r"\[INFO\] .*the plant finished after sample 500: idle", ctrl_out)
    assert idle, ctrl_out
    # realtime on a loaded 2-core box may stall 20 ms mid-run (the watchdog acts, as it
    # should); the end of the run itself is never an error
    checked = plant_out + (ctrl_out if mode == "lockstep" else ctrl_out[idle.start():])
    assert "[ERROR]" not in checked, checked
    assert "]: summary: {" in ctrl_out and "]: summary: {" in plant_out  # logged, not printed


def _cpu_seconds(pid: int) -> float:
    fields = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / 100.0  # utime + stime, clock ticks


def test_controller_is_idle_before_the_first_sample():
    d = next_domain()
    ctrl = _node("sliding_force_controller", d, "--params-file", str(PARAMS),
                 "-p", "mode:=realtime")
    try:
        wait_for_line(ctrl.stdout, "waiting for", 30)
        time.sleep(1.0)  # start-up (imports, DDS discovery) is not idle time
        c0, t0 = _cpu_seconds(ctrl.pid), time.monotonic()
        time.sleep(3.0)
        share = (_cpu_seconds(ctrl.pid) - c0) / (time.monotonic() - t0)
    finally:
        _stop(ctrl)
    assert share < 0.01, f"{share * 100:.2f} % of a core while waiting"


@pytest.mark.parametrize("how, needle", [
    (("-p", "controller.delta:=-1.0"), "parameter controller.delta: -1.0 is out of range (> 0)"),
    (("-p", "controller.delta:=1"), "parameter controller.delta: expected double (> 0)"),
    (("-p", "safety.safe_mode:=slow"), "parameter safety.safe_mode: must be one of zero, "
                                      "hold_decay"),
    ("file", "parameter controller.delta: -1.0 is out of range (> 0)"),
])
def test_a_bad_parameter_at_start_is_one_fatal_line(how, needle, tmp_path):
    d = next_domain()
    if how == "file":
        bad = tmp_path / "bad.yaml"
        bad.write_text(PARAMS.read_text().replace("delta: 300.0", "delta: -1.0"))
        assert bad.read_text() != PARAMS.read_text()
        how = ("--params-file", str(bad))
    else:
        how = ("--params-file", str(PARAMS), *how)
    r = subprocess.run([sys.executable, "-m", NODES["sliding_force_controller"], "--ros-args",
                        *how], env=ros_env(d), capture_output=True, text=True, timeout=60,
                       cwd=ROOT)
    out = r.stdout + r.stderr
    assert r.returncode == 1, out
    fatal = [ln for ln in out.splitlines() if "[FATAL]" in ln]
    assert len(fatal) == 1 and needle in fatal[0], out
    assert "Traceback" not in out


def test_ctrl_c_is_quiet_at_any_moment(tmp_path: Path):
    """Ctrl-C while a node still imports (rclpy, numpy, the kernel: a KeyboardInterrupt
    traceback and rc 254 before), and Ctrl-C of a whole realtime suite at once, as a
    terminal or `ros2 launch` delivers it: every process exits 0 without a traceback, and the
    controller, whose plant stops in the same instant, sends no safe effort."""
    import signal

    d = next_domain()
    early = subprocess.Popen([sys.executable, "-m", "sliding_force.nodes.entry", "plant_sim"],
                             env=ros_env(d), stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                             text=True, cwd=ROOT)
    maps = Path(f"/proc/{early.pid}/maps")
    deadline = time.monotonic() + 30
    while "numba" not in maps.read_text() and time.monotonic() < deadline:
        time.sleep(0.005)  # until it is importing the kernel's numba (the window)
    early.send_signal(signal.SIGINT)
    out, _ = early.communicate(timeout=20)
    assert early.returncode == 0 and "Traceback" not in out, out
    assert "mode=" not in out, out  # interrupted before the node was up
    sc = load_scenario(EXAMPLE1)
    sc = build_scenario(dict(sc.values, **{"simulation.duration": 60.0,
                                           "controller.type": "pi"}), sc.name)
    pfile = tmp_path / "p.yaml"
    pfile.write_text(params_yaml(sc, node_values={"mode": "realtime"}))
    ctrl = _node("sliding_force_controller", d, "--params-file", str(pfile))
    plant = _node("plant_sim", d, "--params-file", str(pfile))
    try:
        wait_for_line(plant.stdout, "loop closed", 60)
        time.sleep(1.0)
        t_sig = time.time()
        for p in (plant, ctrl):  # one Ctrl-C for the whole suite
            p.send_signal(signal.SIGINT)
        plant_out = plant.communicate(timeout=20)[0]
        ctrl_out = ctrl.communicate(timeout=20)[0]
    finally:
        for p in (plant, ctrl):
            if p.poll() is None:
                p.kill()
    assert (plant.returncode, ctrl.returncode) == (0, 0), plant_out + ctrl_out
    assert "Traceback" not in plant_out + ctrl_out
    # (a loaded box may send it safe mid-run, which is right; not at the end)
    safe_at = [float(m[1]) for m in re.finditer(r"\[ERROR\] \[([0-9.]+)\].*going safe", ctrl_out)]
    assert all(t < t_sig for t in safe_at), ctrl_out
