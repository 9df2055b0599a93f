"""The ``run`` process's own node: subscribes to the suite's topics, rebuilds the time
series of ``simulate`` (one row per sample, ``simulation.COLUMNS``), optionally records.

Stamped messages are matched by sample index (stamp × rate); the unstamped
Float64MultiArray ones (efforts, K̂_e, D_k, true K_e) by arrival order, which is the sample
order because ``run`` starts the plant only after this node is connected.
"""

from __future__ import annotations

import math
import os
import time
from collections.abc import Callable
from typing import Any

import numpy as np
from geometry_msgs.msg import Vector3Stamped, WrenchStamped
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy
from rclpy.serialization import deserialize_message
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64MultiArray, UInt64

from sliding_force.core.schema import CONTROLLER, PLANT
from sliding_force.core.simulation import COLUMNS
from sliding_force.nodes import runtime

# transient-local: receive the history a node published before this reader was matched
QOS = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=5000,
                 reliability=ReliabilityPolicy.RELIABLE,
                 durability=DurabilityPolicy.TRANSIENT_LOCAL)
P, C = f"/{PLANT}", f"/{CONTROLLER}"
# topic -> (type, key in the store, stamped)
TOPICS: dict[str, tuple[type, str, bool]] = {
    runtime.JOINT_STATES: (JointState, "js", True),
    runtime.WRENCH: (WrenchStamped, "Fm", True),
    f"{P}/ground_truth/wrench": (WrenchStamped, "F", True),
    f"{P}/ground_truth/deformation": (Vector3Stamped, "xe", True),
    f"{P}/ground_truth/deformation_rate": (Vector3Stamped, "dxe", True),
    f"{P}/ground_truth/stiffness": (Float64MultiArray, "K", False),
    runtime.EFFORT: (Float64MultiArray, "tau", False),
    f"{C}/state/desired_force": (Vector3Stamped, "Fd", True),
    f"{C}/state/sliding_surface": (Vector3Stamped, "s", True),
    f"{C}/state/estimator_error": (Vector3Stamped, "e", True),
    f"{C}/state/stiffness_estimate": (Float64MultiArray, "Khat", False),
    f"{C}/state/uncertainty_bound": (Float64MultiArray, "Dk", False),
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

    def _decode(self) -> None:
        for cls, key, stamped in self.topics.values():
            msgs = [deserialize_message(b, cls) for b in self.raw[key]]
            if stamped:
                self.store[key] = {runtime.sample_index(m.header.stamp, self.rate): m
                                   for m in msgs}
            else:
                self.store[key] = msgs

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
        self._decode()
        st = self.store
        n = max(st["F"], default=-1) + 1
        nan2, nan4 = (math.nan,) * 2, (math.nan,) * 4

        def v3(key: str, k: int) -> tuple[float, ...]:
            m = st.get(key, {}).get(k) if key in st else None
            if m is None:
                return nan2 if key not in st else ()
            v = m.wrench.force if hasattr(m, "wrench") else m.vector
            return (v.x, v.y)

        def arr(key: str, k: int, size: int) -> tuple[float, ...]:
            if key not in st:
                return (math.nan,) * size
            seq = st[key]
            return tuple(seq[k].data) if k < len(seq) else ()

        rows: list[tuple[float, ...]] = []
        missing = 0
        for k in range(n):
            js = st["js"].get(k) if "js" in st else None
            qdq = ((*js.position[:2], *js.velocity[:2]) if js is not None
                   else (nan4 if "js" not in st else ()))
            row = (k / self.rate, *v3("F", k), *v3("Fm", k), *v3("Fd", k), *v3("xe", k),
                   *v3("dxe", k), *v3("s", k), *arr("tau", k, 2), *qdq, *arr("Khat", k, 4),
                   *arr("Dk", k, 4), *v3("e", k), *arr("K", k, 4))
            if len(row) != len(COLUMNS):
                missing += 1
                continue
            rows.append(row)
        return np.array(rows, dtype=float).reshape(-1, len(COLUMNS)), missing


def open_recorder(path: str) -> Any:
    """A BagWriter with every suite topic added, or None if bag writing is unavailable."""
    try:
        from sliding_force.bag.writer import BagWriter
    except ImportError:
        return None
    writer = BagWriter(path)
    for topic, (cls, _, _) in TOPICS.items():
        writer.add_topic(topic, type_name(cls))
    for topic, cls in EXTRA_RECORDED.items():
        writer.add_topic(topic, type_name(cls))
    return writer
