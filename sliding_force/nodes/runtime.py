"""What both nodes share: topic names, QoS, message conversions and the spin loop.

The spin loop drives the chosen executor with ``spin_once`` (``EventsExecutor.spin()`` is
not used: across processes it delivered nothing here and kept a core busy after Ctrl-C).
Ctrl-C and an external shutdown end it quietly.
"""

from __future__ import annotations

import signal
import sys
import time
from collections.abc import Callable

import rclpy
from builtin_interfaces.msg import Time
from rclpy.executors import ExternalShutdownException, SingleThreadedExecutor
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy
from rclpy.signals import SignalHandlerOptions

from sliding_force.messages import matrix2, vector3  # noqa: F401 - re-exported for the nodes

JOINT_STATES = "/joint_states"
WRENCH = "/ft_sensor/wrench"
EFFORT = "/effort_controller/commands"
CLOCK = "/clock"
SENSOR_FRAME = "ft_sensor"

# Publishers: reliable, keep-last 1000, transient-local. A reliable writer drops samples a
# slow reader has not acknowledged once its history is full, so the depth lets a recorder lag
# up to 1 s; transient-local hands that history to a reader matched late (discovery is not
# symmetric), so a monitor started with the nodes sees sample 0. Volatile readers (any
# ordinary subscriber) are compatible and get only new samples.
PUB_QOS = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=1000,
                     reliability=ReliabilityPolicy.RELIABLE,
                     durability=DurabilityPolicy.TRANSIENT_LOCAL)
# Subscriptions: reliable, volatile (the ros2_control / SystemDefaults convention).
QOS = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=10,
                 reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.VOLATILE)
# The plant's effort subscription in lockstep: transient-local, so an effort published before
# discovery completed both ways still arrives (no deadlock at start).
QOS_LOCKSTEP_EFFORT = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=10,
                                 reliability=ReliabilityPolicy.RELIABLE,
                                 durability=DurabilityPolicy.TRANSIENT_LOCAL)


class Listeners:
    """Whether anyone subscribes to a group of publishers, re-checked every ``every`` calls:
    the nodes skip building and publishing diagnostic topics (state, ground truth) nobody
    reads, which keeps the realtime loop light on 2 cores. A subscriber that joins later
    gets the messages from the next re-check on (0.2 s at 1 kHz)."""

    def __init__(self, publishers: list, every: int = 200) -> None:
        self.publishers = publishers
        self.every = every
        self._n = 0
        self._any = True

    def __bool__(self) -> bool:
        if self._n % self.every == 0:
            self._any = any(p.get_subscription_count() for p in self.publishers)
        self._n += 1
        return self._any


def effort_qos(mode: str) -> QoSProfile:
    """QoS of the plant's /effort_controller/commands subscription."""
    return QOS_LOCKSTEP_EFFORT if mode == "lockstep" else QOS


def stamp_of(k: int, rate: float) -> Time:
    """Model time of sample ``k`` at ``rate`` Hz as a ROS stamp (integer nanoseconds)."""
    ns = round(k * 1.0e9 / rate)
    return Time(sec=ns // 1_000_000_000, nanosec=ns % 1_000_000_000)


def sample_index(stamp: Time, rate: float) -> int:
    """Inverse of :func:`stamp_of`."""
    return round((stamp.sec + stamp.nanosec * 1.0e-9) * rate)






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


def run_node(factory: Callable[[], Node], args: list[str] | None = None) -> int:
    """Create the node, spin it until it finishes or is interrupted; the exit code.

    SIGINT / SIGTERM only set a flag that the spin loop checks (every ≤ 0.1 s), so Ctrl-C
    never raises inside a callback (the EventsExecutor would print that as a traceback).
    The node may define ``executor_kind`` (str), ``finished`` (exit code or None) and
    ``on_shutdown()`` (prints its summary).
    """
    args = sys.argv if args is None else args
    stop: list[int] = []

    def on_signal(signum: int, _frame: object) -> None:
        stop.append(signum)

    previous = {sig: signal.signal(sig, on_signal) for sig in (signal.SIGINT, signal.SIGTERM)}
    code = 0
    try:
        # Jazzy's init is not a context manager; our own handlers replace rclpy's
        rclpy.init(args=args, signal_handler_options=SignalHandlerOptions.NO)
        try:
            node = factory()
        except ValueError as exc:
            print(f"[FATAL] {exc}", file=sys.stderr, flush=True)
            return 1
        executor = make_executor(getattr(node, "executor_kind", "single"))
        executor.add_node(node)
        try:
            while not stop and rclpy.ok() and getattr(node, "finished", None) is None:
                executor.spin_once(timeout_sec=0.1)
            code = getattr(node, "finished", None) or 0
        except (KeyboardInterrupt, ExternalShutdownException):
            pass
        finally:
            if hasattr(node, "on_shutdown"):
                node.on_shutdown()
            executor.remove_node(node)
            executor.shutdown(timeout_sec=0.5)
            node.destroy_node()
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        rclpy.try_shutdown()
        for sig, handler in previous.items():
            signal.signal(sig, handler)
    return code
