"""What viewers get: the arm's URDF (robot_description) and the drawn scene follow the
scenario's arm and the one forward kinematics; the Foxglove layout names topics the bags and
live runs carry."""

from __future__ import annotations

import json
import math
import re
import time
import xml.etree.ElementTree as ET

import pytest

from ros_helpers import EXAMPLE1, ROOT
from sliding_force.bag.suite import DESCRIPTION_TOPIC, MARKERS_TOPIC, SUITE
from sliding_force.cli.monitor import EXTRA_RECORDED, TOPICS
from sliding_force.core.arm import Arm
from sliding_force.core.scenario import build_scenario, load_scenario, validate_values
from sliding_force.core.scene import block, drawn_surface, scene, spring
from sliding_force.core.urdf import arm_urdf


def _scenario(lengths, masses, model):
    sc = load_scenario(EXAMPLE1)
    values = dict(sc.values, **{"arm.lengths": lengths, "arm.masses": masses,
                                "arm.mass_model": model, "arm.joint_names": ["shoulder", "elbow"]})
    return build_scenario(validate_values(values, "test"), sc.name)  # validated, as parts need


def _urdf_fk(root: ET.Element, q: tuple[float, float]) -> tuple[float, float]:
    """The end_effector frame's origin, composing the URDF's planar joint origins."""
    joints = {j.find("child").get("link"): j for j in root.iter("joint")}
    chain, link = [], "end_effector"
    while link in joints:
        chain.append(joints[link])
        link = joints[link].find("parent").get("link")
    x = y = th = 0.0
    angles = iter(q)
    for j in reversed(chain):
        ox = float(j.find("origin").get("xyz").split()[0])
        x, y = x + ox * math.cos(th), y + ox * math.sin(th)
        if j.get("type") == "continuous":
            th += next(angles)
    return x, y


@pytest.mark.parametrize("lengths, masses, model", [
    ([1.0, 1.0], [10.0, 10.0], "point"), ([0.7, 0.4], [3.0, 1.5], "rod")])
def test_urdf_has_the_scenarios_links_masses_and_joint_names(lengths, masses, model):
    sc = _scenario(lengths, masses, model)
    root = ET.fromstring(arm_urdf(sc.arm, sc.values["arm.joint_names"]))
    moving = [j for j in root.iter("joint") if j.get("type") == "continuous"]
    assert [j.get("name") for j in moving] == ["shoulder", "elbow"]
    assert all(j.find("axis").get("xyz") == "0 0 1" for j in moving)
    links = {ln.get("name"): ln for ln in root.iter("link")}
    for i, name in enumerate(("link_1", "link_2")):
        cyl = links[name].find("visual/geometry/cylinder")
        assert float(cyl.get("length")) == lengths[i]
        assert float(links[name].find("inertial/mass").get("value")) == masses[i]
        com = float(links[name].find("inertial/origin").get("xyz").split()[0])
        assert com == (lengths[i] if model == "point" else lengths[i] / 2)
    arm = Arm(sc.arm)
    for q in ((0.0, math.pi / 2), (0.3, -1.1), (2.0, 0.5)):
        assert _urdf_fk(root, q) == pytest.approx(arm.fk(q), abs=1e-12)


def test_scene_is_the_forward_kinematics_and_magnifies_about_the_contact_point():
    arm = Arm(load_scenario(EXAMPLE1).arm)
    q, xe, F = (0.01, 1.56), (0.004, 0.003), (10.0, 9.0)
    true = scene(arm, q, xe, F)
    assert true.end == arm.fk(q) and true.elbow == pytest.approx((math.cos(0.01),
                                                                  math.sin(0.01)))
    assert true.surface == pytest.approx((arm.x0[0] + xe[0], arm.x0[1] + xe[1]))
    big = scene(arm, q, xe, F, deformation_scale=10.0)
    for a, b, c in zip(big.end, true.end, arm.x0, strict=True):
        assert a - c == pytest.approx(10.0 * (b - c))
    pts = spring(true.end, true.surface, 0.03)
    assert pts[0] == true.end and pts[-1] == true.surface and len(pts) == 13
    rest = block(true, 0.2, at_rest=True)
    mid = ((rest[0][0] + rest[3][0]) / 2, (rest[0][1] + rest[3][1]) / 2)
    assert mid == pytest.approx(arm.x0)  # the near face is centred on the contact point


def _named(layout: dict) -> set[str]:
    """The topics a Foxglove layout's panels show."""
    panels = layout["configById"]
    named = set(panels["3D!arm"]["topics"])
    for cfg in panels.values():
        for p in cfg.get("paths", ()):
            named.add(re.match(r"(/[^.]+)\.", p["value"])[1])
    return named


def test_the_foxglove_layout_names_topics_that_bags_and_live_runs_carry():
    layout = json.loads((ROOT / "config" / "foxglove" / "sliding_force.json").read_text())
    named = _named(layout)
    simulate_bag = {*SUITE, MARKERS_TOPIC, DESCRIPTION_TOPIC}
    recorded = {*TOPICS, *EXTRA_RECORDED}
    assert named <= simulate_bag and named <= recorded, named - (simulate_bag & recorded)
    assert {"/plant_sim/markers", "/ft_sensor/wrench",
            "/sliding_force_controller/state/desired_force"} <= named
    # the layout's panels are all placed
    placed = set(re.findall(r'"([^"]+![^"]+)"', json.dumps(layout["layout"])))
    assert placed == set(layout["configById"])


def test_the_live_view_advertises_every_channel_and_sends_a_subscribed_wrench():
    """`run --foxglove`'s server: a WebSocket client (Foxglove's protocol) receives the
    channel list with ros2msg schemas, subscribes to the wrench and gets its CDR bytes."""
    import struct

    from rclpy.serialization import serialize_message
    from websockets.sync.client import connect

    from sliding_force.cli.live_view import LiveView
    from sliding_force.cli.monitor import recorded_topics
    from sliding_force.messages import stamp_ns, wrench

    topics = recorded_topics("/arm1")
    view = LiveView(0, topics)  # port 0: any free one
    try:
        with connect(f"ws://127.0.0.1:{view.port}", open_timeout=10,
                     subprotocols=["foxglove.sdk.v1"]) as ws:
            channels = {}
            while len(channels) < len(topics):
                msg = json.loads(ws.recv(timeout=10))
                if msg["op"] == "advertise":
                    channels.update({c["topic"]: c for c in msg["channels"]})
            assert set(channels) == set(topics)
            ch = channels["/arm1/ft_sensor/wrench"]
            assert (ch["encoding"], ch["schemaName"], ch["schemaEncoding"]) == (
                "cdr", "geometry_msgs/msg/WrenchStamped", "ros2msg")
            assert "MSG: std_msgs/Header" in ch["schema"]
            ws.send(json.dumps({"op": "subscribe",
                                "subscriptions": [{"id": 7, "channelId": ch["id"]}]}))
            data = serialize_message(wrench(stamp_ns(5_000_000), "ft_sensor", (10.0, 9.5)))
            deadline = time.monotonic() + 10
            while time.monotonic() < deadline:
                view.write("/arm1/ft_sensor/wrench", data, 123)
                try:
                    frame = ws.recv(timeout=0.2)
                except TimeoutError:
                    continue
                if isinstance(frame, bytes):
                    break
                time.sleep(0.05)
            op, sub, log_time = struct.unpack_from("<BIQ", frame)
            assert (op, sub, log_time, frame[13:]) == (1, 7, 123, data)
    finally:
        view.close()


def test_a_late_client_gets_the_robot_description_and_the_layout_follows_the_namespace():
    """robot_description is latched on ROS: a Foxglove client that subscribes after it was
    sent still gets it. The layout `run --namespace arm1 --foxglove` writes names /arm1/...
    for every topic the shipped one names."""
    from websockets.sync.client import connect

    from sliding_force.bag.suite import in_namespace
    from sliding_force.cli.live_view import LiveView, layout
    from sliding_force.cli.monitor import recorded_topics

    shipped, moved = _named(layout("/")), _named(layout("/arm1"))
    assert len(shipped) > 5 and moved == {in_namespace(t, "/arm1") for t in shipped}
    topics = recorded_topics("/arm1")
    view = LiveView(0, topics)
    try:
        view.write("/arm1/robot_description", b"\x00\x01\x00\x00urdf", 42)  # before anyone
        with connect(f"ws://127.0.0.1:{view.port}", open_timeout=10,
                     subprotocols=["foxglove.sdk.v1"]) as ws:
            channels = {}
            while len(channels) < len(topics):
                msg = json.loads(ws.recv(timeout=10))
                if msg["op"] == "advertise":
                    channels.update({c["topic"]: c for c in msg["channels"]})
            ch = channels["/arm1/robot_description"]
            ws.send(json.dumps({"op": "subscribe",
                                "subscriptions": [{"id": 3, "channelId": ch["id"]}]}))
            frame = ws.recv(timeout=10)
            while not isinstance(frame, bytes):
                frame = ws.recv(timeout=10)
            assert frame[13:] == b"\x00\x01\x00\x00urdf"
    finally:
        view.close()


def test_run_refuses_a_foxglove_port_in_use_before_any_node_starts(capsys):
    import socket

    from sliding_force.cli.main import main as cli

    with socket.socket() as busy:
        busy.bind(("127.0.0.1", 0))
        busy.listen()
        port = busy.getsockname()[1]
        assert cli(["run", "--scenario", str(EXAMPLE1), "--foxglove", str(port)]) == 2
    err = capsys.readouterr().err
    assert f"--foxglove {port}: cannot serve on 127.0.0.1:{port}" in err
    assert len(err.strip().splitlines()) == 1


def test_scene_draws_a_unilateral_surface_where_it_is_until_the_tool_pushes_it_in():
    """Free space: the block's face at the surface, the spring ending at the tool; pressed
    in: the face at the tool; the outline at rest on the surface (issue 25)."""
    arm = Arm(load_scenario(EXAMPLE1).arm)
    q, F, surface = (0.0, math.pi / 2), (0.0, 0.0), (0.005, 0.002)
    c = arm.x0
    free = scene(arm, q, (-0.001, -0.001), F, surface=surface)
    assert free.tool == pytest.approx((c[0] - 0.001, c[1] - 0.001))
    assert free.surface == pytest.approx((c[0] + 0.005, c[1] + 0.002))
    assert free.rest == pytest.approx(free.surface)
    pressed = scene(arm, q, (0.006, 0.001), F, surface=surface)
    assert pressed.surface == pytest.approx((c[0] + 0.006, c[1] + 0.002))  # x in, y not
    assert pressed.rest == free.rest
    rest = block(pressed, 0.2, at_rest=True)
    assert ((rest[0][0] + rest[3][0]) / 2, (rest[0][1] + rest[3][1]) / 2) == \
        pytest.approx(free.rest)
    assert drawn_surface(load_scenario(EXAMPLE1).environment) is None
