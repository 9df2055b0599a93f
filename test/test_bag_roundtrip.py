"""Write bags with known values; read them back with mcap + mcap_ros2, rosbags and our reader."""

from __future__ import annotations

import os
import sys
import time
from pathlib import Path
from typing import Any

import pytest
import yaml
from geometry_msgs.msg import WrenchStamped
from mcap.reader import make_reader
from mcap_ros2.decoder import DecoderFactory
from rosbags.rosbag2 import Reader as RosbagsReader
from rosbags.typesys import Stores, get_typestore
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64MultiArray, MultiArrayDimension

from sliding_force.bag import (
    BagError,
    BagWriter,
    bag_info,
    default_qos_profiles,
    format_info,
    message_definition,
    read_messages,
)
from sliding_force.bag.bench import measure

T0 = 1_700_000_000_000_000_000  # ns
N = 40  # messages per topic
TYPES = {
    "/joint_states": "sensor_msgs/msg/JointState",
    "/wrench": "geometry_msgs/msg/WrenchStamped",
    "/array": "std_msgs/msg/Float64MultiArray",
    "/clock": "rosgraph_msgs/msg/Clock",
}


@pytest.fixture(autouse=True)
def ros_env(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("AMENT_PREFIX_PATH", os.environ.get("AMENT_PREFIX_PATH", sys.prefix))
    monkeypatch.setenv("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
    monkeypatch.setenv("ROS_DOMAIN_ID", os.environ.get("ROS_DOMAIN_ID", "137"))


def make_message(topic: str, i: int) -> Any:
    """The i-th message of a topic, with values that differ per topic and index."""
    if topic == "/joint_states":
        m = JointState()
        m.header.stamp.sec, m.header.stamp.nanosec = 100 + i, 1000 * i
        m.header.frame_id = "base"
        m.name = ["shoulder", "elbow"]
        m.position = [0.1 * i, -0.25 * i]
        m.velocity = [1.0, 2.0 + i]
        return m
    if topic == "/wrench":
        m = WrenchStamped()
        m.header.stamp.sec = 200 + i
        m.header.frame_id = "tool0"
        m.wrench.force.x, m.wrench.force.y, m.wrench.force.z = 1.5 * i, -2.0, 3.25
        m.wrench.torque.z = -float(i)
        return m
    if topic == "/array":
        m = Float64MultiArray()
        m.layout.dim = [MultiArrayDimension(label="k", size=3, stride=3)]
        m.layout.data_offset = i % 3
        m.data = [float(i), i + 0.5, 1e-300]
        return m
    m = Clock()
    m.clock.sec, m.clock.nanosec = i, 500
    return m


def values(topic: str, m: Any) -> tuple[Any, ...]:
    """Field values; works on rclpy, mcap_ros2 and rosbags message objects alike."""
    if topic == "/joint_states":
        s = m.header.stamp
        return (s.sec, s.nanosec, m.header.frame_id, list(m.name), *map(list, (m.position,
                m.velocity, m.effort)))  # fmt: skip
    if topic == "/wrench":
        f, t = m.wrench.force, m.wrench.torque
        return (m.header.stamp.sec, m.header.frame_id, f.x, f.y, f.z, t.x, t.y, t.z)
    if topic == "/array":
        dims = [(d.label, d.size, d.stride) for d in m.layout.dim]
        return (dims, m.layout.data_offset, [float(x) for x in m.data])
    return (m.clock.sec, m.clock.nanosec)


def log_time(topic: str, i: int) -> int:
    # /clock is written after the others but logged earlier: readers must sort by log time
    offset = {"/joint_states": 1, "/wrench": 2, "/array": 3, "/clock": -4}[topic]
    return T0 + i * 10_000_000 + offset * 1000


def expected() -> list[tuple[str, int, tuple[Any, ...]]]:
    rows = [(t, log_time(t, i), values(t, make_message(t, i))) for t in TYPES for i in range(N)]
    return sorted(rows, key=lambda r: r[1])


def write_bag(path: Path, compression: str = "zstd", chunk_size: int = 2048) -> Path:
    with BagWriter(path, chunk_size=chunk_size, compression=compression) as w:  # type: ignore[arg-type]
        for topic, type_name in TYPES.items():
            w.add_topic(
                topic, type_name, default_qos_profiles(depth=5) if topic == "/clock" else None
            )
        for i in range(N):
            for topic in TYPES:
                t = log_time(topic, i)
                w.write(topic, make_message(topic, i), t, publish_time_ns=t - 7)
    return path


@pytest.fixture(scope="module")
def bag(tmp_path_factory: pytest.TempPathFactory) -> Path:
    os.environ.setdefault("AMENT_PREFIX_PATH", sys.prefix)
    return write_bag(tmp_path_factory.mktemp("bags") / "run1")


@pytest.mark.parametrize("compression", ["zstd", "lz4", "none"])
def test_mcap_library_reads_every_value(tmp_path: Path, compression: str) -> None:
    bag = write_bag(tmp_path / "b", compression)
    with open(bag / "b_0.mcap", "rb") as f:
        reader = make_reader(f, decoder_factories=[DecoderFactory()])
        header = reader.get_header()
        summary = reader.get_summary()
        rows = [
            (channel.topic, message.log_time, values(channel.topic, decoded))
            for _, channel, message, decoded in reader.iter_decoded_messages(log_time_order=True)
        ]
    assert rows == expected()
    assert header.profile == "ros2" and "sliding_force" in header.library
    assert summary is not None and summary.statistics is not None
    assert summary.statistics.message_count == 4 * N
    assert len(summary.chunk_indexes) > 1  # chunked ...
    assert all(ci.message_index_offsets for ci in summary.chunk_indexes)  # ... and indexed
    assert {ci.compression for ci in summary.chunk_indexes} == {
        {"none": ""}.get(compression, compression)
    }
    schemas = {s.name: s for s in summary.schemas.values()}
    assert set(schemas) == set(TYPES.values())
    for name, schema in schemas.items():
        assert schema.encoding == "ros2msg"
        assert schema.data.decode() == message_definition(name)
    for channel in summary.channels.values():
        assert channel.message_encoding == "cdr"
        qos = yaml.safe_load(channel.metadata["offered_qos_profiles"])
        assert qos[0]["history"] == "keep_last" and qos[0]["reliability"] == "reliable"
        assert qos[0]["depth"] == (5 if channel.topic == "/clock" else 10)
        assert channel.metadata["topic_type_hash"].startswith("RIHS01_")


def test_rosbags_reads_every_value(bag: Path) -> None:
    store = get_typestore(Stores.ROS2_JAZZY)
    with RosbagsReader(bag) as reader:
        rows = [
            (c.topic, t, values(c.topic, store.deserialize_cdr(raw, c.msgtype)))
            for c, t, raw in reader.messages()
        ]
        counts = {c.topic: c.msgcount for c in reader.connections}
        assert reader.message_count == 4 * N
        assert reader.ros_distro == "jazzy"
        assert {c.topic: c.msgtype for c in reader.connections} == TYPES
        qos = {c.topic: c.ext.offered_qos_profiles[0] for c in reader.connections}  # type: ignore[union-attr]
    assert sorted(rows, key=lambda r: r[1]) == expected()
    assert counts == {t: N for t in TYPES}
    assert qos["/clock"].depth == 5 and qos["/wrench"].depth == 10
    assert qos["/wrench"].reliability.name == "RELIABLE"


def test_own_reader_reads_every_value_in_log_time_order(bag: Path) -> None:
    records = list(read_messages(bag))
    assert [(r.topic, r.log_time_ns, values(r.topic, r.message)) for r in records] == expected()
    assert all(r.publish_time_ns == r.log_time_ns - 7 for r in records)
    assert all(r.type_name == TYPES[r.topic] for r in records)
    # the raw bytes are what the message decodes from, and undecoded reads give the same bytes
    raw = list(read_messages(bag / "run1_0.mcap", decode=False))
    assert [r.data for r in raw] == [r.data for r in records]
    assert all(r.message is None for r in raw)
    wrench = list(read_messages(bag, topics="/wrench"))
    assert [values(r.topic, r.message) for r in wrench] == [
        values("/wrench", make_message("/wrench", i)) for i in range(N)
    ]
    assert {r.topic for r in read_messages(bag, ["/clock", "/array"])} == {"/clock", "/array"}


def test_metadata_yaml_agrees_with_the_file(bag: Path) -> None:
    doc = yaml.safe_load((bag / "metadata.yaml").read_text())["rosbag2_bagfile_information"]
    times = [t for _, t, _ in expected()]
    assert doc["version"] == 9
    assert doc["storage_identifier"] == "mcap"
    assert doc["ros_distro"] == "jazzy"
    assert doc["message_count"] == 4 * N
    assert doc["starting_time"]["nanoseconds_since_epoch"] == min(times)
    assert doc["duration"]["nanoseconds"] == max(times) - min(times)
    assert doc["relative_file_paths"] == ["run1_0.mcap"]
    assert doc["compression_format"] == "" and doc["compression_mode"] == ""
    assert doc["files"] == [
        {
            "path": "run1_0.mcap",
            "starting_time": {"nanoseconds_since_epoch": min(times)},
            "duration": {"nanoseconds": max(times) - min(times)},
            "message_count": 4 * N,
        }
    ]
    topics = {t["topic_metadata"]["name"]: t for t in doc["topics_with_message_count"]}
    assert {name: t["message_count"] for name, t in topics.items()} == {t: N for t in TYPES}
    for name, t in topics.items():
        meta = t["topic_metadata"]
        assert meta["type"] == TYPES[name]
        assert meta["serialization_format"] == "cdr"
        assert meta["type_description_hash"].startswith("RIHS01_")
        profile = meta["offered_qos_profiles"][0]  # v9: a YAML list, not a string
        assert profile["durability"] == "volatile"
        assert profile["deadline"] == {"sec": 0, "nsec": 0}
    info = bag_info(bag)
    assert info["message_count"] == doc["message_count"]
    assert info["start_time_ns"] == min(times) and info["end_time_ns"] == max(times)


def test_bag_info_and_ros2_bag_info_layout(bag: Path) -> None:
    info = bag_info(bag)
    assert info["storage_identifier"] == "mcap"
    assert [f["path"] for f in info["files"]] == ["run1_0.mcap"]
    assert info["bag_size"] == (bag / "run1_0.mcap").stat().st_size
    assert info["duration_ns"] == info["end_time_ns"] - info["start_time_ns"]
    assert not info["truncated"]
    assert [(t["name"], t["type"], t["message_count"], t["serialization_format"])
            for t in info["topics"]] == [(t, ty, N, "cdr") for t, ty in TYPES.items()]  # fmt: skip
    lines = format_info(info).splitlines()
    assert lines[0] == ""
    assert lines[1] == "Files:             run1_0.mcap"
    assert lines[2].startswith("Bag size:          ") and lines[2].endswith("KiB")
    assert lines[3:5] == ["Storage id:        mcap", "ROS Distro:        jazzy"]
    duration = info["duration_ns"] // 1_000_000
    assert lines[5] == f"Duration:          {duration // 1000}.{duration % 1000:03d}s"
    assert lines[6].startswith("Start:             ") and lines[6].endswith("(1699999999.999)")
    assert lines[7].startswith("End:               ")
    assert lines[8] == f"Messages:          {4 * N}"
    assert lines[9] == (
        "Topic information: Topic: /joint_states | Type: sensor_msgs/msg/JointState | "
        f"Count: {N} | Serialization Format: cdr"
    )
    assert lines[10] == " " * 19 + (
        f"Topic: /wrench | Type: geometry_msgs/msg/WrenchStamped | Count: {N} | "
        "Serialization Format: cdr"
    )
    assert len(lines) == 13


def test_serialized_bytes_are_written_as_given(tmp_path: Path) -> None:
    from rclpy.serialization import serialize_message

    raw = serialize_message(make_message("/clock", 3))
    with BagWriter(tmp_path / "raw") as w:
        w.add_topic("/clock", "rosgraph_msgs/msg/Clock")
        w.write("/clock", raw, 5)
        w.write("/clock", bytearray(raw), 6)
    records = list(read_messages(tmp_path / "raw"))
    assert [r.data for r in records] == [raw, raw]
    assert [r.publish_time_ns for r in records] == [5, 6]  # defaults to the log time
    assert values("/clock", records[0].message) == (3, 500)


def test_writer_refuses_to_overwrite_and_checks_input(bag: Path, tmp_path: Path) -> None:
    with pytest.raises(BagError, match="refusing to overwrite") as err:
        BagWriter(bag)
    assert str(bag) in str(err.value)
    (tmp_path / "file").write_text("x")
    with pytest.raises(BagError, match="not a folder"):
        BagWriter(tmp_path / "file")
    (tmp_path / "empty").mkdir()
    with BagWriter(tmp_path / "empty") as w:  # an existing empty folder is fine
        w.add_topic("/clock", "rosgraph_msgs/msg/Clock")
        with pytest.raises(KeyError, match="/nope"):
            w.write("/nope", Clock(), 1)
        with pytest.raises(TypeError, match="rosgraph_msgs/msg/Clock"):
            w.write("/clock", JointState(), 1)
        with pytest.raises(ValueError, match=">= 0"):
            w.write("/clock", Clock(), -1)
        with pytest.raises(TypeError):
            w.write("/clock", Clock(), 1.5e9)
        with pytest.raises(ValueError, match="already added"):
            w.add_topic("/clock", "std_msgs/msg/String")
        with pytest.raises(ValueError, match="YAML"):
            w.add_topic("/bad_qos", "std_msgs/msg/String", qos="- [unclosed")
    with pytest.raises(BagError, match="closed"):
        w.write("/clock", Clock(), 1)
    assert bag_info(tmp_path / "empty")["message_count"] == 0


def test_metadata_yaml_exists_while_writing(tmp_path: Path) -> None:
    with BagWriter(tmp_path / "live") as w:
        doc = yaml.safe_load((tmp_path / "live" / "metadata.yaml").read_text())
        assert doc["rosbag2_bagfile_information"]["relative_file_paths"] == ["live_0.mcap"]
        w.add_topic("/clock", "rosgraph_msgs/msg/Clock")
        doc = yaml.safe_load((tmp_path / "live" / "metadata.yaml").read_text())
        topics = doc["rosbag2_bagfile_information"]["topics_with_message_count"]
        assert [t["topic_metadata"]["name"] for t in topics] == ["/clock"]
        w.write("/clock", Clock(), 10)
    doc = yaml.safe_load((tmp_path / "live" / "metadata.yaml").read_text())
    assert doc["rosbag2_bagfile_information"]["message_count"] == 1


def test_write_throughput_small_messages(tmp_path: Path) -> None:
    start = time.perf_counter()
    result = measure(tmp_path, n=5000)
    assert time.perf_counter() - start < 10
    print(f"\nwrite {result['write_msgs_per_s']:,.0f} msgs/s")
    assert result["write_msgs_per_s"] >= 5000


def test_split_bag_is_read_as_one(tmp_path: Path) -> None:
    """A folder with two storage files (like a split rosbag2 recording) merges by log time."""
    from sliding_force.bag.metadata import FileStats, TopicStats, build_metadata, write_metadata

    stats = []
    for part, times in ((0, [10, 30, 50]), (1, [20, 40])):
        with BagWriter(tmp_path / f"p{part}") as w:
            w.add_topic("/clock", "rosgraph_msgs/msg/Clock")
            for t in times:
                w.write("/clock", make_message("/clock", t), T0 + t)
        name = f"split_{part}.mcap"
        (tmp_path / f"p{part}" / f"p{part}_0.mcap").rename(tmp_path / name)
        stats.append(FileStats(name, len(times), T0 + min(times), T0 + max(times)))
    topic = TopicStats("/clock", "rosgraph_msgs/msg/Clock", default_qos_profiles(), "", "cdr", 5)
    (tmp_path / "split").mkdir()
    for s in stats:
        (tmp_path / s.path).rename(tmp_path / "split" / s.path)
    write_metadata(tmp_path / "split", build_metadata(stats, [topic]))
    records = list(read_messages(tmp_path / "split"))
    assert [r.message.clock.sec for r in records] == [10, 20, 30, 40, 50]
    info = bag_info(tmp_path / "split")
    assert info["message_count"] == 5 and [t["message_count"] for t in info["topics"]] == [5]
    assert (info["start_time_ns"], info["end_time_ns"]) == (T0 + 10, T0 + 50)
    assert format_info(info).splitlines()[2] == " " * 19 + "split_1.mcap"
    with RosbagsReader(tmp_path / "split") as reader:
        assert sorted(t for _, t, _ in reader.messages()) == [T0 + t for t in (10, 20, 30, 40, 50)]
