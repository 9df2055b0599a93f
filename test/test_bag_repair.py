"""A writer killed with SIGKILL mid-write, truncated files, and repair_bag."""

from __future__ import annotations

import hashlib
import os
import shutil
import signal
import subprocess
import sys
import warnings
from pathlib import Path

import pytest
import yaml
from mcap.exceptions import EndOfFile
from mcap.reader import make_reader
from mcap.records import Message
from mcap.stream_reader import StreamReader
from rosbags.rosbag2 import Reader as RosbagsReader
from rosbags.typesys import Stores, get_typestore
from rosgraph_msgs.msg import Clock

from sliding_force.bag import (
    BagError,
    BagTruncatedWarning,
    BagWriter,
    bag_info,
    read_messages,
    repair_bag,
)

T0 = 1_000_000_000  # ns
CHILD = """
import sys
from geometry_msgs.msg import WrenchStamped
from sensor_msgs.msg import JointState
from sliding_force.bag import BagWriter

w = BagWriter(sys.argv[1], chunk_size=4096)
w.add_topic("/joint_states", "sensor_msgs/msg/JointState")
w.add_topic("/wrench", "geometry_msgs/msg/WrenchStamped")
w.add_topic("/idle", "std_msgs/msg/String")
joint, wrench = JointState(), WrenchStamped()
joint.name = ["j0", "j1"]
i = 0
while True:
    joint.position = [float(i), -float(i)]
    w.write("/joint_states", joint, T0 + 2 * i * 1000)
    wrench.wrench.force.z = float(i)
    w.write("/wrench", wrench, T0 + (2 * i + 1) * 1000)
    i += 1
    if i % 250 == 0:
        w.flush()
        print(2 * i, flush=True)
""".replace("T0", str(T0))


@pytest.fixture(autouse=True)
def ros_env(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("AMENT_PREFIX_PATH", os.environ.get("AMENT_PREFIX_PATH", sys.prefix))
    monkeypatch.setenv("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
    monkeypatch.setenv("ROS_DOMAIN_ID", os.environ.get("ROS_DOMAIN_ID", "137"))


@pytest.fixture(scope="module")
def killed_bag(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, int]:
    """A bag whose writer was SIGKILLed while writing; returns (folder, messages flushed)."""
    bag = tmp_path_factory.mktemp("killed") / "run"
    env = {**os.environ, "AMENT_PREFIX_PATH": os.environ.get("AMENT_PREFIX_PATH", sys.prefix)}
    child = subprocess.Popen(
        [sys.executable, "-c", CHILD, str(bag)], stdout=subprocess.PIPE, text=True, env=env
    )
    flushed = 0
    try:
        assert child.stdout is not None
        for line in child.stdout:
            flushed = int(line)
            if flushed >= 3000:
                break
        # let it write on (into a chunk that is in memory only) and kill it
        for _ in range(2):
            flushed = int(child.stdout.readline())
    finally:
        child.send_signal(signal.SIGKILL)
        child.wait(timeout=10)
    assert child.returncode == -signal.SIGKILL
    assert flushed >= 3000
    return bag, flushed


def mcap_library_message_count(path: Path) -> int:
    """Messages the mcap library's streaming reader gets before the file ends."""
    count = 0
    with open(path, "rb") as f:
        try:
            for record in StreamReader(f).records:
                count += isinstance(record, Message)
        except EndOfFile:
            pass
    return count


def check_prefix(records: list, count: int) -> None:
    """Records are the first ``count`` messages the child wrote, with their values."""
    assert [r.log_time_ns for r in records] == [T0 + k * 1000 for k in range(count)]
    for k, r in enumerate(records):
        i = k // 2
        if k % 2 == 0:
            assert r.topic == "/joint_states" and list(r.message.position) == [i, -i]
        else:
            assert r.topic == "/wrench" and r.message.wrench.force.z == i


def test_killed_writer_leaves_readable_complete_chunks(killed_bag: tuple[Path, int]) -> None:
    bag, flushed = killed_bag
    mcap = bag / "run_0.mcap"
    assert mcap.read_bytes()[-8:] != b"\x89MCAP0\r\n"  # no footer: the writer never finished
    meta = yaml.safe_load((bag / "metadata.yaml").read_text())["rosbag2_bagfile_information"]
    listed = [t["topic_metadata"]["name"] for t in meta["topics_with_message_count"]]
    assert listed == ["/joint_states", "/wrench", "/idle"]  # initial metadata.yaml exists
    with pytest.warns(BagTruncatedWarning, match="run_0.mcap"):
        records = list(read_messages(bag))
    assert len(records) >= flushed
    assert len(records) == mcap_library_message_count(mcap)
    check_prefix(records, len(records))
    info = bag_info(bag)
    assert info["truncated"] and info["message_count"] == len(records)
    with pytest.raises(BagError, match="run_0.mcap.*without a footer"):
        read_messages(bag, strict=True)


def test_repair_rebuilds_a_valid_bag(killed_bag: tuple[Path, int], tmp_path: Path) -> None:
    source, _ = killed_bag
    bag = tmp_path / "run"
    shutil.copytree(source, bag)
    original = hashlib.sha256((bag / "run_0.mcap").read_bytes()).hexdigest()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", BagTruncatedWarning)
        expected_count = len(list(read_messages(bag, decode=False)))
    result = repair_bag(bag)
    assert result["message_count"] == expected_count
    assert result["topics"] == {
        "/joint_states": (expected_count + 1) // 2,
        "/wrench": expected_count // 2,
        "/idle": 0,
    }
    [entry] = result["files"]
    assert entry["repaired"] and "footer" in entry["problem"]
    damaged = Path(entry["damaged_copy"])
    assert damaged == bag / "run_0.mcap.damaged"
    assert hashlib.sha256(damaged.read_bytes()).hexdigest() == original
    assert not list(bag.glob("*.tmp"))
    # our reader: complete now, no warning
    with warnings.catch_warnings():
        warnings.simplefilter("error", BagTruncatedWarning)
        records = list(read_messages(bag, strict=True))
    check_prefix(records, expected_count)
    # the mcap library: footer, summary and chunk index
    with open(bag / "run_0.mcap", "rb") as f:
        summary = make_reader(f).get_summary()
    assert summary is not None and summary.chunk_indexes
    assert summary.statistics is not None
    assert summary.statistics.message_count == expected_count
    # rosbags opens the folder and its metadata.yaml agrees
    store = get_typestore(Stores.ROS2_JAZZY)
    with RosbagsReader(bag) as reader:
        assert reader.message_count == expected_count
        assert {c.topic: c.msgcount for c in reader.connections} == result["topics"]
        last = None
        for connection, _, raw in reader.messages(
            [c for c in reader.connections if c.topic == "/joint_states"]
        ):
            last = store.deserialize_cdr(raw, connection.msgtype)
    assert last is not None
    i = (expected_count + 1) // 2 - 1
    assert list(last.position) == [i, -i]
    meta = yaml.safe_load((bag / "metadata.yaml").read_text())["rosbag2_bagfile_information"]
    assert meta["message_count"] == expected_count
    assert meta["starting_time"]["nanoseconds_since_epoch"] == T0
    assert meta["duration"]["nanoseconds"] == (expected_count - 1) * 1000
    # repairing again changes nothing
    again = repair_bag(bag)
    assert again["topics"] == result["topics"] and not again["files"][0]["repaired"]
    assert not (bag / "run_0.mcap.damaged.1").exists()


def write_small_chunks(path: Path, n: int = 400) -> None:
    with BagWriter(path, chunk_size=1024) as w:
        w.add_topic("/clock", "rosgraph_msgs/msg/Clock")
        for i in range(n):
            m = Clock()
            m.clock.sec = i
            w.write("/clock", m, T0 + i)


def test_file_cut_inside_a_chunk(tmp_path: Path) -> None:
    bag = tmp_path / "cut"
    write_small_chunks(bag)
    mcap = bag / "cut_0.mcap"
    with open(mcap, "rb") as f:
        summary = make_reader(f).get_summary()
    assert summary is not None
    third = sorted(summary.chunk_indexes, key=lambda c: c.chunk_start_offset)[2]
    kept = third.message_start_time - T0  # messages of the first two chunks
    data = mcap.read_bytes()
    mcap.write_bytes(data[: third.chunk_start_offset + third.chunk_length // 2])
    with pytest.raises(BagError, match=r"cut_0\.mcap: truncated: file ends inside a CHUNK"):
        read_messages(bag, strict=True)
    with pytest.warns(BagTruncatedWarning):
        records = list(read_messages(bag))
    assert [r.message.clock.sec for r in records] == list(range(kept))
    result = repair_bag(bag)
    assert result["topics"] == {"/clock": kept}
    assert result["files"][0]["dropped_bytes"] == third.chunk_length // 2
    with RosbagsReader(bag) as reader:
        assert sum(1 for _ in reader.messages()) == kept


def test_topic_added_after_last_flush_is_kept(tmp_path: Path) -> None:
    """A channel record lost with the unwritten chunk is re-created from metadata.yaml."""
    live, snapshot = tmp_path / "live", tmp_path / "snapshot"
    with BagWriter(live) as w:
        w.add_topic("/clock", "rosgraph_msgs/msg/Clock")
        w.write("/clock", Clock(), T0)
        w.flush()
        w.add_topic("/late", "std_msgs/msg/String")  # lives only in the chunk in memory
        w.write("/clock", Clock(), T0 + 1)
        shutil.copytree(live, snapshot)  # what a SIGKILL right now would leave behind
    result = repair_bag(snapshot)
    assert result["topics"] == {"/clock": 1, "/late": 0}
    with RosbagsReader(snapshot) as reader:
        assert {c.topic: c.msgtype for c in reader.connections} == {
            "/clock": "rosgraph_msgs/msg/Clock",
            "/late": "std_msgs/msg/String",
        }


def test_repair_of_intact_bag_only_rewrites_metadata(tmp_path: Path) -> None:
    bag = tmp_path / "ok"
    write_small_chunks(bag, n=10)
    before = (bag / "ok_0.mcap").read_bytes()
    (bag / "metadata.yaml").unlink()
    result = repair_bag(bag)
    assert result["topics"] == {"/clock": 10} and not result["files"][0]["repaired"]
    assert (bag / "ok_0.mcap").read_bytes() == before
    assert not list(bag.glob("*.damaged*"))
    with RosbagsReader(bag) as reader:
        assert reader.message_count == 10


def test_repair_refuses_what_it_cannot_repair(tmp_path: Path) -> None:
    with pytest.raises(BagError, match="no such bag folder"):
        repair_bag(tmp_path / "missing")
    garbage = tmp_path / "garbage"
    garbage.mkdir()
    (garbage / "garbage_0.mcap").write_bytes(b"this is not an mcap file" * 10)
    with pytest.raises(BagError, match=r"garbage_0\.mcap: not an MCAP file"):
        repair_bag(garbage)
    assert (garbage / "garbage_0.mcap").read_bytes() == b"this is not an mcap file" * 10
    assert not (garbage / "metadata.yaml").exists()
