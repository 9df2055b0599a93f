"""Unreadable inputs give a BagError that names the file and the problem."""

from __future__ import annotations

import os
import sys
from collections.abc import Callable
from pathlib import Path
from typing import Any

import pytest
from mcap.reader import make_reader
from rosgraph_msgs.msg import Clock

from sliding_force.bag import BagError, BagWriter, bag_info, read_messages
from sliding_force.bag.metadata import read_metadata

MAGIC = b"\x89MCAP0\r\n"


@pytest.fixture(autouse=True)
def ros_env(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("AMENT_PREFIX_PATH", os.environ.get("AMENT_PREFIX_PATH", sys.prefix))
    monkeypatch.setenv("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
    monkeypatch.setenv("ROS_DOMAIN_ID", os.environ.get("ROS_DOMAIN_ID", "137"))


def read_all(path: Path) -> list[Any]:
    return list(read_messages(path, strict=True))


READERS: list[Callable[[Path], Any]] = [read_all, bag_info]


def good_bag(path: Path, n: int = 50) -> Path:
    with BagWriter(path, chunk_size=512) as w:
        w.add_topic("/clock", "rosgraph_msgs/msg/Clock")
        for i in range(n):
            w.write("/clock", Clock(), 1000 + i)
    return path / f"{path.name}_0.mcap"


def expect_error(call: Callable[[Path], Any], path: Path, named: Path, problem: str) -> None:
    with pytest.raises(BagError) as err:
        call(path)
    message = str(err.value)
    assert message.startswith(f"{named}: "), message
    assert problem in message, message
    assert err.value.path == named


@pytest.mark.parametrize("call", READERS)
def test_missing_path(call: Callable[[Path], Any], tmp_path: Path) -> None:
    expect_error(call, tmp_path / "nope", tmp_path / "nope", "no such file or folder")


@pytest.mark.parametrize("call", READERS)
def test_empty_file(call: Callable[[Path], Any], tmp_path: Path) -> None:
    (tmp_path / "empty.mcap").write_bytes(b"")
    expect_error(call, tmp_path / "empty.mcap", tmp_path / "empty.mcap", "empty (0 bytes)")


@pytest.mark.parametrize("call", READERS)
def test_garbage_file(call: Callable[[Path], Any], tmp_path: Path) -> None:
    path = tmp_path / "garbage.mcap"
    path.write_bytes(b"PK\x03\x04 definitely a zip file, not MCAP" * 20)
    expect_error(call, path, path, "not an MCAP file")


@pytest.mark.parametrize("call", READERS)
def test_file_shorter_than_magic(call: Callable[[Path], Any], tmp_path: Path) -> None:
    path = tmp_path / "short.mcap"
    path.write_bytes(MAGIC[:5])
    expect_error(call, path, path, "truncated")


def test_truncated_file_in_strict_mode(tmp_path: Path) -> None:
    mcap = good_bag(tmp_path / "t")
    data = mcap.read_bytes()
    for cut in (len(MAGIC) + 3, len(data) // 2, len(data) - 1):
        mcap.write_bytes(data[:cut])
        expect_error(read_all, tmp_path / "t", mcap, "truncated")


def test_truncated_file_info_reports_problem(tmp_path: Path) -> None:
    mcap = good_bag(tmp_path / "t")
    mcap.write_bytes(mcap.read_bytes()[: len(MAGIC) + 20])  # inside the header record
    info = bag_info(tmp_path / "t")
    assert info["truncated"] and info["message_count"] == 0
    assert "inside a HEADER record" in info["files"][0]["problem"]


def test_corrupt_chunk_in_complete_file(tmp_path: Path) -> None:
    mcap = good_bag(tmp_path / "c")
    with open(mcap, "rb") as f:
        summary = make_reader(f).get_summary()
    assert summary is not None
    chunk = summary.chunk_indexes[1]
    data = bytearray(mcap.read_bytes())
    middle = chunk.chunk_start_offset + chunk.chunk_length - 20  # inside the chunk payload
    data[middle : middle + 8] = b"\xff" * 8
    mcap.write_bytes(bytes(data))
    expect_error(read_all, tmp_path / "c", mcap, "corrupt MCAP file")


def test_folder_problems(tmp_path: Path) -> None:
    (tmp_path / "nothing").mkdir()
    expect_error(read_all, tmp_path / "nothing", tmp_path / "nothing", "no .mcap file")
    mcap = good_bag(tmp_path / "b")
    mcap.rename(mcap.with_name("other.mcap"))
    meta = tmp_path / "b" / "metadata.yaml"
    for call in READERS:
        expect_error(call, tmp_path / "b", meta, "missing storage file(s): b_0.mcap")
    meta.write_text("rosbag2_bagfile_information: [unclosed\n")
    expect_error(read_all, tmp_path / "b", meta, "not valid YAML")
    meta.write_text("something_else: 1\n")
    expect_error(read_all, tmp_path / "b", meta, "rosbag2_bagfile_information")
    meta.write_text(
        "rosbag2_bagfile_information:\n  version: 9\n  storage_identifier: sqlite3\n"
        "  relative_file_paths: [b_0.db3]\n"
    )
    expect_error(read_all, tmp_path / "b", meta, "storage 'sqlite3' is not supported")
    meta.unlink()
    assert len(read_all(tmp_path / "b")) == 50  # without metadata.yaml: *.mcap is read


def test_unreadable_file(tmp_path: Path) -> None:
    if os.geteuid() == 0:
        pytest.skip("root can read any file")
    mcap = good_bag(tmp_path / "p")
    mcap.chmod(0)
    expect_error(read_all, mcap, mcap, "cannot open")


def test_read_metadata_names_the_file(tmp_path: Path) -> None:
    with pytest.raises(BagError, match=rf"{tmp_path / 'metadata.yaml'}: no such file"):
        read_metadata(tmp_path)
