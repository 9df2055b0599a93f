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
import io
import struct
import time
import warnings
from collections.abc import Iterable, Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import IO, Any, cast

import yaml
from mcap.exceptions import EndOfFile
from mcap.opcode import Opcode
from mcap.reader import SeekingReader
from mcap.records import (
    Attachment,
    Channel,
    Chunk,
    DataEnd,
    Footer,
    Header,
    Message,
    Metadata,
    Schema,
)
from mcap.stream_reader import StreamReader, breakup_chunk
from rclpy.serialization import deserialize_message

from .errors import BagError, BagTruncatedWarning
from .metadata import METADATA_FILENAME, REPAIRED_KEY, STORAGE_IDENTIFIER, read_metadata
from .msgdefs import UnknownMessageTypeError, message_class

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

MAGIC = b"\x89MCAP0\r\n"
_RECORD_HEADER = struct.Struct("<BQ")  # opcode, record length
_FOOTER_RECORD_SIZE = 9 + 8 + 8 + 4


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


# -- low-level file access -----------------------------------------------------------------------


def _open(path: Path) -> tuple[IO[bytes], int]:
    """Open an MCAP file after checking its size and leading magic bytes."""
    try:
        f = open(path, "rb")  # closed by the caller
    except FileNotFoundError:
        raise BagError(path, "no such file") from None
    except OSError as err:
        raise BagError(path, f"cannot open: {err.strerror or err}") from None
    try:
        size = f.seek(0, io.SEEK_END)
        f.seek(0)
        if size == 0:
            raise BagError(path, "file is empty (0 bytes)")
        head = f.read(len(MAGIC))
        if head != MAGIC[: len(head)]:
            raise BagError(path, f"not an MCAP file (starts with {head!r})")
        if len(head) < len(MAGIC):
            raise BagError(path, f"truncated: only {size} bytes, shorter than the MCAP magic")
        f.seek(0)
    except BaseException:
        f.close()
        raise
    return f, size


def _has_footer(f: IO[bytes], size: int) -> bool:
    """True if the file ends with a Footer record and the closing magic; rewinds ``f``."""
    if size < 2 * len(MAGIC) + _FOOTER_RECORD_SIZE:
        return False
    f.seek(size - len(MAGIC) - _FOOTER_RECORD_SIZE)
    tail = f.read(_FOOTER_RECORD_SIZE + len(MAGIC))
    f.seek(0)
    opcode, length = _RECORD_HEADER.unpack_from(tail)
    return opcode == Opcode.FOOTER and length == 20 and tail.endswith(MAGIC)


def _opcode_name(opcode: int) -> str:
    try:
        return Opcode(opcode).name
    except ValueError:
        return f"unknown (opcode 0x{opcode:02x})"


def _complete_prefix(f: IO[bytes], size: int) -> tuple[int, str | None]:
    """End offset of the last complete top-level record, and what is wrong after it (if any)."""
    offset = len(MAGIC)
    while True:
        if offset == size:
            return offset, f"file ends at byte {size} without a footer (writer did not finish)"
        f.seek(offset)
        raw = f.read(_RECORD_HEADER.size)
        if len(raw) < _RECORD_HEADER.size:
            return offset, f"truncated: file ends inside a record header at byte {offset}"
        opcode, length = _RECORD_HEADER.unpack(raw)
        end = offset + _RECORD_HEADER.size + length
        if end > size:
            return offset, (
                f"truncated: file ends inside a {_opcode_name(opcode)} record at byte {offset} "
                f"(record needs {end - offset} bytes, {size - offset} present)"
            )
        if opcode == Opcode.FOOTER:
            if f.read(length + len(MAGIC))[length:] != MAGIC:
                return end, f"truncated or corrupt: no closing magic after the footer at {offset}"
            return end + len(MAGIC), f"{size - end - len(MAGIC)} bytes of garbage after the end"
        offset = end


class _Bounded:
    """Read-only view of the first ``end`` bytes of a file, for mcap's StreamReader."""

    def __init__(self, f: IO[bytes], end: int) -> None:
        self._f = f
        self._end = end
        self.pos = 0
        f.seek(0)

    def read(self, n: int = -1) -> bytes:
        left = self._end - self.pos
        n = left if n < 0 else min(n, left)
        data = self._f.read(n) if n > 0 else b""
        self.pos += len(data)
        return data


@dataclass
class _ScanState:
    """What a sequential scan of one MCAP file found besides its records."""

    path: Path
    size: int = 0
    header: Header | None = None
    compression: str | None = None  # of the first chunk
    readable_bytes: int = 0  # end of the last record that was read completely
    problem: str | None = None  # why the file is incomplete or damaged; None if it is fine


_Inner = Schema | Channel | Message | Metadata | Attachment


def _scan_records(state: _ScanState) -> Iterator[_Inner]:
    """Yield the schemas, channels, messages, metadata and attachments of ``state.path``
    in file order (chunks flattened), stopping at a truncated tail or the first bad record.

    A chunk's records are yielded only if the whole chunk decodes and passes its CRC.
    """
    f, size = _open(state.path)
    state.size = size
    with f:
        footer = _has_footer(f, size)
        end, state.problem = (size, None) if footer else _complete_prefix(f, size)
        bounded = _Bounded(f, end)
        reader = StreamReader(cast(IO[bytes], bounded), emit_chunks=True, validate_crcs=True)
        records = reader.records
        schema_ids: set[int] = set()
        channel_ids: set[int] = set()
        while True:
            try:
                record = next(records)
            except (StopIteration, EndOfFile):
                return
            except Exception as err:  # a record inside the complete prefix does not parse
                state.problem = f"corrupt record before byte {bounded.pos}: {err}"
                return
            try:
                if isinstance(record, Chunk):
                    if state.compression is None:
                        state.compression = record.compression
                    inner = breakup_chunk(record, validate_crc=True)
                else:
                    inner = [record]
                for item in inner:
                    if isinstance(item, Channel) and item.schema_id:
                        if item.schema_id not in schema_ids:
                            raise ValueError(f"channel {item.topic!r} has no schema")
                    elif isinstance(item, Message) and item.channel_id not in channel_ids:
                        raise ValueError(f"message on unknown channel {item.channel_id}")
                    if isinstance(item, Schema):
                        schema_ids.add(item.id)
                    elif isinstance(item, Channel):
                        channel_ids.add(item.id)
            except Exception as err:
                state.problem = (
                    f"corrupt {type(record).__name__} record ending at byte {bounded.pos}: {err}"
                )
                return
            for item in inner:
                if isinstance(item, Header):
                    state.header = item
                elif isinstance(item, (Schema, Channel, Message, Metadata, Attachment)):
                    yield item
            state.readable_bytes = bounded.pos
            if isinstance(record, (DataEnd, Footer)):  # the summary only repeats what we have
                return


@dataclass
class _Content:
    """Everything readable from one MCAP file by a sequential scan."""

    state: _ScanState
    schemas: dict[int, Schema] = field(default_factory=dict)
    channels: dict[int, Channel] = field(default_factory=dict)
    messages: list[Message] = field(default_factory=list)
    metadata: list[Metadata] = field(default_factory=list)


def _scan(path: Path) -> _Content:
    """Sequentially read all complete records of ``path`` (tolerating a truncated tail)."""
    content = _Content(_ScanState(path))
    for record in _scan_records(content.state):
        if isinstance(record, Message):
            content.messages.append(record)
        elif isinstance(record, Channel):
            content.channels.setdefault(record.id, record)
        elif isinstance(record, Schema):
            content.schemas[record.id] = record
        elif isinstance(record, Metadata):
            content.metadata.append(record)
    return content


# -- messages ----------------------------------------------------------------------------------


def _type_name(schema: Schema | None) -> str:
    return schema.name if schema is not None else ""


def _indexed_messages(path: Path, topics: set[str] | None) -> Iterator[BagMessage]:
    f, _size = _open(path)
    with f:
        try:
            reader = SeekingReader(f, validate_crcs=True)
            for schema, channel, message in reader.iter_messages(
                topics=topics, log_time_order=True
            ):
                yield BagMessage(
                    channel.topic,
                    _type_name(schema),
                    message.log_time,
                    message.publish_time,
                    message.data,
                )
        except BagError:
            raise
        except Exception as err:
            raise BagError(path, f"corrupt MCAP file: {type(err).__name__}: {err}") from err


def _scanned_messages(content: _Content, topics: set[str] | None) -> Iterator[BagMessage]:
    for message in sorted(content.messages, key=lambda m: m.log_time):
        channel = content.channels[message.channel_id]
        if topics is not None and channel.topic not in topics:
            continue
        yield BagMessage(
            channel.topic,
            _type_name(content.schemas.get(channel.schema_id)),
            message.log_time,
            message.publish_time,
            message.data,
        )


def _file_messages(path: Path, topics: set[str] | None, strict: bool) -> Iterator[BagMessage]:
    f, size = _open(path)
    with f:
        complete = _has_footer(f, size)
    if complete:
        yield from _indexed_messages(path, topics)
        return
    content = _scan(path)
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
        f, size = _open(file)
        with f:
            if strict and not _has_footer(f, size):
                problem = _complete_prefix(f, size)[1]
                raise BagError(file, f"{problem}; repair it with sliding_force.bag.repair_bag")
    wanted = {topics} if isinstance(topics, str) else None if topics is None else set(topics)
    streams = [_file_messages(file, wanted, strict) for file in files]
    merged: Iterator[BagMessage] = (
        streams[0] if len(streams) == 1 else heapq.merge(*streams, key=lambda m: m.log_time_ns)
    )
    return _decoded(merged, Path(path)) if decode else merged


# -- info --------------------------------------------------------------------------------------


def _ros_distro(records: Iterable[Metadata]) -> str | None:
    for record in records:
        if record.name != "rosbag2":
            continue
        if "ROS_DISTRO" in record.metadata:
            return record.metadata["ROS_DISTRO"]
        try:
            serialized = yaml.safe_load(record.metadata.get("serialized_metadata", ""))
        except yaml.YAMLError:
            continue
        if isinstance(serialized, dict) and serialized.get("ros_distro"):
            return str(serialized["ros_distro"])
    return None


def _file_info(path: Path) -> dict[str, Any]:
    """Summary of one MCAP file: its header, time span and per-channel topics/counts."""
    f, size = _open(path)
    with f:
        complete = _has_footer(f, size)
        summary = None
        if complete:
            try:
                reader = SeekingReader(f, validate_crcs=True)
                header = reader.get_header()
                summary = reader.get_summary()
                distro = _ros_distro(reader.iter_metadata()) if summary else None
            except Exception as err:
                raise BagError(path, f"corrupt MCAP file: {type(err).__name__}: {err}") from err
    if summary is not None and summary.statistics is not None:
        stats = summary.statistics
        counts = dict(stats.channel_message_counts)
        channels, schemas = summary.channels, summary.schemas
        count = stats.message_count
        start = stats.message_start_time if count else None
        end = stats.message_end_time if count else None
        problem = None
    else:
        content = _scan(path)
        header = content.state.header or Header(profile="", library="")
        channels, schemas = content.channels, content.schemas
        counts = {}
        for m in content.messages:
            counts[m.channel_id] = counts.get(m.channel_id, 0) + 1
        count = len(content.messages)
        start = min((m.log_time for m in content.messages), default=None)
        end = max((m.log_time for m in content.messages), default=None)
        distro = _ros_distro(content.metadata)
        problem = content.state.problem
    topics = []
    for cid in sorted(channels):
        channel = channels[cid]
        topics.append(
            {
                "name": channel.topic,
                "type": _type_name(schemas.get(channel.schema_id)),
                "message_count": counts.get(cid, 0),
                "serialization_format": channel.message_encoding,
                "offered_qos_profiles": channel.metadata.get("offered_qos_profiles", ""),
                "type_description_hash": channel.metadata.get("topic_type_hash", ""),
            }
        )
    return {
        "path": path.name,
        "size": size,
        "profile": header.profile,
        "library": header.library,
        "ros_distro": distro,
        "message_count": count,
        "start_time_ns": start,
        "end_time_ns": end,
        "topics": topics,
        "truncated": problem is not None,
        "problem": problem,
    }


def bag_info(path: str | Path) -> dict[str, Any]:
    """What ``ros2 bag info`` reports, read from the MCAP file(s) of a bag folder or file.

    Keys: path, storage_identifier, files (per-file dicts), bag_size (bytes), ros_distro,
    message_count, start_time_ns, end_time_ns, duration_ns (end - start), topics (name, type,
    message_count, serialization_format, offered_qos_profiles, type_description_hash) and
    truncated (True if a file lacks its footer; see files[i]["problem"]) and repaired (what
    repair_bag found wrong, or None: the data may end before the recording did).
    """
    path = Path(path)
    files = [_file_info(f) for f in bag_files(path)]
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
