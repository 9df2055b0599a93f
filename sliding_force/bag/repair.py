"""Repair a bag whose writer died (SIGKILL, power loss): rebuild its MCAP file and metadata.

For each ``.mcap`` file of the bag that lacks its footer, every complete record (all complete
chunks; a partly written chunk is dropped) is copied in file order into a new MCAP file with
summary and indexes, streaming (memory use does not grow with the bag). The new file is
written next to the old one and then atomically renamed over it; the damaged original is
kept as ``<name>.mcap.damaged``. Topics that the old metadata.yaml lists but whose channel
record was lost are re-created (with no messages). Finally ``metadata.yaml`` is regenerated
from the files, with custom_data ``sliding_force.repaired`` saying what was wrong (so `plot`
and `bag info` can say the data are incomplete). Complete files are left untouched; a bag
whose files are complete and whose metadata.yaml already describes them is not written at
all (``intact``), so repairing twice is harmless. A ``.mcap`` path repairs its bag folder,
or the lone file if it is not in one.
"""

from __future__ import annotations

import os
import shutil
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from mcap.records import Attachment, Channel, Message, Metadata, Schema
from mcap.writer import CompressionType, IndexType
from mcap.writer import Writer as McapWriter

from .errors import BagError
from .metadata import (
    METADATA_FILENAME,
    REPAIRED_KEY,
    FileStats,
    TopicStats,
    build_metadata,
    dump_metadata,
    format_qos_profiles,
    read_metadata,
    write_metadata,
)
from .msgdefs import UnknownMessageTypeError, schema_for, type_description_hash
from .scan import ScanState, file_info, has_footer, open_mcap, scan_records
from .writer import PROFILE, library_id

__all__ = ["REPAIRED_KEY", "repair_bag"]

_COMPRESSION = {"zstd": CompressionType.ZSTD, "lz4": CompressionType.LZ4, "": CompressionType.NONE}


def _previous_metadata(bag_dir: Path) -> dict[str, Any] | None:
    """The old metadata.yaml, if it can still be read (it may be stale or damaged)."""
    if not (bag_dir / METADATA_FILENAME).exists():
        return None
    try:
        return read_metadata(bag_dir)
    except BagError:
        return None


def _storage_files(bag_dir: Path, previous: dict[str, Any] | None) -> list[Path]:
    names = (previous or {}).get("relative_file_paths") or []
    listed = [bag_dir / Path(n).name for n in names if isinstance(n, str)]
    files = [f for f in listed if f.is_file()] or sorted(bag_dir.glob("*.mcap"))
    if not files:
        raise BagError(bag_dir, "bag folder holds no .mcap file to repair")
    return files


def _previous_topics(previous: dict[str, Any] | None) -> dict[str, TopicStats]:
    """Topics listed by the old metadata.yaml (the writer lists each topic when adding it)."""
    topics: dict[str, TopicStats] = {}
    for entry in (previous or {}).get("topics_with_message_count") or []:
        meta = entry.get("topic_metadata") if isinstance(entry, dict) else None
        if not isinstance(meta, dict) or not meta.get("name") or not meta.get("type"):
            continue
        qos = meta.get("offered_qos_profiles") or ""
        if isinstance(qos, list):  # version 9 nests the profiles; MCAP wants the string
            qos = format_qos_profiles(qos)
        topics[str(meta["name"])] = TopicStats(
            name=str(meta["name"]),
            type=str(meta["type"]),
            offered_qos_profiles=str(qos),
            type_description_hash=str(meta.get("type_description_hash") or ""),
            serialization_format=str(meta.get("serialization_format") or "cdr"),
        )
    return topics


@dataclass
class _Copier:
    """Copies scanned records into a new MCAP writer, renumbering schemas and channels."""

    writer: McapWriter
    stats: FileStats
    schemas: dict[int, int] = field(default_factory=dict)  # old id -> new id
    schema_names: dict[int, str] = field(default_factory=dict)  # new id -> type name
    channels: dict[int, TopicStats] = field(default_factory=dict)  # new id -> topic
    channel_ids: dict[int, int] = field(default_factory=dict)  # old id -> new id

    def copy(self, record: Schema | Channel | Message | Metadata | Attachment) -> None:
        w = self.writer
        if isinstance(record, Message):
            cid = self.channel_ids[record.channel_id]
            w.add_message(cid, record.log_time, record.data, record.publish_time, record.sequence)
            self.channels[cid].message_count += 1
            self.stats.add(record.log_time)
        elif isinstance(record, Schema):
            if record.id not in self.schemas:
                sid = w.register_schema(record.name, record.encoding, record.data)
                self.schemas[record.id] = sid
                self.schema_names[sid] = record.name
        elif isinstance(record, Channel):
            if record.id not in self.channel_ids:
                sid = self.schemas.get(record.schema_id, 0)
                self.add_channel(
                    TopicStats(
                        name=record.topic,
                        type=self.schema_names.get(sid, ""),
                        offered_qos_profiles=record.metadata.get("offered_qos_profiles", ""),
                        type_description_hash=record.metadata.get("topic_type_hash", ""),
                        serialization_format=record.message_encoding,
                    ),
                    sid,
                    dict(record.metadata),
                    old_id=record.id,
                )
        elif isinstance(record, Metadata):
            if record.name != "rosbag2":  # stale bag metadata; a fresh record is added at the end
                w.add_metadata(record.name, dict(record.metadata))
        else:
            w.add_attachment(
                record.create_time, record.log_time, record.name, record.media_type, record.data
            )

    def add_channel(
        self,
        topic: TopicStats,
        schema_id: int,
        metadata: dict[str, str],
        old_id: int | None = None,
    ) -> None:
        cid = self.writer.register_channel(
            topic.name, topic.serialization_format, schema_id, metadata
        )
        self.channels[cid] = topic
        if old_id is not None:
            self.channel_ids[old_id] = cid

    def add_lost_topic(self, topic: TopicStats) -> None:
        """Re-create a topic known from the old metadata.yaml whose channel was lost."""
        try:
            encoding, text = schema_for(topic.type)
        except UnknownMessageTypeError:
            return  # cannot describe its type in the MCAP file: leave it out
        sid = next((i for i, n in self.schema_names.items() if n == topic.type), None)
        if sid is None:
            sid = self.writer.register_schema(topic.type, encoding, text.encode("utf-8"))
            self.schema_names[sid] = topic.type
        topic.type_description_hash = topic.type_description_hash or type_description_hash(
            topic.type
        )
        metadata = {
            "offered_qos_profiles": topic.offered_qos_profiles,
            "topic_type_hash": topic.type_description_hash,
        }
        self.add_channel(topic, sid, metadata)


@dataclass
class _Rewritten:
    topics: list[TopicStats]
    problem: str | None
    dropped_bytes: int
    damaged_copy: Path


def _rewrite(path: Path, known_topics: dict[str, TopicStats], stats: FileStats) -> _Rewritten:
    """Copy the complete records of the damaged file ``path`` into a new file, swap it in."""
    state = ScanState(path)
    tmp = path.with_name(path.name + ".repair.tmp")
    tmp.unlink(missing_ok=True)
    with open(tmp, "xb") as out:
        copier: _Copier | None = None
        early: list[Schema | Channel | Message | Metadata | Attachment] = []

        def start() -> _Copier:
            compression = _COMPRESSION.get(state.compression or "zstd", CompressionType.ZSTD)
            writer = McapWriter(out, compression=compression, index_types=IndexType.ALL)
            header = state.header
            writer.start(
                profile=header.profile if header else PROFILE,
                library=header.library if header and header.library else library_id(),
            )
            c = _Copier(writer, stats)
            for record in early:
                c.copy(record)
            return c

        for record in scan_records(state):
            if copier is None:
                # records before the first chunk: hold them until its compression is known
                if state.compression is None and not isinstance(record, Message):
                    early.append(record)
                    continue
                copier = start()
            copier.copy(record)
        if copier is None:
            copier = start()
        present = {t.name for t in copier.channels.values()}
        for name, topic in known_topics.items():
            if name not in present:
                copier.add_lost_topic(
                    TopicStats(
                        name,
                        topic.type,
                        topic.offered_qos_profiles,
                        topic.type_description_hash,
                        topic.serialization_format,
                    )
                )
        topics = list(copier.channels.values())
        document = build_metadata([stats], topics)
        copier.writer.add_metadata(
            "rosbag2",
            {"serialized_metadata": dump_metadata(document["rosbag2_bagfile_information"])},
        )
        copier.writer.finish()
        out.flush()
        os.fsync(out.fileno())
    damaged = _unused(path.with_name(path.name + ".damaged"))
    try:
        os.link(path, damaged)  # keep the original under a second name ...
    except OSError:
        shutil.copy2(path, damaged)
    os.replace(tmp, path)  # ... then atomically put the repaired file in its place
    _fsync_dir(path.parent)
    return _Rewritten(topics, state.problem, state.size - state.readable_bytes, damaged)


def _unused(path: Path) -> Path:
    candidate, n = path, 1
    while candidate.exists():
        candidate = path.with_name(f"{path.name}.{n}")
        n += 1
    return candidate


def _fsync_dir(folder: Path) -> None:
    try:
        fd = os.open(folder, os.O_RDONLY)
    except OSError:  # pragma: no cover - directories cannot be opened everywhere
        return
    try:
        os.fsync(fd)
    except OSError:  # pragma: no cover
        pass
    finally:
        os.close(fd)


def _intact_topics(path: Path, stats: FileStats) -> list[TopicStats]:
    info = file_info(path)
    stats.message_count = info["message_count"]
    stats.start_ns, stats.end_ns = info["start_time_ns"], info["end_time_ns"]
    return [
        TopicStats(
            name=t["name"],
            type=t["type"],
            offered_qos_profiles=t["offered_qos_profiles"],
            type_description_hash=t["type_description_hash"],
            serialization_format=t["serialization_format"],
            message_count=t["message_count"],
        )
        for t in info["topics"]
    ]


def repair_bag(path: str | Path) -> dict[str, Any]:
    """Repair the bag folder ``path`` (its .mcap files and metadata.yaml).

    Returns ``{"path", "message_count", "topics": {topic: message count}, "files": [...]}``;
    each file entry has path, repaired (bool), problem (what was wrong, or None),
    dropped_bytes (size of the unreadable tail) and damaged_copy (the kept original, or None).
    Raises BagError, before changing anything, if a file is not MCAP at all.
    """
    bag_dir = Path(path)
    only: Path | None = None
    if bag_dir.is_file() and bag_dir.suffix == ".mcap":  # a file: its folder, or just it
        only, bag_dir = bag_dir, bag_dir.parent
        if not (bag_dir / METADATA_FILENAME).exists():
            return _repair_lone_file(only)
    if not bag_dir.exists():
        raise BagError(bag_dir, "no such bag folder")
    if not bag_dir.is_dir():
        raise BagError(bag_dir, "not a folder or .mcap file; repair_bag expects a bag")
    previous = _previous_metadata(bag_dir)
    files = _storage_files(bag_dir, previous)
    if only is not None and only.resolve() not in {f.resolve() for f in files}:
        raise BagError(only, f"not a storage file of the bag {bag_dir}")
    known_topics = _previous_topics(previous)
    intact: dict[Path, bool] = {}
    for file in files:
        f, size = open_mcap(file)
        with f:
            intact[file] = has_footer(f, size)
    file_stats: list[FileStats] = []
    merged: dict[str, TopicStats] = {}
    entries = []
    for file in files:
        stats = FileStats(path=file.name)
        entry: dict[str, Any] = {"path": file.name, "repaired": not intact[file]}
        if intact[file]:
            topics = _intact_topics(file, stats)
            entry.update(problem=None, dropped_bytes=0, damaged_copy=None)
        else:
            done = _rewrite(file, known_topics, stats)
            topics = done.topics
            entry.update(
                problem=done.problem,
                dropped_bytes=done.dropped_bytes,
                damaged_copy=str(done.damaged_copy),
            )
        file_stats.append(stats)
        entries.append(entry)
        for topic in topics:
            total = merged.setdefault(
                topic.name,
                TopicStats(
                    topic.name,
                    topic.type,
                    topic.offered_qos_profiles,
                    topic.type_description_hash,
                    topic.serialization_format,
                ),
            )
            total.message_count += topic.message_count
    custom = (previous or {}).get("custom_data")
    custom_data = {str(k): str(v) for k, v in custom.items()} if isinstance(custom, dict) else {}
    problems = [f"{e['path']}: {e['problem']}" for e in entries if e["repaired"]]
    if problems:
        custom_data[REPAIRED_KEY] = "; ".join(problems)
    document = build_metadata(file_stats, merged.values(), custom_data=custom_data or None)
    intact_bag = not problems and _same_content(previous, document)
    if not intact_bag:
        write_metadata(bag_dir, document)
    return {
        "path": str(bag_dir),
        "intact": intact_bag,
        "message_count": sum(s.message_count for s in file_stats),
        "topics": {name: t.message_count for name, t in merged.items()},
        "files": entries,
    }


def _same_content(previous: dict[str, Any] | None, document: dict[str, Any]) -> bool:
    """True if the old metadata.yaml already describes the files (names and counts)."""
    if previous is None:
        return False
    new = document["rosbag2_bagfile_information"]

    def counts(info: dict[str, Any]) -> dict[str, Any]:
        return {str((e.get("topic_metadata") or {}).get("name")): e.get("message_count")
                for e in info.get("topics_with_message_count") or [] if isinstance(e, dict)}

    return (previous.get("relative_file_paths") == new["relative_file_paths"]
            and previous.get("message_count") == new["message_count"]
            and counts(previous) == counts(new))


def _repair_lone_file(path: Path) -> dict[str, Any]:
    """A .mcap file outside a bag folder: rewritten if it lacks its footer, else untouched."""
    f, size = open_mcap(path)
    with f:
        complete = has_footer(f, size)
    stats = FileStats(path=path.name)
    if complete:
        topics = _intact_topics(path, stats)
        entry = {"path": path.name, "repaired": False, "problem": None, "dropped_bytes": 0,
                 "damaged_copy": None}
    else:
        done = _rewrite(path, {}, stats)
        topics = done.topics
        entry = {"path": path.name, "repaired": True, "problem": done.problem,
                 "dropped_bytes": done.dropped_bytes, "damaged_copy": str(done.damaged_copy)}
    return {"path": str(path), "intact": complete, "message_count": stats.message_count,
            "topics": {t.name: t.message_count for t in topics}, "files": [entry]}
