"""Read MCAP bags (a rosbag2 folder or a single ``.mcap`` file) without rosbag2.

Complete files are read through their index (log-time order, chunk by chunk). A file without
a valid footer, e.g. left by a writer killed with SIGKILL, is read sequentially up to its last
complete record: all complete chunks are returned (sorted by log time, held in memory) and a
:class:`BagTruncatedWarning` is issued, or a :class:`BagError` is raised with ``strict=True``.

Any missing, empty, non-MCAP, truncated or corrupt file gives a :class:`BagError` whose
message names the file and says what is wrong.
"""

from __future__ import annotations

import heapq
import time
import warnings
from collections.abc import Iterable, Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from mcap.reader import SeekingReader
from rclpy.serialization import deserialize_message

from .errors import BagError, BagTruncatedWarning
from .metadata import METADATA_FILENAME, REPAIRED_KEY, STORAGE_IDENTIFIER, read_metadata
from .msgdefs import UnknownMessageTypeError, message_class
from .scan import Content, complete_prefix, file_info, has_footer, open_mcap, scan, type_name

__all__ = [
    "BagError",
    "BagMessage",
    "BagTruncatedWarning",
    "bag_files",
    "bag_info",
    "format_info",
    "read_messages",
    "repaired_note",
]


@dataclass(frozen=True, slots=True)
class BagMessage:
    """One message read from a bag; times are ns since the epoch."""

    topic: str
    type_name: str
    log_time_ns: int
    publish_time_ns: int
    data: bytes  # CDR-serialized message
    message: Any = None  # the deserialized rclpy message if read with decode=True


# -- locating files ----------------------------------------------------------------------------


def bag_files(path: str | Path) -> list[Path]:
    """The MCAP file(s) of a bag folder (from metadata.yaml, else ``*.mcap``) or of a file."""
    path = Path(path)
    if path.is_file():
        return [path]
    if not path.exists():
        raise BagError(path, "no such file or folder")
    if not path.is_dir():
        raise BagError(path, "neither a regular file nor a folder")
    if (path / METADATA_FILENAME).exists():
        info = read_metadata(path)
        meta_path = path / METADATA_FILENAME
        storage = info.get("storage_identifier")
        if storage != STORAGE_IDENTIFIER:
            raise BagError(meta_path, f"storage {storage!r} is not supported (only 'mcap')")
        names = info.get("relative_file_paths") or []
        if not isinstance(names, list) or not all(isinstance(n, str) for n in names):
            raise BagError(meta_path, "relative_file_paths is not a list of file names")
        files = [path / Path(n).name for n in names]
        missing = [f.name for f in files if not f.is_file()]
        if missing:
            raise BagError(meta_path, f"lists missing storage file(s): {', '.join(missing)}")
    else:
        files = sorted(path.glob("*.mcap"))
    if not files:
        raise BagError(path, "bag folder holds no .mcap file")
    return files


# -- messages ----------------------------------------------------------------------------------


def _indexed_messages(path: Path, topics: set[str] | None) -> Iterator[BagMessage]:
    f, _size = open_mcap(path)
    with f:
        try:
            reader = SeekingReader(f, validate_crcs=True)
            for schema, channel, message in reader.iter_messages(
                topics=topics, log_time_order=True
            ):
                yield BagMessage(
                    channel.topic,
                    type_name(schema),
                    message.log_time,
                    message.publish_time,
                    message.data,
                )
        except BagError:
            raise
        except Exception as err:
            raise BagError(path, f"corrupt MCAP file: {type(err).__name__}: {err}") from err


def _scanned_messages(content: Content, topics: set[str] | None) -> Iterator[BagMessage]:
    for message in sorted(content.messages, key=lambda m: m.log_time):
        channel = content.channels[message.channel_id]
        if topics is not None and channel.topic not in topics:
            continue
        yield BagMessage(
            channel.topic,
            type_name(content.schemas.get(channel.schema_id)),
            message.log_time,
            message.publish_time,
            message.data,
        )


def _file_messages(path: Path, topics: set[str] | None, strict: bool) -> Iterator[BagMessage]:
    f, size = open_mcap(path)
    with f:
        complete = has_footer(f, size)
    if complete:
        yield from _indexed_messages(path, topics)
        return
    content = scan(path)
    state = content.state
    problem = state.problem or "incomplete"
    if strict:
        raise BagError(path, f"{problem}; repair it with sliding_force.bag.repair_bag")
    warnings.warn(
        BagTruncatedWarning(
            f"{path}: {problem}; read the {len(content.messages)} messages of its complete "
            f"chunks ({state.readable_bytes} of {state.size} bytes)"
        ),
        stacklevel=3,
    )
    yield from _scanned_messages(content, topics)


def _decoded(messages: Iterator[BagMessage], path: Path) -> Iterator[BagMessage]:
    classes: dict[str, type[Any]] = {}
    for record in messages:
        cls = classes.get(record.type_name)
        if cls is None:
            try:
                cls = classes[record.type_name] = message_class(record.type_name)
            except UnknownMessageTypeError as err:
                raise BagError(path, f"cannot decode topic {record.topic}: {err}") from None
        try:
            decoded = deserialize_message(record.data, cls)
        except Exception as err:
            raise BagError(
                path,
                f"cannot decode message on {record.topic} at {record.log_time_ns} ns "
                f"as {record.type_name}: {err}",
            ) from err
        yield BagMessage(
            record.topic,
            record.type_name,
            record.log_time_ns,
            record.publish_time_ns,
            record.data,
            decoded,
        )


def read_messages(
    path: str | Path,
    topics: str | Iterable[str] | None = None,
    decode: bool = True,
    *,
    strict: bool = False,
) -> Iterator[BagMessage]:
    """Iterate over the messages of a bag folder or .mcap file in log-time order.

    ``topics`` restricts to these topic names. With ``decode`` each record carries the rclpy
    message (its package must be installed). A truncated file (no footer) yields the messages
    of its complete chunks with a BagTruncatedWarning, or raises BagError if ``strict``.
    Files are checked before this returns; BagError is raised for any unreadable file.
    """
    files = bag_files(path)
    for file in files:
        f, size = open_mcap(file)
        with f:
            if strict and not has_footer(f, size):
                problem = complete_prefix(f, size)[1]
                raise BagError(file, f"{problem}; repair it with sliding_force.bag.repair_bag")
    wanted = {topics} if isinstance(topics, str) else None if topics is None else set(topics)
    streams = [_file_messages(file, wanted, strict) for file in files]
    merged: Iterator[BagMessage] = (
        streams[0] if len(streams) == 1 else heapq.merge(*streams, key=lambda m: m.log_time_ns)
    )
    return _decoded(merged, Path(path)) if decode else merged


# -- info --------------------------------------------------------------------------------------


def bag_info(path: str | Path) -> dict[str, Any]:
    """What ``ros2 bag info`` reports, read from the MCAP file(s) of a bag folder or file.

    Keys: path, storage_identifier, files (per-file dicts), bag_size (bytes), ros_distro,
    message_count, start_time_ns, end_time_ns, duration_ns (end - start), topics (name, type,
    message_count, serialization_format, offered_qos_profiles, type_description_hash) and
    truncated (True if a file lacks its footer; see files[i]["problem"]) and repaired (what
    repair_bag found wrong, or None: the data may end before the recording did).
    """
    path = Path(path)
    files = [file_info(f) for f in bag_files(path)]
    distro = next((f["ros_distro"] for f in files if f["ros_distro"]), None)
    if path.is_dir() and (path / METADATA_FILENAME).exists():
        distro = read_metadata(path).get("ros_distro") or distro
    topics: dict[str, dict[str, Any]] = {}
    for file in files:
        for topic in file["topics"]:
            entry = topics.setdefault(topic["name"], {**topic, "message_count": 0})
            entry["message_count"] += topic["message_count"]
    starts = [f["start_time_ns"] for f in files if f["start_time_ns"] is not None]
    ends = [f["end_time_ns"] for f in files if f["end_time_ns"] is not None]
    start, end = min(starts, default=None), max(ends, default=None)
    return {
        "path": str(path),
        "storage_identifier": STORAGE_IDENTIFIER,
        "files": files,
        "bag_size": sum(f["size"] for f in files),
        "ros_distro": distro,
        "message_count": sum(f["message_count"] for f in files),
        "start_time_ns": start,
        "end_time_ns": end,
        "duration_ns": end - start if start is not None and end is not None else 0,
        "topics": list(topics.values()),
        "truncated": any(f["truncated"] for f in files),
        "repaired": repaired_note(path),
    }


def repaired_note(path: str | Path) -> str | None:
    """What repair_bag found wrong with the bag folder ``path`` (its metadata.yaml's
    custom_data, or the damaged original it kept), else None."""
    path = Path(path)
    if not path.is_dir():
        return None
    try:
        custom = read_metadata(path).get("custom_data")
    except BagError:
        custom = None
    if isinstance(custom, dict) and custom.get(REPAIRED_KEY):
        return str(custom[REPAIRED_KEY])
    damaged = sorted(path.glob("*.mcap.damaged*"))
    return f"a damaged original is kept ({damaged[0].name})" if damaged else None


def _format_size(size: int) -> str:
    value = float(size)
    units = ["B", "KiB", "MiB", "GiB", "TiB"]
    index = 0
    while value >= 1024 and index < len(units) - 1:
        value /= 1024
        index += 1
    return f"{value:.0f} {units[0]}" if index == 0 else f"{value:.1f} {units[index]}"


def _format_seconds(ns: int) -> str:
    ms = ns // 1_000_000
    return f"{ms // 1000}.{ms % 1000:03d}"


_MODEL_TIME_BELOW_NS = 365 * 86400 * 1_000_000_000  # 1971-01-01: no real recording
_MONTHS = "Jan Feb Mar Apr May Jun Jul Aug Sep Oct Nov Dec".split()


def _format_time(ns: int) -> str:
    """ "Mon dd YYYY HH:MM:SS.mmm (seconds.mmm)" in local time, like ros2 bag info; a time
    before 1971 is model time (bags of `simulate` are stamped from t = 0), shown as such."""
    if ns < _MODEL_TIME_BELOW_NS:
        return f"{_format_seconds(ns)} s of model time (log time = model time)"
    t = time.localtime(ns // 1_000_000_000)
    date = f"{_MONTHS[t.tm_mon - 1]} {t.tm_mday:2d} {t.tm_year}"
    clock = f"{t.tm_hour:02d}:{t.tm_min:02d}:{t.tm_sec:02d}.{(ns // 1_000_000) % 1000:03d}"
    return f"{date} {clock} ({_format_seconds(ns)})"


def format_info(info: dict[str, Any]) -> str:
    """Text laid out like ``ros2 bag info`` for a :func:`bag_info` result.

    Times are local; fractions are zero-padded milliseconds.
    """
    pad = " " * 19
    lines = [""]
    names = [f["path"] for f in info["files"]] or [""]
    lines.append(f"Files:             {names[0]}")
    lines += [pad + n for n in names[1:]]
    start = info["start_time_ns"] or 0
    end = info["end_time_ns"] or 0
    lines += [
        f"Bag size:          {_format_size(info['bag_size'])}",
        f"Storage id:        {info['storage_identifier']}",
        f"ROS Distro:        {info['ros_distro'] or 'unknown'}",
        f"Duration:          {_format_seconds(info['duration_ns'])}s",
        f"Start:             {_format_time(start)}",
        f"End:               {_format_time(end)}",
        f"Messages:          {info['message_count']}",
    ]
    topic_lines = [
        f"Topic: {t['name']} | Type: {t['type']} | Count: {t['message_count']} | "
        f"Serialization Format: {t['serialization_format']}"
        for t in info["topics"]
    ] or [""]
    lines.append(f"Topic information: {topic_lines[0]}")
    lines += [pad + t for t in topic_lines[1:]]
    for file in info["files"]:
        if file["problem"]:
            lines.append(f"Warning:           TRUNCATED {file['path']}: {file['problem']}")
    if info.get("repaired"):
        lines.append(f"Warning:           REPAIRED, data may end early: {info['repaired']}")
    return "\n".join(lines) + "\n"
