"""The suite's topics in a bag: write a headless run with them, and rebuild the time series
(one row per sample, ``simulation.COLUMNS``) from any bag of the suite.

A run's scenario travels with it on ``/sliding_force/scenario`` (std_msgs/String, YAML of the
validated dotted values plus ``name`` and ``claims``), so `plot` can print the same metrics
as `simulate` from the bag alone.
"""

from __future__ import annotations

import math
import warnings
from collections.abc import Iterable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import yaml
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64MultiArray, String

from sliding_force.core.scenario import Scenario, build_scenario, validate_values
from sliding_force.core.schema import CONTROLLER, PLANT
from sliding_force.core.simulation import COLUMNS, SimResult
from sliding_force.messages import matrix2, stamp_ns, vector3, wrench

from .errors import BagTruncatedWarning
from .reader import BagError, read_messages, repaired_note
from .writer import BagWriter

P, C = f"/{PLANT}", f"/{CONTROLLER}"
SCENARIO_TOPIC = "/sliding_force/scenario"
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


# What summary()'s metrics read: SUITE keys (any one will do) and what is lost without them.
NEEDS: tuple[tuple[tuple[str, ...], str], ...] = (
    (("F", "Fm"), "force metrics"),
    (("dxe",), "environment oscillation"),
    (("tau",), "effort peak-to-peak"),
    (("Khat",), "K̂_e error"),
)
TOPIC_OF = {key: topic for topic, (_, key, _, _) in SUITE.items()}


def scenario_message(scenario: Scenario, outcome: dict[str, Any] | None = None) -> String:
    """The scenario as YAML; ``outcome`` ({"diverged_at_s", "reason"}) if already known."""
    doc = {"name": scenario.name, "claims": scenario.claims,
           "values": {k: list(v) if isinstance(v, tuple) else v
                      for k, v in scenario.values.items()}}
    if outcome is not None:
        doc["outcome"] = outcome
    return String(data=yaml.safe_dump(doc, sort_keys=True))


def metric_gaps(counts: dict[str, int], samples: int | None = None, sliding: bool = True
                ) -> list[str]:
    """What the metrics of a suite bag lack, from message counts per topic: a needed topic
    with no messages, or with fewer than ``samples`` (default: the most of the wrench and
    joint-state topics). [] for a bag holding no suite topic at all."""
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
        if got == 0:
            out.append(f"no {names} messages: no {what}")
        elif got < n:
            out.append(f"{names}: {got} messages for {n} samples: {what} from part of the run")
    return out


def write_result_bag(result: SimResult, path: str | Path, chunk_size: int = 1 << 20) -> Path:
    """A headless run as a rosbag2 bag with the nodes' topics, stamped with model time
    (log time = model time, so `replay --clock` matches the stamps), and its outcome."""
    sc = result.scenario
    names = list(sc.values.get("arm.joint_names", ("joint1", "joint2")))
    outcome = {"diverged_at_s": result.diverged_at, "reason": result.divergence_reason or None}
    with BagWriter(path, chunk_size=chunk_size) as bag:
        bag.add_topic(SCENARIO_TOPIC, "std_msgs/msg/String")
        for topic, (type_name, *_rest) in SUITE.items():
            bag.add_topic(topic, type_name)
        bag.write(SCENARIO_TOPIC, scenario_message(sc, outcome), 0)
        col = {c: result.col(c) for c in COLUMNS}
        prev_tau = (0.0, 0.0)
        for k in range(len(result.data)):
            ns = round(float(col["t"][k]) * 1e9)
            st = stamp_ns(ns)

            row = {c: float(col[c][k]) for c in COLUMNS}
            v = row.__getitem__
            js = JointState()
            js.header.stamp = st
            js.name = names
            js.position = [v("q_1"), v("q_2")]
            js.velocity = [v("dq_1"), v("dq_2")]
            js.effort = list(prev_tau)
            bag.write("/joint_states", js, ns)
            bag.write("/ft_sensor/wrench", wrench(st, FRAME, (v("Fm_x"), v("Fm_y"))),
                      ns)
            bag.write(f"{P}/ground_truth/wrench",
                      wrench(st, FRAME, (v("F_x"), v("F_y"))), ns)
            bag.write(f"{P}/ground_truth/deformation",
                      vector3(st, "environment", (v("xe_x"), v("xe_y"))), ns)
            bag.write(f"{P}/ground_truth/deformation_rate",
                      vector3(st, "environment", (v("dxe_x"), v("dxe_y"))), ns)
            bag.write(f"{P}/ground_truth/stiffness",
                      matrix2(v(c) for c in ("K_11", "K_12", "K_21", "K_22")), ns)
            tau = [v("tau_1"), v("tau_2")]
            bag.write("/effort_controller/commands", Float64MultiArray(data=tau), ns)
            for topic, cols in ((f"{C}/state/desired_force", ("Fd_x", "Fd_y")),
                                (f"{C}/state/sliding_surface", ("s_x", "s_y")),
                                (f"{C}/state/estimator_error", ("e_x", "e_y"))):
                bag.write(topic, vector3(st, FRAME, (v(cols[0]), v(cols[1]))), ns)
            bag.write(f"{C}/state/stiffness_estimate",
                      matrix2(v(c) for c in ("Khat_11", "Khat_12", "Khat_21", "Khat_22")), ns)
            bag.write(f"{C}/state/uncertainty_bound",
                      matrix2(v(c) for c in ("Dk_11", "Dk_12", "Dk_21", "Dk_22")), ns)
            prev_tau = tuple(tau)
    return Path(path)


def _payload(key: str, msg: Any) -> tuple[float, ...]:
    if key == "js":
        return (*msg.position[:2], *msg.velocity[:2])
    if hasattr(msg, "wrench"):
        return (msg.wrench.force.x, msg.wrench.force.y)
    if hasattr(msg, "vector"):
        return (msg.vector.x, msg.vector.y)
    return tuple(msg.data)


def assemble(stamped: dict[str, dict[int, tuple[float, ...]]],
             ordered: dict[str, list[tuple[float, ...]]]) -> np.ndarray:
    """Rows in COLUMNS order from messages grouped by SUITE key.

    ``stamped[key]`` maps a header stamp (ns) to the payload; ``ordered[key]`` lists the
    payloads of the unstamped (Float64MultiArray) topics, the k-th belonging to the k-th
    sample (the nodes publish one per sample, in order). The samples are those of the true
    force (or, without ground truth, the sensor or joint states); missing values are NaN.
    """
    base = stamped.get("F") or stamped.get("Fm") or stamped.get("js") or {}
    times = sorted(base)
    n = len(times)
    data = np.full((n, len(COLUMNS)), math.nan)
    data[:, 0] = np.array(times, dtype=float) * 1e-9
    for _, key, is_stamped, cols in SUITE.values():
        idx = [COLUMNS.index(c) for c in cols]
        if is_stamped and key in stamped:
            src = stamped[key]
            for i, t in enumerate(times):
                if t in src:
                    data[i, idx] = src[t]
        elif key in ordered and ordered[key]:
            seq = ordered[key][:n]
            data[: len(seq), idx] = np.array(seq, dtype=float)
    if "F" not in stamped and "Fm" in stamped:  # no ground truth: the sensor's force
        for ax in "xy":
            data[:, COLUMNS.index(f"F_{ax}")] = data[:, COLUMNS.index(f"Fm_{ax}")]
    return data


def group(records: Iterable[tuple[str, Any]]) -> tuple[dict, dict]:
    """(stamped, ordered) payloads per SUITE key from (topic, decoded message) pairs."""
    stamped: dict[str, dict[int, tuple[float, ...]]] = {}
    ordered: dict[str, list[tuple[float, ...]]] = {}
    for topic, msg in records:
        _, key, is_stamped, _ = SUITE[topic]
        if is_stamped:
            s = msg.header.stamp
            stamped.setdefault(key, {})[s.sec * 1_000_000_000 + s.nanosec] = _payload(key, msg)
        else:
            ordered.setdefault(key, []).append(_payload(key, msg))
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
        messages = list(read_messages(path, topics=[SCENARIO_TOPIC, *SUITE]))
    truncated = [w for w in caught if issubclass(w.category, BagTruncatedWarning)]
    if truncated and not messages:
        why = truncated[0].message
        raise BagError(Path(path), f"truncated, no complete chunk to read ({why}); "
                       "try `sliding-force bag repair`")
    docs = [yaml.safe_load(m.message.data) for m in messages if m.topic == SCENARIO_TOPIC]
    stamped, ordered = group((m.topic, m.message) for m in messages
                             if m.topic != SCENARIO_TOPIC)
    if not ({"js", "F", "Fm"} & set(stamped)):
        raise BagError(Path(path), "no /joint_states or wrench messages: not a sliding_force bag")
    scenario, outcome = None, None
    if docs:
        doc = docs[-1]
        values = validate_values(doc.get("values") or {}, f"{path}:{SCENARIO_TOPIC}")
        scenario = build_scenario(values, doc.get("name", "bag"), str(path),
                                  claims=doc.get("claims") or {})
        outcome = doc.get("outcome") if isinstance(doc.get("outcome"), dict) else None
    data = assemble(stamped, ordered)
    problems = [f"truncated: {w.message}" for w in truncated]
    repaired = repaired_note(path)
    if repaired:
        problems.append(f"repaired after its writer died ({repaired}): the run's end is lost")
    counts: dict[str, int] = {}
    for m in messages:
        counts[m.topic] = counts.get(m.topic, 0) + 1
    sliding = scenario is None or scenario.controller_type == "sliding"
    problems += metric_gaps(counts, len(data), sliding)
    if scenario is not None and len(data) and outcome is None:  # a recording: did it end?
        end = float(data[-1, 0])
        if end < scenario.duration - 0.5 * scenario.period:
            problems.append(f"the samples end at t = {end:.4g} s, before the scenario's "
                            f"{scenario.duration:g} s (stopped, killed or diverged)")
    return RunData(data, scenario, problems, outcome)

