"""Our BagWriter against rosbags' Writer (version 9, MCAP) on the same 36 013 raw CDR
messages (a 3 s suite bag): write time (best of 3, s), size (bytes), and each bag read back
by the other reader (docs/bags.md "Why our own writer"). ``COMP=none|zstd|lz4`` sets our
chunk compression; rosbags (a test dependency) writes uncompressed chunks.

    .venv/bin/python bench/bag_writers.py
"""

from __future__ import annotations

import os
import shutil
import tempfile
import time
import warnings
from pathlib import Path

from rosbags.rosbag2 import Reader, StoragePlugin, Writer
from rosbags.typesys import Stores, get_typestore

from sliding_force.bag import BagMessage, read_messages
from sliding_force.bag.suite import write_result_bag
from sliding_force.bag.writer import BagWriter
from sliding_force.core.scenario import load_scenario
from sliding_force.core.simulation import simulate

ROOT = Path(__file__).resolve().parents[1]


def write(kind: str, out: Path, msgs: list[BagMessage], compression: str) -> None:
    types = {m.topic: m.type_name for m in msgs}
    if kind == "ours":
        with BagWriter(out, compression=compression) as w:
            for topic, type_name in types.items():
                w.add_topic(topic, type_name)
            for m in msgs:
                w.write(m.topic, m.data, m.log_time_ns)
        return
    store = get_typestore(Stores.ROS2_JAZZY)
    with Writer(out, version=9, storage_plugin=StoragePlugin.MCAP) as w:
        conns = {t: w.add_connection(t, tn, typestore=store) for t, tn in types.items()}
        for m in msgs:
            w.write(conns[m.topic], m.log_time_ns, m.data)


def main() -> None:
    compression = os.environ.get("COMP", "zstd")
    tmp = Path(tempfile.mkdtemp(prefix="bag_writers_"))
    try:
        sc = load_scenario(ROOT / "config" / "scenarios" / "example1.yaml")
        src = write_result_bag(simulate(sc, duration=3.0), tmp / "src")
        msgs = list(read_messages(src, decode=False))
        print(f"messages={len(msgs)} our_compression={compression}")
        for kind in ("ours", "rosbags"):
            times = []
            for i in range(3):
                t0 = time.perf_counter()
                write(kind, tmp / f"{kind}{i}", msgs, compression)
                times.append(time.perf_counter() - t0)
            size = sum(f.stat().st_size for f in (tmp / f"{kind}0").iterdir())
            print(f"{kind}: write_s={min(times):.3f} size_bytes={size}")
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            ours_reads = sum(1 for _ in read_messages(tmp / "rosbags0"))
        with Reader(tmp / "ours0") as reader:
            rosbags_reads = sum(1 for _ in reader.messages())
        print(f"our_reader_on_rosbags_bag={ours_reads} rosbags_reader_on_ours={rosbags_reads}")
    finally:
        shutil.rmtree(tmp)


if __name__ == "__main__":
    main()
