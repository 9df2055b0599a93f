"""Message builders shared by the nodes and the bag writer (geometry in the plane)."""

from __future__ import annotations

from collections.abc import Iterable, Sequence

from builtin_interfaces.msg import Time
from geometry_msgs.msg import Vector3Stamped, WrenchStamped
from std_msgs.msg import Float64MultiArray, MultiArrayDimension


def stamp_ns(ns: int) -> Time:
    """A ROS stamp from integer nanoseconds."""
    return Time(sec=ns // 1_000_000_000, nanosec=ns % 1_000_000_000)


def vector3(stamp: Time, frame: str, v: Sequence[float]) -> Vector3Stamped:
    msg = Vector3Stamped()
    msg.header.stamp = stamp
    msg.header.frame_id = frame
    msg.vector.x, msg.vector.y = float(v[0]), float(v[1])
    return msg


def wrench(stamp: Time, frame: str, force: Sequence[float]) -> WrenchStamped:
    msg = WrenchStamped()
    msg.header.stamp = stamp
    msg.header.frame_id = frame
    msg.wrench.force.x, msg.wrench.force.y = float(force[0]), float(force[1])
    return msg


def matrix2(m: Iterable[float]) -> Float64MultiArray:
    """A row-major 2x2 matrix as Float64MultiArray (layout rows x cols)."""
    msg = Float64MultiArray()
    msg.layout.dim = [MultiArrayDimension(label="rows", size=2, stride=4),
                      MultiArrayDimension(label="cols", size=2, stride=2)]
    msg.data = [float(x) for x in m]
    return msg


class SampleTimes:
    """The header stamps of a run's samples: sample k is stamped ``epoch_ns`` + k·T (integer
    ns, T = 1/``rate``). In lockstep the epoch is 0 (stamps are model time, the /clock the
    plant publishes); in realtime it is the ROS time of sample 0, so stamps are the node's
    clock (wall-clock ROS time). The plant publishes the epoch (latched ``plant_sim/epoch``),
    from which every consumer finds the sample index and model time of a stamp."""

    __slots__ = ("rate", "epoch_ns")

    def __init__(self, rate: float, epoch_ns: int = 0) -> None:
        self.rate = rate
        self.epoch_ns = int(epoch_ns)

    def ns(self, k: int) -> int:
        """The stamp of sample ``k`` (ns)."""
        return self.epoch_ns + round(k * 1.0e9 / self.rate)

    def parts(self, k: int) -> tuple[int, int]:
        """The stamp of sample ``k`` as (sec, nanosec)."""
        return divmod(self.ns(k), 1_000_000_000)

    def index(self, stamp_ns: int) -> int:
        """The sample a stamp (ns) belongs to."""
        return round((stamp_ns - self.epoch_ns) * self.rate / 1.0e9)

    def model_time(self, stamp_ns: int) -> float:
        """Model time (s) of a stamp (ns): its offset from the epoch."""
        return (stamp_ns - self.epoch_ns) * 1.0e-9


# The effort names the sample it answers: forward_command_controller reads only ``data``,
# so the one layout dimension (the joints) carries in its label the header stamp of the
# joint_states / wrench sample the effort was computed from (fixed width, so the bytes of
# the effort keep their offsets). An effort without it (any other controller) is matched by
# arrival order (nodes.stats.Deadlines), and so are they in `run`'s rows and in bags, where an
# effort naming a sample already answered (a safe or idle effort) or none answers nothing.
ANSWERS = "joints; answers "
_PREFIX = ANSWERS.encode()
_SEC_DIGITS = 10  # int32 seconds
_STAMP_TEXT = "{:0" + str(_SEC_DIGITS) + "d}.{:09d}"
_STAMP_WIDTH = len(_STAMP_TEXT.format(0, 0))
NO_SAMPLE = "none".ljust(_STAMP_WIDTH)  # the safe effort before any sample ran




def stamp_text(sec: int | None, nanosec: int = 0) -> bytes:
    """The stamp part of the effort's label: the sample (sec, nanosec) it answers, or none."""
    return (NO_SAMPLE if sec is None else _STAMP_TEXT.format(sec, nanosec)).encode()


def answer_ns(label: str | bytes | None) -> int | None:
    """The stamp (ns) an effort's label says it answers, :data:`NO_ANSWER` for one of ours
    that names no sample, None for a label that is not ours (match by arrival order)."""
    if label is None:
        return None
    got = answered(label)
    if got is not None:
        return got[0] * 1_000_000_000 + got[1]
    raw = label.encode() if isinstance(label, str) else label
    return NO_ANSWER if raw == (ANSWERS + NO_SAMPLE).encode() else None


NO_ANSWER = -1  # answer_ns of an effort of ours that names no sample


def answered(label: str | bytes) -> tuple[int, int] | None:
    """(sec, nanosec) of the sample an effort's label names; None if it names none or is
    not ours."""
    if isinstance(label, str):
        label = label.encode()
    head = len(_PREFIX)
    if len(label) != head + _STAMP_WIDTH or not label.startswith(_PREFIX):
        return None
    try:  # seconds, the separator, nanoseconds
        return int(label[head:head + _SEC_DIGITS]), int(label[head + _SEC_DIGITS + 1:])
    except ValueError:  # "none", or not ours
        return None
