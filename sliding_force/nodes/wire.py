"""The loop's hot messages as little-endian CDR, written and read in place (issue 11).

A typed ``publish`` converts the Python message to C (5.4 µs of an 11.7 µs publish here,
bench/publish_cost.py) and a typed subscription converts back; the loop sends six such
messages a period, and a recorded run ten more (the diagnostic topics). Their shapes are
fixed for a run (frame, joint names, array layout), only the stamp and a few doubles
change, so :class:`CdrTemplate` keeps the serialized bytes of one message and rewrites
those fields; rclpy publishes ``bytes`` as they are
(``publish_raw``), and the subscriptions of the nodes take ``raw=True`` and read the doubles
at their offsets when the message has the expected shape (bag/cdr's :class:`JointStateReader`,
:func:`wrench_force`, :func:`effort`; every CDR reader is bag/cdr.py's, which `run`'s
monitor and the bags use too), otherwise they decode it in full (another encoding, other names).
test_wire.py checks every template and reader against ``serialize_message`` /
``deserialize_message``.
"""

from __future__ import annotations

import struct
from collections.abc import Sequence
from typing import Any

from geometry_msgs.msg import WrenchStamped
from rclpy.serialization import deserialize_message
from std_msgs.msg import Float64MultiArray, MultiArrayDimension, MultiArrayLayout

from sliding_force.bag import cdr
from sliding_force.bag.cdr import serialize
from sliding_force.messages import ANSWERS, NO_SAMPLE, answered, stamp_text

# sentinels: values no real message holds, found in the serialized bytes to get offsets
_SEC, _NSEC = 0x5A17_C0DE, 0x3C0F_FEE5


def _sentinel(i: int) -> float:
    """A tiny normal double with a distinct bit pattern (about 1e-280)."""
    return struct.unpack("<d", struct.pack("<Q", 0x0A5A_17C0_DEB0_0000 + i))[0]


def _set(msg: Any, path: str, value: Any) -> None:
    *head, last = path.split(".")
    obj = msg
    for part in head:
        obj = getattr(obj, part)
    if last.endswith("]"):
        name, idx = last[:-1].split("[")
        getattr(obj, name)[int(idx)] = value
    else:
        setattr(obj, last, value)


class CdrTemplate:
    """One message of fixed shape as bytes; ``fill`` rewrites its stamp (if it has a
    header) and the doubles at ``paths`` (e.g. ``"wrench.force.x"``, ``"position[1]"``).
    ``message`` gives the fixed part (frame, names, array sizes and layout); ``text``, if
    given, is a substring of one of its strings that ``fill`` may overwrite with text of
    the same length."""

    def __init__(self, message: Any, paths: Sequence[str], text: str = "") -> None:
        stamped = hasattr(message, "header")
        if stamped:
            message.header.stamp.sec, message.header.stamp.nanosec = _SEC, _NSEC
        for i, path in enumerate(paths):
            _set(message, path, _sentinel(i))
        data = serialize(message)
        if data[:2] != cdr.LE:
            raise ValueError("CdrTemplate: the rmw does not serialize little-endian CDR")
        self._buf = bytearray(data)
        self._stamp = data.find(cdr.STAMP.pack(_SEC, _NSEC)) if stamped else -1
        offsets = [data.find(struct.pack("<d", _sentinel(i))) for i in range(len(paths))]
        if -1 in offsets or (stamped and self._stamp < 0):
            raise ValueError(f"CdrTemplate: fields {list(paths)} not found in the bytes")
        self._text = data.find(text.encode()) if text else -1
        self._text_len = len(text.encode())
        if text and self._text < 0:
            raise ValueError(f"CdrTemplate: text {text!r} not found in the bytes")
        self._pack = struct.Struct("<" + "d" * len(paths)).pack_into
        self._offsets = offsets
        # consecutive doubles (the usual case) are written by one pack_into
        self._run = all(b - a == 8 for a, b in zip(offsets, offsets[1:], strict=False))

    def fill(self, values: Sequence[float], sec: int = 0, nanosec: int = 0,
             text: bytes = b"") -> bytes:
        """The message's bytes with these doubles (and this stamp, and this text)."""
        buf = self._buf
        if self._stamp >= 0:
            cdr.STAMP.pack_into(buf, self._stamp, sec, nanosec)
        if text:
            if len(text) != self._text_len:
                raise ValueError(f"CdrTemplate: text {text!r} is not {self._text_len} bytes")
            buf[self._text:self._text + self._text_len] = text
        if self._run:
            self._pack(buf, self._offsets[0], *values)
        else:
            for off, v in zip(self._offsets, values, strict=True):
                struct.pack_into("<d", buf, off, v)
        return bytes(buf)


def wrench_force(data: bytes) -> tuple[int, int, float, float]:
    """(sec, nanosec, F_x, F_y) of a raw WrenchStamped (decoded in full unless
    little-endian CDR)."""
    got = cdr.stamped_xy(data)
    if got is None:
        msg = deserialize_message(data, WrenchStamped)
        s, f = msg.header.stamp, msg.wrench.force
        got = (s.sec, s.nanosec, f.x, f.y)
    return got


# The effort names the sample it answers (the label's format: messages.ANSWERS).
class EffortTemplate:
    """The controller's effort (Float64MultiArray, one value per joint, N·m) as bytes,
    naming the sample it answers (:data:`ANSWERS`)."""

    def __init__(self, n: int) -> None:
        dim = MultiArrayDimension(label=ANSWERS + NO_SAMPLE, size=n, stride=n)
        self._t = CdrTemplate(Float64MultiArray(layout=MultiArrayLayout(dim=[dim]),
                                                data=[0.0] * n),
                              [f"data[{i}]" for i in range(n)], text=NO_SAMPLE)

    def fill(self, tau: Sequence[float], sec: int | None, nanosec: int = 0) -> bytes:
        """The bytes of effort ``tau`` answering the sample stamped (sec, nanosec) (None:
        no sample)."""
        return self._t.fill(tau, text=stamp_text(sec, nanosec))


def effort(data: bytes) -> tuple[tuple[float, ...], tuple[int, int] | None]:
    """The values of a raw effort and the stamp (sec, nanosec) of the sample it answers, if
    its first layout dimension names one (:data:`ANSWERS`)."""
    if data[:2] != cdr.LE:
        msg = deserialize_message(data, Float64MultiArray)
        dims = msg.layout.dim
        return tuple(msg.data), answered(dims[0].label) if dims else None
    label = cdr.array_label(data)
    return cdr.float64_array(data), None if label is None else answered(label)
