"""Message definitions (rosbag2's concatenated ros2msg schema text) and CDR trimming."""

from __future__ import annotations

import json
import math
import os
import sys
from pathlib import Path

import pytest
from geometry_msgs.msg import WrenchStamped
from rclpy.serialization import deserialize_message, serialize_message
from rosbags.typesys import Stores, get_types_from_msg, get_typestore
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import JointState
from std_msgs.msg import Empty, Float64MultiArray, MultiArrayDimension, String

from sliding_force.bag.cdr import cdr_size, serialize
from sliding_force.bag.msgdefs import (
    UnknownMessageTypeError,
    message_class,
    message_definition,
    schema_for,
    type_description_hash,
)

SEP = "=" * 80 + "\n"


@pytest.fixture(autouse=True)
def ros_env(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("AMENT_PREFIX_PATH", os.environ.get("AMENT_PREFIX_PATH", sys.prefix))
    monkeypatch.setenv("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
    monkeypatch.setenv("ROS_DOMAIN_ID", os.environ.get("ROS_DOMAIN_ID", "137"))


def share_msg(package: str, name: str, ext: str = "msg") -> str:
    prefix = Path(os.environ["AMENT_PREFIX_PATH"].split(os.pathsep)[0])
    return (prefix / "share" / package / "msg" / f"{name}.{ext}").read_text()


def test_joint_state_definition_is_rosbag2_layout() -> None:
    expected = (
        share_msg("sensor_msgs", "JointState")
        + "\n"
        + SEP
        + "MSG: std_msgs/Header\n"
        + share_msg("std_msgs", "Header")
        + "\n"
        + SEP
        + "MSG: builtin_interfaces/Time\n"
        + share_msg("builtin_interfaces", "Time")
    )
    assert message_definition("sensor_msgs/msg/JointState") == expected


def test_nested_types_depth_first_sorted_and_deduplicated() -> None:
    text = message_definition("geometry_msgs/msg/WrenchStamped")
    headers = [line for line in text.splitlines() if line.startswith("MSG: ")]
    # WrenchStamped uses "std_msgs/Header" and "Wrench" (same package); Wrench uses Vector3
    # twice; sorted order puts geometry_msgs/Wrench before std_msgs/Header.
    assert headers == [
        "MSG: geometry_msgs/Wrench",
        "MSG: geometry_msgs/Vector3",
        "MSG: std_msgs/Header",
        "MSG: builtin_interfaces/Time",
    ]
    assert text.count(SEP) == 4
    assert text.startswith(share_msg("geometry_msgs", "WrenchStamped"))


def test_definition_parses_with_independent_parser() -> None:
    for name in (
        "geometry_msgs/msg/WrenchStamped",
        "std_msgs/msg/Float64MultiArray",
        "rosgraph_msgs/msg/Clock",
    ):
        types = get_types_from_msg(message_definition(name), name)
        assert name in types
    types = get_types_from_msg(message_definition("std_msgs/msg/Float64MultiArray"), "x/msg/Y")
    assert {"std_msgs/msg/MultiArrayLayout", "std_msgs/msg/MultiArrayDimension"} <= set(types)


def test_definitions_are_cached_and_accept_short_names() -> None:
    a = message_definition("rosgraph_msgs/msg/Clock")
    assert message_definition("rosgraph_msgs/msg/Clock") is a
    assert schema_for("rosgraph_msgs/msg/Clock") == ("ros2msg", a)
    assert message_class("rosgraph_msgs/Clock") is Clock
    assert message_class("sensor_msgs/msg/JointState") is JointState


def test_unknown_types_are_reported_by_name() -> None:
    with pytest.raises(UnknownMessageTypeError, match="no_such_msgs"):
        message_definition("no_such_msgs/msg/Thing")
    with pytest.raises(UnknownMessageTypeError, match="std_msgs/msg/NoSuchType"):
        message_definition("std_msgs/msg/NoSuchType")
    with pytest.raises(UnknownMessageTypeError, match="not of the form"):
        message_definition("JointState")
    with pytest.raises(UnknownMessageTypeError, match="NoSuchType"):
        message_class("std_msgs/msg/NoSuchType")


def test_type_hash_comes_from_the_type_description() -> None:
    data = json.loads(share_msg("sensor_msgs", "JointState", "json"))
    expected = next(
        h["hash_string"]
        for h in data["type_hashes"]
        if h["type_name"] == "sensor_msgs/msg/JointState"
    )
    assert type_description_hash("sensor_msgs/msg/JointState") == expected
    assert expected.startswith("RIHS01_")
    assert type_description_hash("no_such_msgs/msg/Thing") == ""


def sample_messages() -> list[tuple[object, str]]:
    joint = JointState()
    joint.header.frame_id = "base"
    joint.name = ["a", "bé", "ccc"]  # non-ASCII: UTF-8 length differs from len()
    joint.position = [1.0, 2.0, math.nan]
    array = Float64MultiArray()
    array.layout.dim = [MultiArrayDimension(label="x", size=3, stride=3)]
    array.data = [1.0, 2.0, 3.0]
    wrench = WrenchStamped()
    wrench.wrench.force.x = 1.5
    return [
        (joint, "sensor_msgs/msg/JointState"),
        (array, "std_msgs/msg/Float64MultiArray"),
        (wrench, "geometry_msgs/msg/WrenchStamped"),
        (Clock(), "rosgraph_msgs/msg/Clock"),
        (Empty(), "std_msgs/msg/Empty"),
        (String(data="hello"), "std_msgs/msg/String"),
    ]


@pytest.mark.parametrize("message,type_name", sample_messages())
def test_cdr_is_trimmed_to_the_exact_payload(message: object, type_name: str) -> None:
    store = get_typestore(Stores.ROS2_JAZZY)
    data = serialize(message)
    assert len(data) == cdr_size(message) <= len(serialize_message(message))
    # rosbags re-serializes exactly (no padding garbage); lengths must agree
    reference = store.serialize_cdr(store.deserialize_cdr(data, type_name), type_name)
    assert len(data) == len(reference)
    assert repr(deserialize_message(data, type(message))) == repr(message)
