"""Write/read throughput of BagWriter and read_messages for small messages.

Run: ``python -m sliding_force.bag.bench [messages per topic]`` (needs AMENT_PREFIX_PATH).
"""

from __future__ import annotations

import sys
import tempfile
import time
from pathlib import Path

from geometry_msgs.msg import WrenchStamped
from sensor_msgs.msg import JointState

from .reader import read_messages
from .writer import BagWriter, Compression

__all__ = ["measure"]


def measure(
    folder: str | Path, n: int = 20_000, compression: Compression = "zstd"
) -> dict[str, float]:
    """Write ``n`` JointState + ``n`` WrenchStamped messages (one thread) and read them back.

    Returns messages/s for writing (incl. serialization and close) and for reading
    (raw and decoded), and the file size in bytes.
    """
    bag = Path(folder) / "bench"
    joint = JointState()
    joint.name = ["shoulder", "elbow"]
    joint.header.frame_id = "base"
    wrench = WrenchStamped()
    wrench.header.frame_id = "tool0"
    t0 = 1_700_000_000_000_000_000
    start = time.perf_counter()
    with BagWriter(bag, compression=compression) as writer:
        writer.add_topic("/joint_states", "sensor_msgs/msg/JointState")
        writer.add_topic("/wrench", "geometry_msgs/msg/WrenchStamped")
        for i in range(n):
            t = t0 + i * 1_000_000
            joint.header.stamp.sec, joint.header.stamp.nanosec = divmod(t, 1_000_000_000)
            joint.position = [0.001 * i, -0.002 * i]
            joint.velocity = [0.1, 0.2]
            writer.write("/joint_states", joint, t)
            wrench.header.stamp = joint.header.stamp
            wrench.wrench.force.z = -0.01 * i
            writer.write("/wrench", wrench, t + 500_000)
    write_s = time.perf_counter() - start
    start = time.perf_counter()
    raw = sum(1 for _ in read_messages(bag, decode=False))
    raw_s = time.perf_counter() - start
    start = time.perf_counter()
    decoded = sum(1 for _ in read_messages(bag))
    decoded_s = time.perf_counter() - start
    assert raw == decoded == 2 * n, (raw, decoded, n)
    return {
        "messages": 2.0 * n,
        "write_msgs_per_s": 2 * n / write_s,
        "read_raw_msgs_per_s": raw / raw_s,
        "read_decoded_msgs_per_s": decoded / decoded_s,
        "file_bytes": float(writer.mcap_path.stat().st_size),
    }


def main(argv: list[str] | None = None) -> None:
    """Print the throughput for each chunk compression."""
    args = sys.argv[1:] if argv is None else argv
    n = int(args[0]) if args else 20_000
    for compression in ("zstd", "lz4", "none"):
        with tempfile.TemporaryDirectory() as tmp:
            r = measure(tmp, n, compression)  # type: ignore[arg-type]
        print(
            f"{compression:>4}: {r['messages']:.0f} msgs  write {r['write_msgs_per_s']:,.0f}/s  "
            f"read raw {r['read_raw_msgs_per_s']:,.0f}/s  "
            f"read decoded {r['read_decoded_msgs_per_s']:,.0f}/s  "
            f"file {r['file_bytes'] / 1024:,.0f} KiB"
        )


if __name__ == "__main__":
    main()
