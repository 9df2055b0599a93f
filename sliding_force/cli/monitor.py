"""The ``run`` process's own node: subscribes to the suite's topics, rebuilds the time
series of ``simulate`` (one row per sample, ``simulation.COLUMNS``), optionally records.

The rows are assembled as from a bag (``bag.suite.assemble``): stamped messages by stamp, the
unstamped Float64MultiArray ones (efforts, K̂_e, D_k, true K_e) by arrival order, which is the
sample order because ``run`` starts the plant only after this node is connected.
"""

from __future__ import annotations

import os
import time
from collections.abc import Callable
from typing import Any

import numpy as np
from geometry_msgs.msg import Vector3Stamped, WrenchStamped
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy
from rclpy.serialization import deserialize_message
from std_msgs.msg import UInt64

from sliding_force.bag.msgdefs import message_class
from sliding_force.bag.suite import SCENARIO_TOPIC, SUITE, assemble, group, scenario_message
from sliding_force.core.scenario import Scenario
from sliding_force.core.schema import CONTROLLER, PLANT
from sliding_force.core.simulation import COLUMNS

# transient-local: receive the history a node published before this reader was matched
QOS = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=5000,
                 reliability=ReliabilityPolicy.RELIABLE,
                 durability=DurabilityPolicy.TRANSIENT_LOCAL)
P, C = f"/{PLANT}", f"/{CONTROLLER}"
# topic -> (type, key in the store, stamped): the suite's topics, as the bags hold them
TOPICS: dict[str, tuple[type, str, bool]] = {
    topic: (message_class(type_name), key, stamped)
    for topic, (type_name, key, stamped, _) in SUITE.items()
}
# What summary() needs (true force, final K̂_e and D_k) plus the efforts (loop closed): the
# default set, light enough not to disturb a realtime loop on 2 cores.
ESSENTIAL = ("F", "tau", "Khat", "Dk")
EXTRA_RECORDED: dict[str, type] = {
    f"{C}/state/force_rate": Vector3Stamped,
    f"{P}/deadline_misses": UInt64,
    f"{C}/reference": WrenchStamped,
}


def type_name(cls: type) -> str:
    return f"{cls.__module__.split('.')[0]}/msg/{cls.__name__}"


class Monitor(Node):
    """Stores what it receives; ``result_rows`` builds the COLUMNS array afterwards."""

    def __init__(self, rate: float, recorder: Any = None, full: bool = False) -> None:
        super().__init__(f"sliding_force_run_{os.getpid()}")
        self.rate = rate
        self.recorder = recorder
        full = full or recorder is not None
        self.topics = {t: v for t, v in TOPICS.items() if full or v[1] in ESSENTIAL}
        self.raw: dict[str, list[bytes]] = {key: [] for _, key, _ in self.topics.values()}
        self.store: dict[str, Any] = {}
        self.subs = []
        for topic, (cls, key, stamped) in self.topics.items():
            self.subs.append(self.create_subscription(
                cls, topic, self._handler(topic, key, stamped), QOS, raw=True))
        if recorder is not None:
            for topic, cls in EXTRA_RECORDED.items():
                self.create_subscription(cls, topic, self._record_only(topic), QOS, raw=True)

    def _handler(self, topic: str, key: str, stamped: bool) -> Callable[[bytes], None]:
        """Raw (CDR) callbacks: no deserialisation while the loop runs."""
        store = self.raw[key]

        def cb(data: bytes) -> None:
            store.append(data)
            if self.recorder is not None:
                self.recorder.write(topic, data, time.time_ns())

        return cb

    @property
    def last_k(self) -> int:
        """Index of the newest sample received (arrival count − 1)."""
        return len(self.raw["F"]) - 1

    def _record_only(self, topic: str) -> Callable[[Any], None]:
        def cb(msg: Any) -> None:
            self.recorder.write(topic, msg, time.time_ns())

        return cb

    def connected(self) -> bool:
        """Every topic of the time series has a publisher."""
        return all(s.get_publisher_count() >= 1 for s in self.subs)

    def loop_closed(self) -> bool:
        return len(self.raw["tau"]) > 0

    def result_rows(self) -> tuple[np.ndarray, int]:
        """(rows in COLUMNS order for every complete sample, number of incomplete samples)."""
        records = [(topic, deserialize_message(b, cls))
                   for topic, (cls, key, _) in self.topics.items() for b in self.raw[key]]
        data = assemble(*group(records))
        cols = [COLUMNS.index(c) for t, (_, key, _) in self.topics.items()
                for c in SUITE[t][3]]
        complete = ~np.isnan(data[:, cols]).any(axis=1)
        return data[complete], int(np.count_nonzero(~complete))


def open_recorder(path: str, scenario: Scenario) -> Any:
    """A BagWriter with every suite topic added and the scenario written, so that `plot`
    gives the same metrics from the bag; None if bag writing is unavailable."""
    try:
        from sliding_force.bag.writer import BagWriter
    except ImportError:
        return None
    writer = BagWriter(path)
    writer.add_topic(SCENARIO_TOPIC, "std_msgs/msg/String")
    writer.write(SCENARIO_TOPIC, scenario_message(scenario), time.time_ns())
    for topic, (cls, _, _) in TOPICS.items():
        writer.add_topic(topic, type_name(cls))
    for topic, cls in EXTRA_RECORDED.items():
        writer.add_topic(topic, type_name(cls))
    return writer
