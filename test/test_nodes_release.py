"""The task's release over DDS (issue 25): the two nodes of approach_real_sensor.yaml in
lockstep; once the controller logs the contact, `sliding-force release` calls its ~/release
(std_srvs/Trigger) and the task brings the force down and retracts; without an approach the
service refuses with the reason. The release's own behaviour sample by sample is tested
without DDS (test_contact_task.py)."""

from __future__ import annotations

from pathlib import Path

from ros_helpers import (
    DDS_TIMING,
    ROOT,
    cli,
    interrupt_all,
    next_domain,
    start_node,
    wait_for_line,
)
from sliding_force.core.scenario import load_scenario
from sliding_force.nodes.export import params_yaml

pytestmark = DDS_TIMING



def _suite(tmp_path: Path, scenario: str, duration: float):
    d = next_domain()
    sc = load_scenario(ROOT / "config" / "scenarios" / scenario,
                       {"simulation.duration": duration})
    pfile = tmp_path / "p.yaml"
    pfile.write_text(params_yaml(sc, node_values={"mode": "lockstep"}))
    procs = [start_node(name, pfile, d) for name in ("sliding_force_controller", "plant_sim")]
    return d, procs


def test_release_over_dds_brings_the_force_down_and_retracts(tmp_path: Path) -> None:
    d, (ctrl, plant) = _suite(tmp_path, "approach_real_sensor.yaml", 30.0)
    try:
        seen = wait_for_line(ctrl.stdout, "task: approach -> contact", 90)
        r = cli(d, "release")
        assert r.returncode == 0 and "release asked in phase contact" in r.stdout, r.stderr
        seen += wait_for_line(ctrl.stdout, "~/release: letting go", 30)
        seen += wait_for_line(ctrl.stdout, "task: contact -> retract", 60)
        again = "".join(seen)
        # the contact was located, the release came after it, and no loss was counted on
        # the way down (it would log contact -> approach)
        assert "surface located at" in again
        assert "contact -> approach" not in again, again
    finally:
        interrupt_all([plant, ctrl])


def test_release_without_an_approach_is_refused_with_the_reason(tmp_path: Path) -> None:
    d, (ctrl, plant) = _suite(tmp_path, "example1_real_sensor.yaml", 30.0)
    try:
        wait_for_line(ctrl.stdout, "waiting for", 60)
        r = cli(d, "release")
        assert r.returncode == 1, (r.stdout, r.stderr)
        assert "approach.enabled is false" in r.stdout + r.stderr
    finally:
        interrupt_all([plant, ctrl])
