"""Write rosbag2-compatible MCAP bags (a folder with ``<name>_0.mcap`` and ``metadata.yaml``).

The MCAP file uses the ``ros2`` profile: one ``ros2msg`` schema per message type (see
:mod:`sliding_force.bag.msgdefs`), one ``cdr`` channel per topic whose metadata holds
``offered_qos_profiles`` and ``topic_type_hash``, chunked (zstd/lz4/none) and indexed, with a
summary section and a ``rosbag2`` metadata record holding the serialized bag metadata.

Each finished chunk goes straight to the OS (no user-space buffering), so a writer killed with
SIGKILL leaves every completed chunk on disk; :func:`sliding_force.bag.repair.repair_bag`
turns such a file back into a complete bag. ``metadata.yaml`` is written when the bag is
opened, rewritten whenever a topic is added and finalised on :meth:`BagWriter.close`.
"""

from __future__ import annotations

import io
import operator
import os
from dataclasses import dataclass
from pathlib import Path
from types import TracebackType
from typing import Any, Literal

import mcap.writer
from mcap.writer import CompressionType, IndexType
from mcap.writer import Writer as McapWriter

from .cdr import serialize
from .errors import BagError
from .metadata import (
    SERIALIZATION_FORMAT,
    FileStats,
    TopicStats,
    build_metadata,
    default_qos_profiles,
    dump_metadata,
    write_metadata,
)
from .msgdefs import message_class, normalize_type_name, schema_for, type_description_hash

__all__ = ["BagWriter", "Compression", "default_qos_profiles"]

Compression = Literal["zstd", "lz4", "none"]
_COMPRESSION = {
    "zstd": CompressionType.ZSTD,
    "lz4": CompressionType.LZ4,
    "none": CompressionType.NONE,
}
PROFILE = "ros2"


def library_id() -> str:
    """The MCAP header's library string: this package's and mcap-python's versions."""
    try:
        from importlib.metadata import version

        ours = version("sliding_force")
    except Exception:  # version lookup is best effort
        ours = "unknown"
    return f"sliding_force/{ours} (mcap-python/{mcap.writer.__version__})"


class _DirectFile:
    """Write-only file whose writes go straight to the OS (the mcap writer buffers per chunk).

    Deliberately not an ``io.RawIOBase`` so that the mcap writer does not wrap it in a
    ``BufferedWriter``, whose buffer would be lost on SIGKILL.
    """

    def __init__(self, path: Path) -> None:
        self._raw = io.FileIO(path, "xb")
        self._pos = 0

    def write(self, data: bytes | bytearray | memoryview) -> int:
        view = memoryview(data)
        total = len(view)
        while view:
            written = self._raw.write(view)
            if written is None:  # pragma: no cover - only for non-blocking files
                continue
            view = view[written:]
        self._pos += total
        return total

    def tell(self) -> int:
        return self._pos

    def flush(self) -> None:
        """Data is already in the OS; nothing is buffered here."""

    def fsync(self) -> None:
        os.fsync(self._raw.fileno())

    def close(self) -> None:
        self._raw.close()

    @property
    def closed(self) -> bool:
        return self._raw.closed


@dataclass
class _Topic:
    stats: TopicStats
    channel_id: int
    cls: type[Any] | None = None  # message class, resolved on first rclpy message
    sequence: int = 0


class BagWriter:
    """Write one rosbag2 bag folder with a single MCAP file. Not thread-safe.

    ``BagWriter(path)`` creates ``path/`` (refusing a non-empty existing folder or a file)
    holding ``<path.name>_0.mcap`` and ``metadata.yaml``. ``chunk_size`` is the uncompressed
    chunk size in bytes at which a chunk is compressed and written out.

    Use as a context manager; leaving the ``with`` block (also by an exception) closes the bag.
    """

    def __init__(
        self,
        path: str | Path,
        *,
        chunk_size: int = 1024 * 1024,
        compression: Compression = "zstd",
        custom_data: dict[str, str] | None = None,
    ) -> None:
        self.custom_data = custom_data  # metadata.yaml's custom_data (str -> str)
        if compression not in _COMPRESSION:
            raise ValueError(
                f"compression must be one of {sorted(_COMPRESSION)}, got {compression!r}"
            )
        if chunk_size <= 0:
            raise ValueError(f"chunk_size must be > 0 bytes, got {chunk_size}")
        self.path = Path(path)
        self._check_target()
        self.path.mkdir(parents=True, exist_ok=True)
        self.mcap_path = self.path / f"{self.path.name}_0.mcap"
        self.compression: Compression = compression
        self._file = _DirectFile(self.mcap_path)
        self._mcap = McapWriter(
            self._file,  # type: ignore[arg-type]  # duck-typed stream
            chunk_size=chunk_size,
            compression=_COMPRESSION[compression],
            index_types=IndexType.ALL,
            use_chunking=True,
            use_statistics=True,
            use_summary_offsets=True,
        )
        self._mcap.start(profile=PROFILE, library=library_id())
        self._topics: dict[str, _Topic] = {}
        self._schemas: dict[str, int] = {}
        self._file_stats = FileStats(path=self.mcap_path.name)
        self._closed = False
        self._write_metadata_yaml()

    def _check_target(self) -> None:
        if self.path.is_dir():
            entries = sorted(p.name for p in self.path.iterdir())
            if entries:
                shown = ", ".join(entries[:5]) + (", ..." if len(entries) > 5 else "")
                raise BagError(
                    self.path,
                    f"refusing to overwrite: bag folder exists and is not empty ({shown}); "
                    "choose a new path or remove it first",
                )
        elif self.path.exists():
            raise BagError(self.path, "refusing to overwrite: path exists and is not a folder")

    # -- topics ------------------------------------------------------------------------------

    def add_topic(self, name: str, type_name: str, qos: str | None = None) -> int:
        """Register topic ``name`` of ``type_name`` ("pkg/msg/Type"); returns its channel id.

        ``qos`` is the offered_qos_profiles YAML string (see :func:`default_qos_profiles`,
        the default). Adding the same topic again with the same type is a no-op.
        """
        self._check_open()
        type_name = normalize_type_name(type_name)
        existing = self._topics.get(name)
        if existing is not None:
            if existing.stats.type != type_name:
                raise ValueError(
                    f"topic {name!r} already added with type {existing.stats.type}, not {type_name}"
                )
            return existing.channel_id
        if not name.startswith("/"):
            raise ValueError(f"topic name must be absolute (start with '/'), got {name!r}")
        qos = default_qos_profiles() if qos is None else qos
        stats = TopicStats(
            name=name,
            type=type_name,
            offered_qos_profiles=qos,
            type_description_hash=type_description_hash(type_name),
        )
        build_metadata([], [stats])  # validates the qos string before anything is written
        schema_id = self._schemas.get(type_name)
        if schema_id is None:
            encoding, text = schema_for(type_name)
            schema_id = self._mcap.register_schema(type_name, encoding, text.encode("utf-8"))
            self._schemas[type_name] = schema_id
        channel_id = self._mcap.register_channel(
            name,
            SERIALIZATION_FORMAT,
            schema_id,
            {"offered_qos_profiles": qos, "topic_type_hash": stats.type_description_hash},
        )
        self._topics[name] = _Topic(stats=stats, channel_id=channel_id)
        self._write_metadata_yaml()
        return channel_id

    # -- messages ----------------------------------------------------------------------------

    def write(
        self,
        topic: str,
        message: Any,
        log_time_ns: int,
        publish_time_ns: int | None = None,
    ) -> None:
        """Append one message: an rclpy message object or already-serialized CDR bytes.

        Messages are serialized with :func:`sliding_force.bag.cdr.serialize`; bytes are
        written as given.

        ``log_time_ns`` (receive time) and ``publish_time_ns`` (defaults to ``log_time_ns``)
        are integer ns since the epoch (or any fixed origin), >= 0.
        """
        if self._closed:
            self._check_open()
        entry = self._topics.get(topic)
        if entry is None:
            raise KeyError(f"topic {topic!r} was not added; call add_topic() first")
        if isinstance(message, bytes):
            data = message
        elif isinstance(message, (bytearray, memoryview)):
            data = bytes(message)
        else:
            if type(message) is not entry.cls:
                self._check_message_type(entry, message)
            data = serialize(message)
        if not isinstance(log_time_ns, int):
            log_time_ns = operator.index(log_time_ns)  # numpy ints yes, floats no
        if publish_time_ns is None:
            publish_time_ns = log_time_ns
        elif not isinstance(publish_time_ns, int):
            publish_time_ns = operator.index(publish_time_ns)
        if log_time_ns < 0 or publish_time_ns < 0:
            raise ValueError(f"times must be >= 0 ns, got {log_time_ns}, {publish_time_ns}")
        entry.sequence += 1
        self._mcap.add_message(
            entry.channel_id, log_time_ns, data, publish_time_ns, entry.sequence & 0xFFFFFFFF
        )
        entry.stats.message_count += 1
        self._file_stats.add(log_time_ns)

    def _check_message_type(self, entry: _Topic, message: Any) -> None:
        expected = message_class(entry.stats.type)
        if not isinstance(message, expected):
            raise TypeError(
                f"topic {entry.stats.name!r} has type {entry.stats.type}, "
                f"got {type(message).__module__}.{type(message).__qualname__}"
            )
        entry.cls = type(message)

    def flush(self, *, fsync: bool = False) -> None:
        """Write out the chunk in progress (if any); ``fsync`` also forces it to the disk."""
        self._check_open()
        self._mcap.flush()
        if fsync:
            self._file.fsync()

    # -- closing -----------------------------------------------------------------------------

    @property
    def message_count(self) -> int:
        """Messages written so far."""
        return self._file_stats.message_count

    @property
    def closed(self) -> bool:
        """True once :meth:`close` has run."""
        return self._closed

    def metadata(self) -> dict[str, Any]:
        """The metadata document describing what has been written so far."""
        return build_metadata([self._file_stats], [t.stats for t in self._topics.values()],
                              custom_data=self.custom_data)

    def close(self) -> None:
        """Finish the MCAP file (summary, indexes) and write the final metadata.yaml."""
        if self._closed:
            return
        self._closed = True
        try:
            document = self.metadata()
            # rosbag2 (Jazzy) stores the bag metadata in the MCAP file too.
            self._mcap.add_metadata(
                "rosbag2",
                {"serialized_metadata": dump_metadata(document["rosbag2_bagfile_information"])},
            )
            self._mcap.finish()
            self._file.fsync()
        finally:
            self._file.close()
        write_metadata(self.path, document)

    def _check_open(self) -> None:
        if self._closed:
            raise BagError(self.mcap_path, "bag writer is closed")

    def _write_metadata_yaml(self) -> None:
        write_metadata(self.path, self.metadata())

    def __enter__(self) -> BagWriter:
        return self

    def __exit__(
        self,
        exc_type: type[BaseException] | None,
        exc: BaseException | None,
        tb: TracebackType | None,
    ) -> None:
        self.close()

    def __repr__(self) -> str:
        state = "closed" if self._closed else "open"
        return f"BagWriter({str(self.path)!r}, {len(self._topics)} topics, {state})"
