"""Low-level, sequential access to MCAP files for the bag package (reader, info, repair).

Opening with checks of the size and magic, finding the footer or the last complete record,
and scanning every complete record in file order (a truncated tail is tolerated). Internal
to ``sliding_force.bag``; users read bags with ``reader.read_messages``/``bag_info``.
"""

from __future__ import annotations

import io
import struct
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

from .errors import BagError

MAGIC = b"\x89MCAP0\r\n"
_RECORD_HEADER = struct.Struct("<BQ")  # opcode, record length
_FOOTER_RECORD_SIZE = 9 + 8 + 8 + 4


# -- low-level file access -----------------------------------------------------------------------


def open_mcap(path: Path) -> tuple[IO[bytes], int]:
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


def has_footer(f: IO[bytes], size: int) -> bool:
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


def complete_prefix(f: IO[bytes], size: int) -> tuple[int, str | None]:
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
class ScanState:
    """What a sequential scan of one MCAP file found besides its records."""

    path: Path
    size: int = 0
    header: Header | None = None
    compression: str | None = None  # of the first chunk
    readable_bytes: int = 0  # end of the last record that was read completely
    problem: str | None = None  # why the file is incomplete or damaged; None if it is fine


_Inner = Schema | Channel | Message | Metadata | Attachment


def scan_records(state: ScanState) -> Iterator[_Inner]:
    """Yield the schemas, channels, messages, metadata and attachments of ``state.path``
    in file order (chunks flattened), stopping at a truncated tail or the first bad record.

    A chunk's records are yielded only if the whole chunk decodes and passes its CRC.
    """
    f, size = open_mcap(state.path)
    state.size = size
    with f:
        footer = has_footer(f, size)
        end, state.problem = (size, None) if footer else complete_prefix(f, size)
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
class Content:
    """Everything readable from one MCAP file by a sequential scan."""

    state: ScanState
    schemas: dict[int, Schema] = field(default_factory=dict)
    channels: dict[int, Channel] = field(default_factory=dict)
    messages: list[Message] = field(default_factory=list)
    metadata: list[Metadata] = field(default_factory=list)


def scan(path: Path) -> Content:
    """Sequentially read all complete records of ``path`` (tolerating a truncated tail)."""
    content = Content(ScanState(path))
    for record in scan_records(content.state):
        if isinstance(record, Message):
            content.messages.append(record)
        elif isinstance(record, Channel):
            content.channels.setdefault(record.id, record)
        elif isinstance(record, Schema):
            content.schemas[record.id] = record
        elif isinstance(record, Metadata):
            content.metadata.append(record)
    return content


def type_name(schema: Schema | None) -> str:
    return schema.name if schema is not None else ""


def ros_distro(records: Iterable[Metadata]) -> str | None:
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


def file_info(path: Path) -> dict[str, Any]:
    """Summary of one MCAP file: its header, time span and per-channel topics/counts."""
    f, size = open_mcap(path)
    with f:
        complete = has_footer(f, size)
        summary = None
        if complete:
            try:
                reader = SeekingReader(f, validate_crcs=True)
                header = reader.get_header()
                summary = reader.get_summary()
                distro = ros_distro(reader.iter_metadata()) if summary else None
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
        content = scan(path)
        header = content.state.header or Header(profile="", library="")
        channels, schemas = content.channels, content.schemas
        counts = {}
        for m in content.messages:
            counts[m.channel_id] = counts.get(m.channel_id, 0) + 1
        count = len(content.messages)
        start = min((m.log_time for m in content.messages), default=None)
        end = max((m.log_time for m in content.messages), default=None)
        distro = ros_distro(content.metadata)
        problem = content.state.problem
    topics = []
    for cid in sorted(channels):
        channel = channels[cid]
        topics.append(
            {
                "name": channel.topic,
                "type": type_name(schemas.get(channel.schema_id)),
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
