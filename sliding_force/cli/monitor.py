"""The ``run`` process's own node: subscribes to the suite's topics, streams them into the
recorder (raw CDR, as they come) and into the metrics, in bounded memory.

The rows are assembled as from a bag (``bag.suite.RowAssembler``): stamped messages by stamp,
the unstamped Float64MultiArray ones (efforts, K̂_e, D_k, true K_e) by arrival order, which is
the sample order because ``run`` starts the plant only after this node is connected. Complete
rows go to a ``SummaryStream`` every ``FLUSH_ROWS`` rows; only with ``full`` (tests) are they
also kept. So the process's memory does not grow with the run's length. Its QoS follows the
suite's (docs/nodes.md): lockstep reliable and transient-local, so every sample is kept;
realtime best effort, which every publisher of a sensor stream offers. With ``namespace`` it
listens to the suite there (`run --namespace`).
"""

from __future__ import annotations

import os
import time
from collections.abc import Callable
from typing import Any

import numpy as np
from builtin_interfaces.msg import Time
from geometry_msgs.msg import Vector3Stamped, WrenchStamped
from rclpy.node import Node
from rclpy.serialization import deserialize_message
from std_msgs.msg import String, UInt64
from visualization_msgs.msg import MarkerArray

from sliding_force.bag.cdr import serialize
from sliding_force.bag.msgdefs import message_class
from sliding_force.bag.suite import (
    EPOCH_TOPIC,
    SCENARIO_TOPIC,
    SUITE,
    RowAssembler,
    effort_answer,
    in_namespace,
    payload,
    raw_payload,
    scenario_message,
)
from sliding_force.core.scenario import Scenario
from sliding_force.core.schema import CONTROLLER, PLANT
from sliding_force.core.summary import COLUMNS, SummaryStream
from sliding_force.nodes.runtime import LATCHED_QOS, profile

# lockstep: reliable, transient-local (the history a node published before this reader was
# matched); realtime: best effort, volatile (what the sensor-data profile offers)
QOS = {"lockstep": profile(5000, reliable=True, latched=True),
       "realtime": profile(5000, reliable=False, latched=False)}
P, C = f"/{PLANT}", f"/{CONTROLLER}"
# topic -> (type, key in the store, stamped): the suite's topics, as the bags hold them
TOPICS: dict[str, tuple[type, str, bool]] = {
    topic: (message_class(type_name), key, stamped)
    for topic, (type_name, key, stamped, _) in SUITE.items()
}
# What summary() needs (true force, the desired force asked, ẋ_e for the environment's
# oscillation, final K̂_e and D_k) plus the efforts (loop closed, the effort's
# peak-to-peak): the set listened to unless recording or ``full`` (and the true K_e under a
# stiffness step); assembled: these, with the true K_e when recording, every topic with
# ``full`` (light on a realtime loop: a diagnostic topic costs its node ~20 µs a sample).
ESSENTIAL = ("F", "Fd", "dxe", "tau", "Khat", "Dk")
LOOP_METRICS = ("K",)
MAX_PENDING = 5000  # samples waiting for their other halves (RowAssembler bound; QoS depth)
FLUSH_ROWS = 200  # complete rows handed to the summary at a time
# topic -> (type, QoS): "suite" a sensor-like stream of the suite (the mode's profile),
# "any" anyone may publish it (best effort), "latched" state-like (reliable, transient-local)
EXTRA_RECORDED: dict[str, tuple[type, str]] = {
    f"{C}/state/force_rate": (Vector3Stamped, "suite"),
    f"{P}/deadline_misses": (UInt64, "any"),
    f"{C}/reference": (WrenchStamped, "any"),
    f"{P}/markers": (MarkerArray, "suite"),
    "/robot_description": (String, "latched"),
}


def type_name(cls: type) -> str:
    return f"{cls.__module__.split('.')[0]}/msg/{cls.__name__}"


class Monitor(Node):
    """Records what it receives and folds it into ``stream`` (the metrics); with ``full`` it
    also keeps the time series (``finish``)."""

    def __init__(self, scenario: Scenario, recorder: Any = None, full: bool = False,
                 mode: str = "lockstep", namespace: str = "/") -> None:
        super().__init__(f"sliding_force_run_{os.getpid()}")
        self.recorder = recorder
        self.full = full
        listen = full or recorder is not None
        # after a stiffness step the truth is no longer the scenario's K_e: take it from the
        # plant (a step set live during a run that does not record is not seen)
        truth = ("K",) if scenario.faults.stiffness_step_time >= 0.0 else ()
        self.topics = {t: v for t, v in TOPICS.items()
                       if listen or v[1] in ESSENTIAL or v[1] in truth}
        keys = (*ESSENTIAL, *truth, *(LOOP_METRICS if recorder is not None else ()))
        assembled = {t: v for t, v in self.topics.items() if full or v[1] in keys}
        self.received: dict[str, int] = {key: 0 for _, key, _ in self.topics.values()}
        # rows wait for the plant's epoch (their time is the stamp's offset from it)
        self.assembler = RowAssembler((v[1] for v in assembled.values()), MAX_PENDING,
                                      epoch_ns=None)
        self.check = [COLUMNS.index(c) for t in assembled for c in SUITE[t][3]]
        self.force_cols = [COLUMNS.index("F_x"), COLUMNS.index("F_y")]
        self.stream = SummaryStream(scenario)
        self.kept: list[np.ndarray] = []
        self.incomplete = 0
        self.max_held = 0  # the largest the assembler's buffer got (rows and messages)
        self.subs = []
        qos = QOS[mode]
        for topic, (cls, key, stamped) in self.topics.items():
            decode = cls if topic in assembled else None
            name = in_namespace(topic, namespace)
            self.subs.append(self.create_subscription(
                cls, name, self._handler(name, key, stamped, decode), qos, raw=True))
        self.epoch_topic = in_namespace(EPOCH_TOPIC, namespace)
        self.create_subscription(Time, self.epoch_topic, self._on_epoch, LATCHED_QOS)
        if recorder is not None:
            profiles = {"suite": qos, "any": QOS["realtime"], "latched": LATCHED_QOS}
            for topic, (cls, kind) in EXTRA_RECORDED.items():
                name = in_namespace(topic, namespace)
                self.create_subscription(cls, name, self._record_only(name), profiles[kind],
                                         raw=True)

    def _on_epoch(self, msg: Time) -> None:
        if self.recorder is not None:
            self.recorder.write(self.epoch_topic, serialize(msg), time.time_ns())
        self.assembler.set_epoch(msg.sec * 1_000_000_000 + msg.nanosec)

    def _handler(self, topic: str, key: str, stamped: bool,
                 cls: type | None) -> Callable[[bytes], None]:
        """Raw (CDR) callbacks: recorded as received; assembled if ``cls`` is given."""
        rows = self.assembler

        def cb(data: bytes) -> None:
            self.received[key] += 1
            if self.recorder is not None:
                self.recorder.write(topic, data, time.time_ns())
            if cls is None:
                return
            got = raw_payload(key, data)
            if got is None:  # not little-endian CDR: the general decoder
                msg = deserialize_message(data, cls)
                s = msg.header.stamp if stamped else None
                got = (effort_answer(msg) if key == "tau" else
                       None if s is None else s.sec * 1_000_000_000 + s.nanosec,
                       payload(key, msg))
            rows.add(key, *got)
            if key == rows.base:  # once a sample
                self.max_held = max(self.max_held, rows.held())
            if len(rows.ready) >= FLUSH_ROWS:
                self._flush(rows.take())

        return cb

    def _flush(self, rows: np.ndarray) -> None:
        complete = ~np.isnan(rows[:, self.check]).any(axis=1)
        self.incomplete += int(np.count_nonzero(~complete))
        # the force metrics need only the true force: a sample the controller never answered
        # (sensor delay filling, dropout, the last one) still counts, as in ``simulate``
        self.stream.add(rows[~np.isnan(rows[:, self.force_cols]).any(axis=1)])
        if self.full:
            self.kept.append(rows[complete])

    @property
    def last_k(self) -> int:
        """Index of the newest sample received (arrival count − 1)."""
        return self.received["F"] - 1

    def _record_only(self, topic: str) -> Callable[[Any], None]:
        def cb(msg: Any) -> None:
            self.recorder.write(topic, msg, time.time_ns())

        return cb

    def arrived(self) -> dict[str, int]:
        """Messages received per topic (as subscribed)."""
        return {sub.topic_name: self.received[self.topics[t][1]]
                for sub, t in zip(self.subs, self.topics, strict=True)}

    def connected(self) -> bool:
        """Every topic of the time series has a publisher."""
        return all(s.get_publisher_count() >= 1 for s in self.subs)

    def loop_closed(self) -> bool:
        return self.received["tau"] > 0

    def finish(self) -> np.ndarray:
        """Hand every held sample to the summary; the kept rows (``full``), else none."""
        self._flush(self.assembler.take(finish=True))
        return np.concatenate([np.empty((0, len(COLUMNS))), *self.kept])


def undelivered(arrived: dict[str, int], published: dict[str, int]) -> dict[str, list[int]]:
    """The topics of which fewer messages arrived than their node published (the nodes'
    summaries say how many): topic -> [arrived, published]. Topics this process did not
    listen to are left out."""
    return {t: [arrived[t], n] for t, n in published.items() if t in arrived and arrived[t] < n}


def open_recorder(path: str, scenario: Scenario, namespace: str = "/") -> Any:
    """A BagWriter with every suite topic (in ``namespace``) added and the scenario written,
    so that `plot` gives the same metrics from the bag; None if bag writing is unavailable."""
    try:
        from sliding_force.bag.writer import BagWriter
    except ImportError:
        return None
    writer = BagWriter(path)
    scenario_topic = in_namespace(SCENARIO_TOPIC, namespace)
    writer.add_topic(scenario_topic, "std_msgs/msg/String")
    writer.write(scenario_topic, scenario_message(scenario), time.time_ns())
    for topic, type_ in recorded_topics(namespace).items():
        writer.add_topic(topic, type_)
    writer.add_topic(in_namespace(EPOCH_TOPIC, namespace), "builtin_interfaces/msg/Time")
    return writer


def recorded_topics(namespace: str = "/") -> dict[str, str]:
    """Every topic the monitor records (in ``namespace``) and its type name."""
    return {in_namespace(topic, namespace): type_name(cls)
            for topic, (cls, *_rest) in (*TOPICS.items(), *EXTRA_RECORDED.items())}


class Sinks:
    """Several recorder-like sinks (``write(topic, data, log_time_ns)``, ``close()``) as one:
    the bag of ``--record`` and the WebSocket of ``--foxglove``."""

    def __init__(self, *sinks: Any) -> None:
        self.sinks = [s for s in sinks if s is not None]

    def write(self, topic: str, data: Any, log_time_ns: int) -> None:
        for s in self.sinks:
            s.write(topic, data, log_time_ns)

    def close(self) -> None:
        for s in self.sinks:
            s.close()
