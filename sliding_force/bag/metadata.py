"""rosbag2 ``metadata.yaml`` (format version 9, as written by ROS 2 Jazzy) and QoS strings.

Two spellings of the offered QoS profiles exist and both are produced here:

* in the MCAP channel metadata (key ``offered_qos_profiles``) a YAML *string* holding a list of
  profiles (:func:`default_qos_profiles` makes one);
* in ``metadata.yaml`` version 9 the same list as nested YAML (version <= 8 used the string).

Version 9 writes QoS policies as names ("keep_last", "reliable", "volatile",
"system_default"), durations as ``{sec, nsec}``.
"""

from __future__ import annotations

import os
import secrets
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import yaml

from .errors import BagError

__all__ = [
    "METADATA_FILENAME",
    "METADATA_VERSION",
    "REPAIRED_KEY",
    "ROS_DISTRO",
    "STORAGE_IDENTIFIER",
    "FileStats",
    "TopicStats",
    "build_metadata",
    "default_qos_profiles",
    "dump_metadata",
    "format_qos_profiles",
    "parse_qos_profiles",
    "read_metadata",
    "write_metadata",
]

METADATA_FILENAME = "metadata.yaml"
METADATA_VERSION = 9
STORAGE_IDENTIFIER = "mcap"
ROS_DISTRO = "jazzy"
SERIALIZATION_FORMAT = "cdr"
REPAIRED_KEY = "sliding_force.repaired"  # custom_data: what repair_bag found wrong


def default_qos_profiles(
    depth: int = 10,
    *,
    reliability: str = "reliable",
    durability: str = "volatile",
) -> str:
    """offered_qos_profiles string of one keep_last(``depth``) profile (rosbag2's default QoS).

    Durations (deadline, lifespan, liveliness lease) are 0 s 0 ns, i.e. "unspecified/default";
    liveliness is "system_default". The layout is what yaml-cpp's ``YAML::Dump`` produces.
    """
    if depth < 0:
        raise ValueError(f"QoS depth must be >= 0, got {depth}")
    if reliability not in ("reliable", "best_effort", "system_default"):
        raise ValueError(f"unknown QoS reliability {reliability!r}")
    if durability not in ("volatile", "transient_local", "system_default"):
        raise ValueError(f"unknown QoS durability {durability!r}")
    zero = "\n    sec: 0\n    nsec: 0"
    return (
        f"- history: keep_last\n  depth: {depth}\n  reliability: {reliability}\n"
        f"  durability: {durability}\n  deadline:{zero}\n  lifespan:{zero}\n"
        f"  liveliness: system_default\n  liveliness_lease_duration:{zero}\n"
        "  avoid_ros_namespace_conventions: false"
    )


def parse_qos_profiles(qos: str) -> list[dict[str, Any]]:
    """Parse an offered_qos_profiles string into the list written to metadata.yaml v9."""
    if not qos.strip():
        return []
    try:
        value = yaml.safe_load(qos)
    except yaml.YAMLError as err:
        raise ValueError(f"offered_qos_profiles is not valid YAML: {err}") from None
    if value is None:
        return []
    if not isinstance(value, list) or not all(isinstance(p, dict) for p in value):
        raise ValueError("offered_qos_profiles must be a YAML list of mappings")
    return value


def format_qos_profiles(profiles: Sequence[Mapping[str, Any]]) -> str:
    """The offered_qos_profiles string (as in MCAP channel metadata) of a list of profiles."""
    if not profiles:
        return ""
    return yaml.dump(
        [dict(p) for p in profiles],
        Dumper=_Rosbag2Dumper,
        sort_keys=False,
        default_flow_style=False,
    ).rstrip("\n")


@dataclass
class TopicStats:
    """One topic of a bag: its metadata and message count."""

    name: str
    type: str
    offered_qos_profiles: str = ""
    type_description_hash: str = ""
    serialization_format: str = SERIALIZATION_FORMAT
    message_count: int = 0


@dataclass
class FileStats:
    """One storage file of a bag; times are log times in ns since the epoch."""

    path: str  # relative to the bag folder, e.g. "run1_0.mcap"
    message_count: int = 0
    start_ns: int | None = None
    end_ns: int | None = None
    topics: dict[str, int] = field(default_factory=dict)  # per-topic counts in this file

    def add(self, log_time_ns: int) -> None:
        """Account for one message logged at ``log_time_ns``."""
        self.message_count += 1
        if self.start_ns is None or log_time_ns < self.start_ns:
            self.start_ns = log_time_ns
        if self.end_ns is None or log_time_ns > self.end_ns:
            self.end_ns = log_time_ns


def _span(start_ns: int | None, end_ns: int | None) -> tuple[int, int]:
    """(starting_time, duration) in ns; (0, 0) for an empty bag."""
    if start_ns is None or end_ns is None:
        return 0, 0
    return start_ns, end_ns - start_ns


def build_metadata(
    files: Sequence[FileStats],
    topics: Iterable[TopicStats],
    *,
    custom_data: Mapping[str, str] | None = None,
    ros_distro: str = ROS_DISTRO,
) -> dict[str, Any]:
    """The ``rosbag2_bagfile_information`` document (version 9) for these files and topics.

    duration is last minus first log time (0 for one message), as rosbag2 computes it; an
    empty bag gets starting_time 0 and duration 0.
    """
    starts = [f.start_ns for f in files if f.start_ns is not None]
    ends = [f.end_ns for f in files if f.end_ns is not None]
    start, duration = _span(min(starts, default=None), max(ends, default=None))
    file_entries = []
    for f in files:
        f_start, f_duration = _span(f.start_ns, f.end_ns)
        file_entries.append(
            {
                "path": f.path,
                "starting_time": {"nanoseconds_since_epoch": f_start},
                "duration": {"nanoseconds": f_duration},
                "message_count": f.message_count,
            }
        )
    info: dict[str, Any] = {
        "version": METADATA_VERSION,
        "storage_identifier": STORAGE_IDENTIFIER,
        "duration": {"nanoseconds": duration},
        "starting_time": {"nanoseconds_since_epoch": start},
        "message_count": sum(f.message_count for f in files),
        "topics_with_message_count": [
            {
                "topic_metadata": {
                    "name": t.name,
                    "type": t.type,
                    "serialization_format": t.serialization_format,
                    "offered_qos_profiles": parse_qos_profiles(t.offered_qos_profiles),
                    "type_description_hash": t.type_description_hash,
                },
                "message_count": t.message_count,
            }
            for t in topics
        ],
        # MCAP chunk compression is a storage detail: rosbag2 leaves these empty for it.
        "compression_format": "",
        "compression_mode": "",
        "relative_file_paths": [f.path for f in files],
        "files": file_entries,
        "custom_data": dict(custom_data) if custom_data else None,
        "ros_distro": ros_distro,
    }
    return {"rosbag2_bagfile_information": info}


class _Rosbag2Dumper(yaml.SafeDumper):
    """Block-style YAML close to yaml-cpp's: indented sequences, "" and ~ for empty values."""

    def increase_indent(self, flow: bool = False, indentless: bool = False) -> None:
        super().increase_indent(flow, False)


def _represent_str(dumper: yaml.SafeDumper, value: str) -> yaml.ScalarNode:
    style = '"' if value == "" else None
    return dumper.represent_scalar("tag:yaml.org,2002:str", value, style=style)


def _represent_none(dumper: yaml.SafeDumper, _value: None) -> yaml.ScalarNode:
    return dumper.represent_scalar("tag:yaml.org,2002:null", "~")


_Rosbag2Dumper.add_representer(str, _represent_str)
_Rosbag2Dumper.add_representer(type(None), _represent_none)


def dump_metadata(document: Mapping[str, Any]) -> str:
    """YAML text of a metadata document (as built by :func:`build_metadata`)."""
    return yaml.dump(
        dict(document),
        Dumper=_Rosbag2Dumper,
        sort_keys=False,
        default_flow_style=False,
        allow_unicode=True,
        width=1 << 16,
    )


def write_metadata(bag_dir: str | Path, document: Mapping[str, Any]) -> Path:
    """Atomically (temp file + rename) write ``bag_dir/metadata.yaml``; returns its path."""
    bag_dir = Path(bag_dir)
    target = bag_dir / METADATA_FILENAME
    text = dump_metadata(document)
    tmp = bag_dir / f".{METADATA_FILENAME}.{os.getpid()}.{secrets.token_hex(4)}.tmp"
    try:
        with open(tmp, "x", encoding="utf-8") as out:
            out.write(text)
            out.flush()
            os.fsync(out.fileno())
        os.replace(tmp, target)
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise
    return target


def read_metadata(bag_dir: str | Path) -> dict[str, Any]:
    """The ``rosbag2_bagfile_information`` mapping of ``bag_dir/metadata.yaml``.

    Raises BagError (naming the file) if it is missing, not YAML or lacks required keys.
    """
    path = Path(bag_dir) / METADATA_FILENAME
    try:
        document = yaml.safe_load(path.read_text(encoding="utf-8"))
    except FileNotFoundError:
        raise BagError(path, "no such file") from None
    except (OSError, UnicodeDecodeError) as err:
        raise BagError(path, f"cannot read: {err}") from None
    except yaml.YAMLError as err:
        raise BagError(path, f"not valid YAML: {err}") from None
    info = document.get("rosbag2_bagfile_information") if isinstance(document, dict) else None
    if not isinstance(info, dict):
        raise BagError(path, "no 'rosbag2_bagfile_information' mapping")
    for key in ("version", "storage_identifier", "relative_file_paths"):
        if key not in info:
            raise BagError(path, f"missing key 'rosbag2_bagfile_information.{key}'")
    return info
