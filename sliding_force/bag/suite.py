"""The suite's topics in a bag: rebuild the time series (one row per sample,
``summary.COLUMNS``) from any bag of the suite (bag/headless.py writes a headless run with
them). No kernel here: `run`'s monitor assembles its rows with it without numba.

A run's scenario travels with it on ``/sliding_force/scenario`` (std_msgs/String, YAML of the
validated dotted values plus ``name`` and ``claims``), so `plot` can print the same metrics
as `simulate` from the bag alone. The plant's epoch (``/plant_sim/epoch``, the stamp of
sample 0) gives the model time of a stamp: 0 in lockstep and in `simulate` bags (stamps are
model time, as in every bag before the epoch existed), the ROS time of sample 0 in a
realtime recording.
"""

from __future__ import annotations

import math
import warnings
from collections import deque
from collections.abc import Iterable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import yaml
from std_msgs.msg import String

from sliding_force.core.scenario import Scenario, build_scenario, validate_values
from sliding_force.core.schema import CONTROLLER, NODE_SPECS, PLANT
from sliding_force.core.summary import COLUMNS, SimResult
from sliding_force.messages import NO_ANSWER, answer_ns

from . import cdr
from .errors import BagTruncatedWarning
from .reader import BagError, read_messages, repaired_note

P, C = f"/{PLANT}", f"/{CONTROLLER}"
SCENARIO_TOPIC = "/sliding_force/scenario"
EPOCH_TOPIC = f"{P}/epoch"  # builtin_interfaces/msg/Time: the stamp of sample 0 (latched)
# topic -> (type name, key, stamped, COLUMNS it fills)
SUITE: dict[str, tuple[str, str, bool, tuple[str, ...]]] = {
    "/joint_states": ("sensor_msgs/msg/JointState", "js", True, ("q_1", "q_2", "dq_1", "dq_2")),
    "/ft_sensor/wrench": ("geometry_msgs/msg/WrenchStamped", "Fm", True, ("Fm_x", "Fm_y")),
    "/effort_controller/commands": ("std_msgs/msg/Float64MultiArray", "tau", False,
                                    ("tau_1", "tau_2")),
    f"{P}/ground_truth/wrench": ("geometry_msgs/msg/WrenchStamped", "F", True, ("F_x", "F_y")),
    f"{P}/ground_truth/deformation": ("geometry_msgs/msg/Vector3Stamped", "xe", True,
                                      ("xe_x", "xe_y")),
    f"{P}/ground_truth/deformation_rate": ("geometry_msgs/msg/Vector3Stamped", "dxe", True,
                                           ("dxe_x", "dxe_y")),
    f"{P}/ground_truth/stiffness": ("std_msgs/msg/Float64MultiArray", "K", False,
                                    ("K_11", "K_12", "K_21", "K_22")),
    f"{P}/ground_truth/contact": ("geometry_msgs/msg/Vector3Stamped", "contact", True,
                                  ("contact_x", "contact_y")),
    f"{C}/state/task": ("geometry_msgs/msg/Vector3Stamped", "task", True,
                        ("task_phase", "task_losses")),
    f"{C}/state/desired_force": ("geometry_msgs/msg/Vector3Stamped", "Fd", True,
                                 ("Fd_x", "Fd_y")),
    f"{C}/state/sliding_surface": ("geometry_msgs/msg/Vector3Stamped", "s", True,
                                   ("s_x", "s_y")),
    f"{C}/state/estimator_error": ("geometry_msgs/msg/Vector3Stamped", "e", True,
                                   ("e_x", "e_y")),
    f"{C}/state/stiffness_estimate": ("std_msgs/msg/Float64MultiArray", "Khat", False,
                                      ("Khat_11", "Khat_12", "Khat_21", "Khat_22")),
    f"{C}/state/uncertainty_bound": ("std_msgs/msg/Float64MultiArray", "Dk", False,
                                     ("Dk_11", "Dk_12", "Dk_21", "Dk_22")),
}
FRAME = "ft_sensor"
# what viewers read (not part of the time series): the plant's markers, the arm's URDF
MARKERS_TOPIC, DESCRIPTION_TOPIC = f"{P}/markers", "/robot_description"
WALL_CLOCK_KEY = "sliding_force.wall_clock_ns"  # custom_data of simulate bags: when made


def in_namespace(topic: str, namespace: str = "/") -> str:
    """A suite topic (as in SUITE, root namespace) as the nodes resolve it in ``namespace``:
    ``/joint_states`` in ``arm1`` is ``/arm1/joint_states`` (`run --namespace`)."""
    ns = namespace.strip("/")
    return f"/{ns}{topic}" if ns else topic


# What summary()'s metrics read: SUITE keys (any one will do) and what is lost without them.
NEEDS: tuple[tuple[tuple[str, ...], str], ...] = (
    (("F", "Fm"), "force metrics"),
    (("dxe",), "environment oscillation"),
    (("tau",), "effort peak-to-peak"),
    (("Khat",), "K̂_e error"),
)
BY_NAME_NODE = {s.name: s for s in NODE_SPECS}
TOPIC_OF = {key: topic for topic, (_, key, _, _) in SUITE.items()}


def scenario_message(scenario: Scenario, outcome: dict[str, Any] | None = None) -> String:
    """The scenario as YAML; ``outcome`` ({"diverged_at_s", "reason"}) if already known."""
    doc = {"name": scenario.name, "claims": scenario.claims,
           "values": {k: list(v) if isinstance(v, tuple) else v
                      for k, v in scenario.values.items()}}
    if outcome is not None:
        doc["outcome"] = outcome
    return String(data=yaml.safe_dump(doc, sort_keys=True))


def metric_gaps(counts: dict[str, int], samples: int | None = None, sliding: bool = True,
                unseen: int = 0) -> list[str]:
    """What the metrics of a suite bag lack, from message counts per topic: a needed topic
    with no messages, or with fewer than ``samples`` (default: the most of the wrench and
    joint-state topics). [] for a bag holding no suite topic at all. The controller's topics
    may lack the ``unseen`` last samples: a sensor delay of that many periods keeps them
    from the controller (they hold the last effort)."""
    if not any(counts.get(t) for t in (*SUITE, SCENARIO_TOPIC)):
        return []
    have = {key: counts.get(topic, 0) for key, topic in TOPIC_OF.items()}
    n = samples if samples is not None else max(have["F"], have["Fm"], have["js"])
    out = []
    for keys, what in NEEDS:
        if keys == ("Khat",) and not sliding:
            continue
        got = max(have[k] for k in keys)
        names = " or ".join(TOPIC_OF[k] for k in keys)
        owed = n - unseen if keys in (("tau",), ("Khat",)) else n
        if got == 0:
            out.append(f"no {names} messages: no {what}")
        elif got < owed:
            out.append(f"{names}: {got} messages for {n} samples: {what} from part of the run")
    return out


def payload(key: str, msg: Any) -> tuple[float, ...]:
    """The values a decoded suite message gives its COLUMNS (SUITE key ``key``)."""
    if key == "js":
        return (*msg.position[:2], *msg.velocity[:2])
    if hasattr(msg, "wrench"):
        return (msg.wrench.force.x, msg.wrench.force.y)
    if hasattr(msg, "vector"):
        return (msg.vector.x, msg.vector.y)
    return tuple(msg.data)


def raw_payload(key: str, data: bytes) -> tuple[int | None, tuple[float, ...]] | None:
    """(header stamp in ns or None, payload) of a suite message read straight from
    little-endian CDR (1–5 µs instead of 50–110 µs for ``deserialize_message``); None for
    another encoding.
    ``test_run_stream.py`` checks it against ``payload(deserialize_message(...))``."""
    if data[:2] != cdr.LE:
        return None
    if key == "tau":  # the effort: the stamp of the sample its label says it answers
        return answer_ns(cdr.array_label(data)), cdr.float64_array(data)
    if not KEYS[key][0]:
        return None, cdr.float64_array(data)
    if key != "js":  # force / vector x, y
        sec, nsec, x, y = cdr.stamped_xy(data)
        return sec * 1_000_000_000 + nsec, (x, y)
    sec, nsec, q, dq = cdr.joint_state(data, 2)  # position[:2], velocity[:2]
    return sec * 1_000_000_000 + nsec, q + dq


# key -> (stamped, COLUMNS indices it fills)
KEYS: dict[str, tuple[bool, list[int]]] = {
    key: (stamped, [COLUMNS.index(c) for c in cols]) for _, key, stamped, cols in SUITE.values()
}
BASES = ("F", "Fm", "js")  # the topic whose stamps define the samples, in order of preference
# at the end, a sample without its effort holds the previous one, as the plant did: the last
# samples of a run with a sensor delay, which the controller never sees (their F_d stays
# NaN: nothing was asked for them, and the metrics judge only what was)
HELD = ("tau",)


def effort_answer(msg: Any) -> int | None:
    """:func:`messages.answer_ns` of a decoded effort (Float64MultiArray)."""
    dims = msg.layout.dim
    return answer_ns(dims[0].label) if dims else None


class RowAssembler:
    """Rows in COLUMNS order built as the suite's messages come, in bounded memory.

    The samples are the stamps of the true force (without it the sensor's, else the joint
    states'); stamped topics join a sample by stamp, the unstamped (Float64MultiArray) ones by
    arrival order (the nodes publish one per sample, in order). A sample leaves (``take``)
    once every key has its value or can no longer get it (a later stamp came on that topic),
    or when more than ``max_pending`` samples wait; missing values are NaN. So at most
    ``max_pending`` samples, and about as many messages per key, are held whatever the run's
    length (``max_pending=None``: no bound, for a whole bag). Without ground truth the true
    force columns repeat the sensor's. An effort whose label names no sample, or one already
    answered (the controller's safe, idle and shutdown efforts), answers nothing and is left
    out; at the end (``take(finish=True)``) a sample left without an effort holds the
    previous one (:data:`HELD`). A row's time is its stamp's offset from ``epoch_ns``
    (the plant's epoch); with ``epoch_ns=None`` rows wait for :meth:`set_epoch` (at most
    ``max_pending`` samples: then the first waiting stamp is taken as the epoch).
    """

    def __init__(self, keys: Iterable[str], max_pending: int | None = 2000,
                 epoch_ns: int | None = 0) -> None:
        keys = set(keys)
        self.base = next((k for k in BASES if k in keys), None)
        if self.base is None:
            raise ValueError(f"no sample topic among {sorted(keys)} (need one of {BASES})")
        self.max_pending = max_pending
        self.stamped: dict[str, dict[int, tuple[float, ...]]] = {
            k: {} for k in keys if KEYS[k][0] and k != self.base}
        self.latest = dict.fromkeys(self.stamped, -1)  # newest stamp seen per stamped key
        self.ordered: dict[str, deque[tuple[float, ...]]] = {
            k: deque() for k in keys if not KEYS[k][0]}
        self.owed = dict.fromkeys(self.ordered, 0)  # values of samples that left without them
        self.pending: deque[tuple[int, tuple[float, ...]]] = deque()  # base (stamp, payload)
        self.last_base = self.last_emitted = -1
        self.ready: list[np.ndarray] = []
        self.copy_sensor = "F" not in keys and "Fm" in keys
        self.epoch_ns = epoch_ns
        self.answered: dict[str, int] = {}  # ordered key -> newest stamp an effort answered
        self.non_answers = 0  # efforts that answered nothing (safe, idle, shutdown)
        self._held: dict[str, tuple[float, ...]] = {}  # HELD key -> its last value
        self.dropped = 0  # messages that matched no sample (out of order, beyond the bound)

    def add(self, key: str, stamp: int | None, payload: tuple[float, ...]) -> None:
        """One message: its SUITE key, header stamp (ns; None if unstamped), payload."""
        if key == self.base:
            if stamp <= self.last_base:
                self.dropped += 1
                return
            self.last_base = stamp
            self.pending.append((stamp, payload))
        elif key in self.stamped:
            self.latest[key] = max(self.latest[key], stamp)
            held = self.stamped[key]
            if stamp <= self.last_emitted or (
                    self.max_pending is not None and len(held) >= 2 * self.max_pending):
                self.dropped += 1  # its sample left without it, or too far ahead
                return
            held[stamp] = payload
        elif key in self.ordered:
            if stamp is not None:  # an effort that names the sample it answers
                if stamp == NO_ANSWER or stamp <= self.answered.get(key, NO_ANSWER):
                    self.non_answers += 1
                    return
                self.answered[key] = stamp
            queue = self.ordered[key]
            if self.owed[key]:  # the value of a sample that already left without it
                self.owed[key] -= 1
                self.dropped += 1
                return
            if self.max_pending is not None and len(queue) >= 2 * self.max_pending:
                self.dropped += 1
                return
            queue.append(payload)
        self._emit(False)

    def set_epoch(self, epoch_ns: int) -> None:
        """The stamp of sample 0 (ns): rows' times are offsets from it."""
        self.epoch_ns = epoch_ns
        self._emit(False)

    def held(self) -> int:
        """Samples and messages held now (the bounded buffer's size)."""
        return (len(self.pending) + len(self.ready) + sum(map(len, self.stamped.values()))
                + sum(map(len, self.ordered.values())))

    def _known(self, stamp: int) -> bool:
        return (all(stamp in held or self.latest[k] > stamp for k, held in self.stamped.items())
                and all(self.ordered.values()))

    def _emit(self, force: bool) -> None:
        over = self.max_pending is not None and len(self.pending) > self.max_pending
        if self.epoch_ns is None:
            if not (force or over) or not self.pending:
                return
            self.epoch_ns = self.pending[0][0]  # no epoch came: time from the first sample
        while self.pending and (force or self._known(self.pending[0][0]) or (
                self.max_pending is not None and len(self.pending) > self.max_pending)):
            stamp, payload = self.pending.popleft()
            self.last_emitted = stamp
            row = np.full(len(COLUMNS), math.nan)
            row[0] = (stamp - self.epoch_ns) * 1e-9
            row[KEYS[self.base][1]] = payload
            for k, held in self.stamped.items():
                value = held.pop(stamp, None)
                if value is None and k in HELD and force:
                    value = self._held.get(k)
                elif k in HELD:
                    self._held[k] = value
                if value is not None:
                    row[KEYS[k][1]] = value
                while held and next(iter(held)) < stamp:  # stamps no sample has: drop
                    del held[next(iter(held))]
                    self.dropped += 1
            for k, queue in self.ordered.items():
                if queue:
                    row[KEYS[k][1]] = value = queue.popleft()
                    if k in HELD:
                        self._held[k] = value
                else:
                    self.owed[k] += 1
                    if force and k in self._held:
                        row[KEYS[k][1]] = self._held[k]
            if self.copy_sensor:
                row[KEYS["F"][1]] = row[KEYS["Fm"][1]]
            self.ready.append(row)

    def take(self, finish: bool = False) -> np.ndarray:
        """The rows ready so far, shape (n, len(COLUMNS)); ``finish``: every sample held."""
        if finish:
            self._emit(True)
        rows = np.array(self.ready).reshape(-1, len(COLUMNS))
        self.ready = []
        return rows


def assemble(stamped: dict[str, dict[int, tuple[float, ...]]],
             ordered: dict[str, list[tuple[float, ...]]], epoch_ns: int = 0) -> np.ndarray:
    """Rows in COLUMNS order from messages grouped by SUITE key (see RowAssembler).

    ``stamped[key]`` maps a header stamp (ns) to the payload; ``ordered[key]`` lists the
    payloads of the unstamped (Float64MultiArray) topics, the k-th belonging to the k-th
    sample. Samples are in stamp order; missing values are NaN.
    """
    keys = [k for k, v in (*stamped.items(), *ordered.items()) if v]
    if not any(k in BASES for k in keys):
        return np.full((0, len(COLUMNS)), math.nan)
    rows = RowAssembler(keys, max_pending=None, epoch_ns=epoch_ns)
    for key, held in stamped.items():
        if key != rows.base:
            for stamp, payload in held.items():
                rows.add(key, stamp, payload)
    for key, payloads in ordered.items():
        for payload in payloads:
            rows.add(key, None, payload)
    for stamp in sorted(stamped.get(rows.base) or {}):
        rows.add(rows.base, stamp, stamped[rows.base][stamp])
    return rows.take(finish=True)


def group(records: Iterable[tuple[str, Any]]) -> tuple[dict, dict]:
    """(stamped, ordered) payloads per SUITE key from (topic, decoded message) pairs."""
    stamped: dict[str, dict[int, tuple[float, ...]]] = {}
    ordered: dict[str, list[tuple[float, ...]]] = {}
    answered = NO_ANSWER
    for topic, msg in records:
        _, key, is_stamped, _ = SUITE[topic]
        if is_stamped:
            s = msg.header.stamp
            stamped.setdefault(key, {})[s.sec * 1_000_000_000 + s.nanosec] = payload(key, msg)
            continue
        if key == "tau":  # a safe, idle or shutdown effort answers nothing (RowAssembler)
            named = effort_answer(msg)
            if named is not None:
                if named <= answered:
                    continue
                answered = named
        ordered.setdefault(key, []).append(payload(key, msg))
    return stamped, ordered


@dataclass
class RunData:
    """A run read back from a bag: rows in COLUMNS order, its scenario (if carried), what
    makes the data incomplete ([] if nothing) and the run's outcome if the bag states it."""

    data: np.ndarray
    scenario: Scenario | None
    problems: list[str] = field(default_factory=list)
    outcome: dict[str, Any] | None = None

    def result(self) -> SimResult:
        """A SimResult for summary() (requires the scenario)."""
        assert self.scenario is not None
        at = (self.outcome or {}).get("diverged_at_s")
        return SimResult(self.scenario, self.data, at is not None, at,
                         (self.outcome or {}).get("reason") or "")


def load_run(path: str | Path) -> tuple[np.ndarray, Scenario | None]:
    """(rows in COLUMNS order, the scenario if the bag carries it) from a suite bag; a bag
    without joint states or wrench is refused with a BagError. See read_run for the data's
    completeness."""
    run = read_run(path)
    return run.data, run.scenario


def read_run(path: str | Path) -> RunData:
    """The run of a suite bag, with why its data are incomplete: a truncated file, a bag
    rebuilt by repair_bag, a topic the metrics need missing or short (``metric_gaps``), or,
    in a bag that does not state its outcome (a recording), samples ending before the
    scenario's duration."""
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", BagTruncatedWarning)
        messages = list(read_messages(path, topics=[SCENARIO_TOPIC, EPOCH_TOPIC, *SUITE]))
    truncated = [w for w in caught if issubclass(w.category, BagTruncatedWarning)]
    if truncated and not messages:
        why = truncated[0].message
        raise BagError(Path(path), f"truncated, no complete chunk to read ({why}); "
                       "try `sliding-force bag repair`")
    docs = [yaml.safe_load(m.message.data) for m in messages if m.topic == SCENARIO_TOPIC]
    epochs = [m.message for m in messages if m.topic == EPOCH_TOPIC]
    stamped, ordered = group((m.topic, m.message) for m in messages
                             if m.topic not in (SCENARIO_TOPIC, EPOCH_TOPIC))
    if not ({"js", "F", "Fm"} & set(stamped)):
        raise BagError(Path(path), "no /joint_states or wrench messages: not a sliding_force bag")
    scenario, outcome = None, None
    if docs:
        doc = docs[-1]
        values = validate_values(doc.get("values") or {}, f"{path}:{SCENARIO_TOPIC}")
        scenario = build_scenario(values, doc.get("name", "bag"), str(path),
                                  claims=doc.get("claims") or {})
        outcome = doc.get("outcome") if isinstance(doc.get("outcome"), dict) else None
    data = assemble(stamped, ordered, _epoch(epochs, stamped))
    problems = [f"truncated: {w.message}" for w in truncated]
    repaired = repaired_note(path)
    if repaired:
        problems.append(f"repaired after its writer died ({repaired}): the run's end is lost")
    counts: dict[str, int] = {}
    for m in messages:
        counts[m.topic] = counts.get(m.topic, 0) + 1
    sliding = scenario is None or scenario.controller_type == "sliding"
    unseen = scenario.sensor.delay_periods if scenario is not None else 0
    problems += metric_gaps(counts, len(data), sliding, unseen)
    if scenario is not None and len(data) and outcome is None:  # a recording: did it end?
        end = float(data[-1, 0])
        if end < scenario.duration - 0.5 * scenario.period:
            problems.append(f"the samples end at t = {end:.4g} s, before the scenario's "
                            f"{scenario.duration:g} s (stopped, killed or diverged)")
    return RunData(data, scenario, problems, outcome)


WALL_CLOCK_NS = 10**17  # stamps beyond ~3 years after 1970 are on a wall clock, not model time


def _epoch(epochs: list[Any], stamped: dict[str, dict[int, Any]]) -> int | None:
    """The bag's epoch (ns): its epoch message; without one 0 (bags before the epoch existed
    and `simulate` bags are stamped in model time), unless the stamps are on a wall clock (a
    realtime recording without the epoch topic): then None, the first sample's stamp."""
    if epochs:
        e = epochs[-1]
        return e.sec * 1_000_000_000 + e.nanosec
    first = min((min(v) for v in stamped.values() if v), default=0)
    return None if first > WALL_CLOCK_NS else 0
