"""Headless runs as suite bags: independent readers, the plot and bag commands, bad bags."""

import math
import shutil
import time
from pathlib import Path

import numpy as np
import pytest
import yaml
from PIL import Image

from helpers import ROOT, SCENARIOS
from sliding_force.bag import BagError
from sliding_force.bag.headless import write_result_bag
from sliding_force.bag.suite import load_run
from sliding_force.cli import outputs
from sliding_force.cli.main import main as cli
from sliding_force.core.arm import Arm
from sliding_force.core.scenario import load_scenario
from sliding_force.core.simulation import COLUMNS, SimResult, simulate, summary

FIXTURE = ROOT / "test" / "fixtures" / "example1_short"
PANELS = ("Desired and achieved force along x", "Velocity of the environment along y",
          "Stiffness uncertainty bound $D_k$", "Estimated stiffness $\\hat K_e$ diagonal",
          "Sliding variable along x")


@pytest.fixture(scope="module")
def run_and_bag(tmp_path_factory: pytest.TempPathFactory) -> tuple[SimResult, Path]:
    r = simulate(load_scenario(SCENARIOS / "example1.yaml"), duration=0.5)
    path = tmp_path_factory.mktemp("bags") / "ex1"
    write_result_bag(r, path)
    return r, path


def test_bag_round_trip_rebuilds_every_column_and_the_metrics(run_and_bag) -> None:
    r, path = run_and_bag
    data, scenario = load_run(path)
    assert data.shape == r.data.shape
    assert np.allclose(data[:, 0], r.data[:, 0], rtol=0, atol=1e-9)  # stamps are integer ns
    assert np.array_equal(data[:, 1:], r.data[:, 1:])
    assert scenario is not None and scenario.values == r.scenario.values
    assert summary(SimResult(scenario, data))["axes"] == summary(r)["axes"]


def test_rosbags_reads_the_headless_bag_with_the_published_values(run_and_bag) -> None:
    from rosbags.rosbag2 import Reader
    from rosbags.typesys import Stores, get_typestore

    r, path = run_and_bag
    store = get_typestore(Stores.ROS2_JAZZY)
    forces = []
    with Reader(path) as reader:
        conns = [c for c in reader.connections if c.topic == "/plant_sim/ground_truth/wrench"]
        for conn, _, raw in reader.messages(connections=conns):
            forces.append(store.deserialize_cdr(raw, conn.msgtype).wrench.force.x)
        counts = {c.topic: c.msgcount for c in reader.connections}
    assert forces == pytest.approx(list(r.col("F_x")), rel=0, abs=0)
    assert counts["/joint_states"] == len(r.data)
    assert counts["/sliding_force/scenario"] == 1
    # what viewers read: markers at the plant's default viz.rate (every 33rd of 501 samples)
    # and the URDF, decoded by the independent reader; when the run was made, as metadata
    assert counts["/plant_sim/markers"] == 16 and counts["/robot_description"] == 1
    with Reader(path) as reader:
        conns = [c for c in reader.connections if c.topic == "/plant_sim/markers"]
        last = [store.deserialize_cdr(raw, c.msgtype) for c, _, raw in
                reader.messages(connections=conns)][-1]
    end = next(m for m in last.markers if m.ns == "end_effector").pose.position
    q = (r.col("q_1")[495], r.col("q_2")[495])
    assert (end.x, end.y) == pytest.approx(Arm(r.scenario.arm).fk(q), abs=1e-12)
    custom = yaml.safe_load((path / "metadata.yaml").read_text())[
        "rosbag2_bagfile_information"]["custom_data"]
    assert abs(int(custom["sliding_force.wall_clock_ns"]) - time.time_ns()) < 3600e9


def test_plot_writes_the_paper_panels_from_the_committed_fixture(tmp_path: Path, capsys) -> None:
    """The fixture is a 0.3 s recording of a 10 s scenario that does not state its outcome:
    the figure is drawn, the data are flagged incomplete and no claim is met (exit 3)."""
    out = tmp_path / "fig.png"
    assert cli(["plot", str(FIXTURE), "-o", str(out)]) == 3
    img = Image.open(out)
    assert img.size[0] > 800 and img.size[1] > 800
    description = img.info["Description"]
    for title in PANELS:
        assert title in description
    captured = capsys.readouterr()
    text = captured.out
    assert "steady-state error" in text and f"figure: {out}" in text
    assert "INCOMPLETE DATA" in text and " met" not in text
    assert "the samples end at t = 0.3 s, before the scenario's 10 s" in captured.err


def test_plot_animate_writes_a_gif_of_the_arm_and_refuses_what_is_not_ours(
        tmp_path: Path, capsys) -> None:
    """--animate draws the fixture's 0.3 s at 20 frames per model second (7 frames), marks
    the GIF as ours (so --force may replace it), and refuses a foreign file or a non-GIF."""
    gif, fig = tmp_path / "arm.gif", tmp_path / "fig.png"
    assert cli(["plot", str(FIXTURE), "-o", str(fig), "--animate", str(gif)]) == 3
    img = Image.open(gif)
    assert img.n_frames == 7 and b"sliding_force" in img.info["comment"]
    assert "animation: " in capsys.readouterr().err
    assert cli(["plot", str(FIXTURE), "-o", str(fig), "--animate", str(gif)]) == 2  # no --force
    assert outputs.is_ours(gif)  # so --force replaces it
    foreign = tmp_path / "holiday.gif"
    foreign.write_bytes(b"GIF89a not ours")
    assert cli(["plot", str(FIXTURE), "-o", str(fig), "--force",
                "--animate", str(foreign)]) == 2
    assert foreign.read_bytes() == b"GIF89a not ours"
    assert cli(["plot", str(FIXTURE), "-o", str(fig), "--force",
                "--animate", str(tmp_path / "a.mp4")]) == 2
    err = capsys.readouterr().err
    assert "holiday.gif exists and is not a sliding_force output" in err
    assert "the animation is a GIF" in err and "Traceback" not in err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["arm.gif", "fig.png", "holiday.gif"]


def test_bag_info_lists_topics_and_counts(capsys) -> None:
    assert cli(["bag", "info", str(FIXTURE)]) == 0
    text = capsys.readouterr().out
    assert "Storage id:        mcap" in text
    assert "Topic: /joint_states | Type: sensor_msgs/msg/JointState | Count: 301" in text


@pytest.mark.parametrize("damage, message", [
    (lambda p: (p / "example1_short_0.mcap").write_bytes(b"not an mcap at all"), "example1_short"),
    (lambda p: (p / "example1_short_0.mcap").write_bytes(
        (FIXTURE / "example1_short_0.mcap").read_bytes()[:2000]), "truncated"),
    (lambda p: shutil.rmtree(p), "no such file"),
])
def test_bad_bags_get_a_message_naming_the_file(tmp_path: Path, capsys, damage, message) -> None:
    bag = tmp_path / "example1_short"
    shutil.copytree(FIXTURE, bag)
    damage(bag)
    assert cli(["plot", str(bag)]) == 2
    err = capsys.readouterr().err
    assert str(bag) in err and message in err
    assert "Traceback" not in err
    with pytest.raises(BagError):
        load_run(bag)


def test_nan_columns_for_topics_missing_from_the_bag(tmp_path: Path) -> None:
    """A bag recorded without the controller's state still plots the forces."""
    from sliding_force.bag import BagWriter, read_messages

    keep = ("/joint_states", "/ft_sensor/wrench", "/effort_controller/commands")
    with BagWriter(tmp_path / "partial") as w:
        for t in keep:
            w.add_topic(t, {"/joint_states": "sensor_msgs/msg/JointState",
                            "/ft_sensor/wrench": "geometry_msgs/msg/WrenchStamped"}.get(
                                t, "std_msgs/msg/Float64MultiArray"))
        for m in read_messages(FIXTURE, topics=list(keep), decode=False):
            w.write(m.topic, m.data, m.log_time_ns)
    data, scenario = load_run(tmp_path / "partial")
    assert scenario is None
    assert not np.isnan(data[:, COLUMNS.index("F_x")]).any()  # from the sensor topic
    assert math.isnan(data[5, COLUMNS.index("Khat_11")])
