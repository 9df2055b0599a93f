"""What both nodes share: topic names, QoS, message conversions and the spin loop.

The spin loop drives the events executor with ``spin_until_future_complete`` on a future that
never completes, 50 ms a call: its queue runs in C++ for that long, where ``spin_once``
returned to Python after every event and asked ``Context.ok()`` each time (8 % of the composed
process's samples in py-spy; docs/benchmarks_earlier.md). Between calls the loop checks its
end, so a finished node or Ctrl-C ends the process within 50 ms. ``EventsExecutor.spin()`` is not
used (no way to stop it from the loop; an earlier session saw it deliver nothing across
processes). The single-threaded executor keeps ``spin_once``.
Ctrl-C and an external shutdown end it quietly. :func:`run_nodes` holds several nodes in one
process on one executor (the composed layout); :func:`apply_scheduling` applies the
``thread_priority`` / ``cpu_affinity`` parameters to the process's threads. Nothing here
loads the compiled kernel (nodes/warm.py does, for the nodes): `run`'s monitor spins with it
without numba.
"""

from __future__ import annotations

import os
import signal
import sys
import time
from collections.abc import Callable, Iterable, Sequence
from typing import Any

import rclpy
import rclpy.task
from builtin_interfaces.msg import Time
from geometry_msgs.msg import WrenchStamped
from rclpy.executors import ExternalShutdownException, SingleThreadedExecutor
from rclpy.node import Node
from rclpy.qos import (
    DurabilityPolicy,
    HistoryPolicy,
    QoSProfile,
    ReliabilityPolicy,
    qos_profile_sensor_data,
)
from rclpy.signals import SignalHandlerOptions

from sliding_force.core.schema import CONTROLLER, PLANT
from sliding_force.messages import matrix2, vector3  # noqa: F401 - re-exported for the nodes
from sliding_force.nodes import heap

# Relative names (ros2_control's convention), so `-r __ns:=/arm1` and remaps move them;
# /clock and /diagnostics stay global by ROS convention (`run --namespace` and the launch file
# remap /clock into the namespace for lockstep suites side by side).
JOINT_STATES = "joint_states"
WRENCH = "ft_sensor/wrench"
EFFORT = "effort_controller/commands"
PLANT_DONE = f"{PLANT}/done"  # the plant's ~/done, as the controller finds it
EPOCH = "~/epoch"  # the plant's latched epoch: ROS time of sample 0 (messages.SampleTimes)
PLANT_EPOCH = f"{PLANT}/epoch"  # as the controller and `run` find it
DESIRED_FORCE = f"{CONTROLLER}/state/desired_force"  # the controller's F_d, as the plant finds it
ROBOT_DESCRIPTION = "robot_description"  # the URDF, latched (robot_state_publisher's name)
CLOCK = "/clock"
DIAGNOSTICS = "/diagnostics"
SENSOR_FRAME = "ft_sensor"

# QoS by convention (docs/nodes.md, "QoS"). Sensor-like streams are published reliable
# (volatile, keep-last 5: a reliable writer with keep-last history never blocks the loop),
# which reliable (default-QoS) and best-effort subscribers both match, as ros2_control's
# broadcasters do; the ``sensor_reliability`` parameter may choose best effort. Their
# subscriptions are best effort, so reliable and best-effort publishers (a real F/T
# driver's SensorDataQoS) both connect. Commands: reliable, volatile.
SENSOR_QOS = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=5,
                        reliability=ReliabilityPolicy.RELIABLE,
                        durability=DurabilityPolicy.VOLATILE)
BEST_EFFORT_SENSOR_QOS = qos_profile_sensor_data


def profile(depth: int, reliable: bool, latched: bool) -> QoSProfile:
    """Keep-last ``depth``; reliable or best effort; transient-local or volatile."""
    return QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=depth,
                      reliability=(ReliabilityPolicy.RELIABLE if reliable
                                   else ReliabilityPolicy.BEST_EFFORT),
                      durability=(DurabilityPolicy.TRANSIENT_LOCAL if latched
                                  else DurabilityPolicy.VOLATILE))


SENSOR_SUB_QOS = profile(100, reliable=False, latched=False)
COMMAND_QOS = profile(10, reliable=True, latched=False)
# Latched: state-like data only (the plant's ~/done, robot_description).
LATCHED_QOS = profile(1, reliable=True, latched=True)
# Lockstep must lose no sample: every data publisher is reliable, keep-last 1000 (a reliable
# writer drops what a slow reader has not acknowledged once its history is full, so a recorder
# may lag up to 1 s) and transient-local (a reader matched late, e.g. `run`'s monitor, still
# gets sample 0; the effort published before discovery completed both ways still reaches the
# plant, so the start cannot deadlock). Its subscriptions are reliable.
LOCKSTEP_QOS = profile(1000, reliable=True, latched=True)
LOCKSTEP_SUB_QOS = profile(1000, reliable=True, latched=False)
CLOCK_QOS = COMMAND_QOS


def sensor_qos(mode: str, reliability: str = "reliable") -> QoSProfile:
    """Publishers of sensor-like streams (joint states, wrench, state, ground truth); in
    realtime ``reliability`` (the ``sensor_reliability`` parameter) chooses the profile."""
    if mode == "lockstep":
        return LOCKSTEP_QOS
    return SENSOR_QOS if reliability == "reliable" else BEST_EFFORT_SENSOR_QOS


def sensor_sub_qos(mode: str) -> QoSProfile:
    """Subscriptions to sensor-like streams."""
    return LOCKSTEP_SUB_QOS if mode == "lockstep" else SENSOR_SUB_QOS


def command_qos(mode: str) -> QoSProfile:
    """The effort publisher."""
    return LOCKSTEP_QOS if mode == "lockstep" else COMMAND_QOS


def effort_qos(mode: str) -> QoSProfile:
    """The plant's effort subscription: transient-local in lockstep (see LOCKSTEP_QOS)."""
    return LOCKSTEP_QOS if mode == "lockstep" else COMMAND_QOS


class Listeners:
    """Whether anyone subscribes to a group of publishers, re-checked every ``every`` calls:
    the nodes skip building and publishing diagnostic topics (state, ground truth) nobody
    reads, which keeps the realtime loop light on 2 cores. A subscriber that joins later
    gets the messages from the next re-check on (0.2 s at 1 kHz)."""

    def __init__(self, publishers: list, every: int = 200) -> None:
        self.publishers = publishers
        self.every = every
        self._n = 0
        self._read: set[int] = {id(p) for p in publishers}  # publishers someone reads
        self._sent: dict[int, int] = {}  # id(publisher) -> messages published

    def __bool__(self) -> bool:
        """True if any publisher of the group has a subscriber (re-checked every ``every``
        calls; :meth:`read` then tells which)."""
        if self._n % self.every == 0:
            self._read = {id(p) for p in self.publishers if p.get_subscription_count()}
        self._n += 1
        return bool(self._read)

    def read(self, publisher: Any) -> bool:
        """Whether ``publisher`` had a subscriber at the last re-check."""
        return id(publisher) in self._read

    def publish(self, publisher: Any, data: Any) -> None:
        """``publisher.publish(data)``, counted in :meth:`sent` (ask :meth:`read` first)."""
        publisher.publish(data)
        self._sent[id(publisher)] = self._sent.get(id(publisher), 0) + 1

    def sent(self) -> dict[str, int]:
        """Messages published so far through :meth:`publish`, by topic name."""
        return {p.topic_name: self._sent.get(id(p), 0) for p in self.publishers}


def stamp_parts(k: int, rate: float) -> tuple[int, int]:
    """Model time of sample ``k`` at ``rate`` Hz as (sec, nanosec) (integer nanoseconds)."""
    return divmod(round(k * 1.0e9 / rate), 1_000_000_000)


def stamp_of(k: int, rate: float) -> Time:
    """:func:`stamp_parts` as a ROS stamp."""
    sec, nanosec = stamp_parts(k, rate)
    return Time(sec=sec, nanosec=nanosec)


def index_of(sec: int, nanosec: int, rate: float) -> int:
    """Inverse of :func:`stamp_parts`."""
    return round((sec + nanosec * 1.0e-9) * rate)


def sample_index(stamp: Time, rate: float) -> int:
    """Inverse of :func:`stamp_of`."""
    return index_of(stamp.sec, stamp.nanosec, rate)


def wrench_message() -> WrenchStamped:
    """An empty WrenchStamped in the sensor's frame."""
    msg = WrenchStamped()
    msg.header.frame_id = SENSOR_FRAME
    return msg


class StartupError(Exception):
    """A node could not start; the reason is already logged as FATAL by the node's logger."""


def fatal(node: Node, exc: Exception) -> StartupError:
    """Log ``exc`` as the one FATAL line of a failed start (it reaches /rosout too) and return
    the StartupError to raise from the constructor."""
    node.get_logger().fatal(str(exc))
    return StartupError(str(exc))


def flush_publishers(node: Node, budget: float = 5.0) -> bool:
    """Wait (at most ``budget`` s in all) until every reliable reader acknowledged what
    ``node`` published, so a slow subscriber still gets the last samples after we exit."""
    from rclpy.duration import Duration

    deadline = time.monotonic() + budget
    ok = True
    for pub in list(node.publishers):
        left = deadline - time.monotonic()
        if left <= 0:
            return False
        ok = pub.wait_for_all_acked(Duration(nanoseconds=int(left * 1e9))) and ok
    return ok


def make_executor(kind: str) -> rclpy.executors.Executor:
    if kind == "events":
        from rclpy.experimental import EventsExecutor

        return EventsExecutor()
    return SingleThreadedExecutor()


_NEVER = rclpy.task.Future()  # completed by no one: spin_for runs until its timeout


def spin_for(executor: rclpy.executors.Executor, seconds: float) -> None:
    """Run ``executor``'s callbacks for up to ``seconds``: the events executor runs its queue
    in C++ for that long (``spin_until_future_complete`` on a future that never completes);
    the single-threaded one handles one callback (``spin_once``)."""
    if isinstance(executor, SingleThreadedExecutor):
        executor.spin_once(timeout_sec=seconds)
        return
    executor.spin_until_future_complete(_NEVER, timeout_sec=seconds)


def _threads() -> list[int]:
    """Thread ids of this process (Linux)."""
    try:
        return [int(t) for t in os.listdir("/proc/self/task")]
    except OSError:
        return [0]


def apply_scheduling(priority: int, cpus: Sequence[int], tids: Iterable[int] | None = None,
                     set_fifo: Callable[[int, int], None] | None = None,
                     set_affinity: Callable[[int, set[int]], None] | None = None,
                     n_cpus: int | None = None) -> tuple[list[str], list[str]]:
    """SCHED_FIFO at ``priority`` (when > 0) and the CPUs ``cpus`` (when not empty) for every
    thread of this process, as ``chrt -a -f -p`` / ``taskset -a -p`` would; threads started
    later inherit both. Nothing raises: returns (what was applied, warnings), one line each.

    ``tids``, ``set_fifo(tid, priority)``, ``set_affinity(tid, cpus)`` and ``n_cpus`` default
    to this process's threads, ``os.sched_setscheduler``, ``os.sched_setaffinity`` and
    ``os.cpu_count()`` (tests replace them)."""
    tids = _threads() if tids is None else list(tids)
    n_cpus = (os.cpu_count() or 1) if n_cpus is None else n_cpus
    if set_fifo is None:
        def set_fifo(tid: int, prio: int) -> None:
            os.sched_setscheduler(tid, os.SCHED_FIFO, os.sched_param(prio))
    set_affinity = os.sched_setaffinity if set_affinity is None else set_affinity
    done: list[str] = []
    warn: list[str] = []
    if priority > 0:
        err = _each(tids, lambda t: set_fifo(t, priority))
        if err is None:
            done.append(f"thread_priority {priority}: SCHED_FIFO on {len(tids)} threads")
        else:
            warn.append(f"thread_priority {priority}: SCHED_FIFO not permitted ({err}; needs "
                        f"CAP_SYS_NICE or an rtprio limit >= {priority}); running with the "
                        "normal scheduler")
    if cpus:
        missing = sorted(c for c in cpus if c >= n_cpus)
        err = (f"this machine has CPUs 0-{n_cpus - 1}" if missing
               else _each(tids, lambda t: set_affinity(t, set(cpus))))
        if err is None:
            done.append(f"cpu_affinity {list(cpus)}: {len(tids)} threads pinned")
        else:
            warn.append(f"cpu_affinity {list(cpus)}: not applied ({err}); running on any CPU")
    return done, warn


def _each(tids: list[int], fn: Callable[[int], None]) -> str | None:
    """Apply ``fn`` to every thread; the first error's text, or None. A thread that ended
    meanwhile is no error."""
    for tid in tids:
        try:
            fn(tid)
        except ProcessLookupError:
            continue
        except OSError as exc:
            return exc.strerror or str(exc)
    return None


def scheduling_of(nodes: Sequence[Node]) -> tuple[int, tuple[int, ...]]:
    """The process's (thread_priority, cpu_affinity) from its nodes' ``values``: the highest
    priority asked for and the union of the CPUs (one node: its own settings)."""
    prio = max((n.values.get("thread_priority", 0) for n in nodes if hasattr(n, "values")),
               default=0)
    cpus = sorted({c for n in nodes if hasattr(n, "values")
                   for c in n.values.get("cpu_affinity", ())})
    return prio, tuple(cpus)


def run_node(factory: Callable[[], Node], args: list[str] | None = None) -> int:
    """:func:`run_nodes` with one node."""
    return run_nodes([factory], args)


def run_nodes(factories: Sequence[Callable[[], Node]], args: list[str] | None = None) -> int:
    """Create the nodes, spin them on one executor until one finishes or the process is
    interrupted; the exit code (the first non-zero ``finished``).

    SIGINT / SIGTERM only set a flag that the spin loop checks (every ≤ 0.1 s), so Ctrl-C
    never raises inside a callback (the EventsExecutor would print that as a traceback).
    A node may define ``executor_kind`` (str, the first node's is used), ``finished`` (exit
    code or None), ``stopping`` (set True by the signal: the process ends), ``values`` (its
    parameters: ``thread_priority``, ``cpu_affinity``) and ``on_shutdown()`` (logs its
    summary; called in order). A constructor that cannot start raises
    :class:`StartupError` (see :func:`fatal`): exit code 1, no traceback.
    """
    args = sys.argv if args is None else args
    stop: list[int] = []
    nodes: list[Node] = []

    def on_signal(signum: int, _frame: object) -> None:
        stop.append(signum)
        for node in nodes:  # the process is ending: no fail-safe from a peer that ended too
            node.stopping = True

    previous = {sig: signal.signal(sig, on_signal) for sig in (signal.SIGINT, signal.SIGTERM)}
    code = 0
    try:
        # Jazzy's init is not a context manager; our own handlers replace rclpy's
        rclpy.init(args=args, signal_handler_options=SignalHandlerOptions.NO)
        try:
            for factory in factories:
                nodes.append(factory())
        except StartupError:
            for node in nodes:
                node.destroy_node()
            return 1
        executor = make_executor(getattr(nodes[0], "executor_kind", "single"))
        for node in nodes:
            executor.add_node(node)
        done, warn = apply_scheduling(*scheduling_of(nodes))
        log = nodes[0].get_logger()
        log.debug(f"{heap.freeze()} objects frozen out of the collector's reach")
        for line in done:
            log.info(line)
        for line in warn:
            log.warning(line)
        def running() -> bool:
            return rclpy.ok() and all(getattr(n, "finished", None) is None for n in nodes)

        try:
            # the end check (a lock, every node) at most every 5 ms: per event it cost as much
            # as a callback (py-spy). The events executor runs 50 ms a call (a call costs
            # ~50 µs, so an idle node stays near no CPU); the single one returns per event.
            clock = time.monotonic
            next_check = 0.0
            while not stop:
                if clock() >= next_check:
                    if not running():
                        break
                    next_check = clock() + 0.005
                spin_for(executor, 0.05)
            code = next((c for c in (getattr(n, "finished", None) for n in nodes) if c), 0)
        except (KeyboardInterrupt, ExternalShutdownException):
            pass
        finally:
            for node in nodes:
                if hasattr(node, "on_shutdown"):
                    node.on_shutdown()
            for node in nodes:
                executor.remove_node(node)
            executor.shutdown(timeout_sec=0.5)
            for node in nodes:
                node.destroy_node()
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        rclpy.try_shutdown()
        for sig, handler in previous.items():
            signal.signal(sig, handler)
    return code
