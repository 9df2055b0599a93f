"""A recorder node: what `ros2 bag record` does, into our rosbag2 MCAP writer.

Subscriptions are raw (CDR bytes straight into the bag, no deserialisation) with a deep
history, and adapt to the publishers as `ros2 bag record` does: reliable if every publisher
is (a lockstep suite is kept whole), else best effort (the sensor-data profile of a realtime
suite); transient-local if every publisher is (their history is recorded too). A topic asked
for by name that has only subscribers so far is subscribed at once, adapted to them. Topics
given relative are resolved as a node resolves them. The log time is the node clock (wall time,
or /clock with use_sim_time); the chunk in progress is flushed once a second so a killed
recorder loses at most about a second (the rest is recovered by `bag repair`).
"""

from __future__ import annotations

import time
from collections.abc import Sequence
from pathlib import Path

from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

from .msgdefs import message_class
from .writer import BagWriter

QOS = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=5000,
                 reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.VOLATILE)


def adapted_qos(endpoints: list) -> QoSProfile:
    """QOS, made best effort / transient-local to match every publisher (TopicEndpointInfo;
    or, before any publisher is known, the subscribers: a publisher they match is reliable
    if they all are reliable, transient-local if they all are)."""
    def every(policy: str, value: object) -> bool:
        return all(getattr(p.qos_profile, policy) == value for p in endpoints)

    return QoSProfile(
        history=HistoryPolicy.KEEP_LAST, depth=QOS.depth,
        reliability=(ReliabilityPolicy.RELIABLE if every("reliability", ReliabilityPolicy.RELIABLE)
                     else ReliabilityPolicy.BEST_EFFORT),
        durability=(DurabilityPolicy.TRANSIENT_LOCAL
                    if every("durability", DurabilityPolicy.TRANSIENT_LOCAL)
                    else DurabilityPolicy.VOLATILE))
SKIP = ("/rosout", "/parameter_events")


class Recorder(Node):
    """Records ``topics`` (or every topic it discovers) into the bag at ``path``."""

    def __init__(self, path: str | Path, topics: Sequence[str] | None = None,
                 duration: float | None = None, chunk_size: int = 1 << 20) -> None:
        super().__init__("sliding_force_recorder")
        self.writer = BagWriter(path, chunk_size=chunk_size)
        self.wanted = [self.resolve_topic_name(t) for t in topics] if topics else None
        self.counts: dict[str, int] = {}
        self.finished: int | None = None
        self.executor_kind = "events"
        self._subs: dict[str, object] = {}
        self._deadline = time.monotonic() + duration if duration else None
        self._discover()
        self.create_timer(0.2, self._discover)
        self.create_timer(1.0, self._flush)

    def _discover(self) -> None:
        """Subscribe to newly advertised topics (all of them, or the wanted ones)."""
        if self._deadline is not None and time.monotonic() >= self._deadline:
            self.finished = 0
            return
        for name, types in self.get_topic_names_and_types():
            if name in self._subs or not types:
                continue
            if self.wanted is not None and name not in self.wanted:
                continue
            if self.wanted is None and (name in SKIP or "/_" in name):
                continue
            endpoints = self.get_publishers_info_by_topic(name)
            if not endpoints:  # seen through a subscriber only
                if self.wanted is None:  # wait for a publisher's QoS
                    continue
                # asked for by name: subscribe now, so the first messages of a publisher
                # that appears later (a lockstep run is over in a fraction of a second) are
                # not lost to the next discovery; its QoS must match these subscribers'
                endpoints = self.get_subscriptions_info_by_topic(name)
                if not endpoints:
                    continue
            type_name = types[0]
            try:
                cls = message_class(type_name)
            except (ImportError, AttributeError, ValueError):
                self.get_logger().warning(f"{name}: type {type_name} unknown here; not recorded")
                self._subs[name] = None
                continue
            self.writer.add_topic(name, type_name)
            self.counts[name] = 0
            self._subs[name] = self.create_subscription(
                cls, name, self._callback(name), adapted_qos(endpoints), raw=True)
            self.get_logger().info(f"recording {name} ({type_name})")

    def _callback(self, topic: str):
        writer, counts, clock = self.writer, self.counts, self.get_clock()

        def cb(data: bytes) -> None:
            writer.write(topic, data, clock.now().nanoseconds)
            counts[topic] += 1

        return cb

    def _flush(self) -> None:
        if not self.writer.closed:
            self.writer.flush()

    def on_shutdown(self) -> None:
        self.writer.close()
        total = sum(self.counts.values())
        print(f"recorded {total} messages into {self.writer.path}", flush=True)
        for topic, n in sorted(self.counts.items()):
            print(f"  {topic}: {n}", flush=True)
