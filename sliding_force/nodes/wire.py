"""The loop's hot messages as little-endian CDR, written and read in place (issue 11).

A typed ``publish`` converts the Python message to C (5.4 µs of an 11.7 µs publish here,
bench/publish_cost.py) and a typed subscription converts back; the loop sends six such
messages a period. Their shapes are fixed for a run (frame, joint names, array layout), only
the stamp and a few doubles change, so :class:`CdrTemplate` keeps the serialized bytes of
one message and rewrites those fields; rclpy publishes ``bytes`` as they are
(``publish_raw``), and the subscriptions of the nodes take ``raw=True`` and read the doubles
at their offsets when the message has the expected shape (:class:`JointStateReader`,
:func:`wrench_force`, :func:`float64_data`; the CDR reading itself is bag/cdr.py's, which
`run`'s monitor uses too), otherwise they decode it in full (another encoding, other names).
test_wire.py checks every template and reader against ``serialize_message`` /
``deserialize_message``.
"""

from __future__ import annotations

import struct
from collections.abc import Sequence
from typing import Any

from geometry_msgs.msg import WrenchStamped
from rclpy.serialization import deserialize_message
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64MultiArray

from sliding_force.bag import cdr
from sliding_force.bag.cdr import serialize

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
    ``message`` gives the fixed part (frame, names, array sizes and layout)."""

    def __init__(self, message: Any, paths: Sequence[str]) -> None:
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
        self._pack = struct.Struct("<" + "d" * len(paths)).pack_into
        self._offsets = offsets
        # consecutive doubles (the usual case) are written by one pack_into
        self._run = all(b - a == 8 for a, b in zip(offsets, offsets[1:], strict=False))

    def fill(self, values: Sequence[float], sec: int = 0, nanosec: int = 0) -> bytes:
        """The message's bytes with these doubles (and this stamp)."""
        buf = self._buf
        if self._stamp >= 0:
            cdr.STAMP.pack_into(buf, self._stamp, sec, nanosec)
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


def float64_data(data: bytes) -> tuple[float, ...]:
    """The data of a raw Float64MultiArray (decoded in full unless little-endian CDR)."""
    got = cdr.float64_array(data)
    return tuple(deserialize_message(data, Float64MultiArray).data) if got is None else got


class JointStateReader:
    """Position and velocity of the joints ``names`` (in that order) from a raw JointState:
    read at their offsets when the message names exactly these joints in this order (or
    none), else decoded in full and looked up by name."""

    def __init__(self, names: Sequence[str]) -> None:
        self.names = list(names)
        n = len(self.names)
        enc = bytearray(cdr.U32.pack(n))
        for name in self.names:
            b = name.encode() + b"\x00"
            enc += cdr.U32.pack(len(b)) + b
            enc += b"\x00" * (-len(enc) % 4)
        self._names = bytes(enc)  # the name sequence, from a 4-aligned position
        self._none = cdr.U32.pack(0)
        self._n = n

    def read(self, data: bytes) -> tuple[int, int, tuple[float, ...], tuple[float, ...]]:
        """(sec, nanosec, positions, velocities); raises ValueError (or IndexError) when the
        message lacks one of the joints."""
        if data[:2] != cdr.LE:
            return self._by_name(data)
        sec, nsec, pos = cdr.header_stamp(data)
        pos = cdr.align(pos, 4)
        if data.startswith(self._names, pos):
            pos += len(self._names)
        elif data.startswith(self._none, pos):
            pos += 4
        else:
            return self._by_name(data)
        q, pos = cdr.doubles(data, pos, self._n)
        dq, _ = cdr.doubles(data, pos, self._n)
        if len(q) < self._n or len(dq) < self._n:
            raise IndexError("joint_states: fewer values than joints")
        return sec, nsec, q, dq

    def _by_name(self, data: bytes) -> tuple[int, int, tuple[float, ...], tuple[float, ...]]:
        msg = deserialize_message(data, JointState)
        idx = (range(self._n) if not msg.name or list(msg.name) == self.names
               else [list(msg.name).index(n) for n in self.names])
        s = msg.header.stamp
        return (s.sec, s.nanosec, tuple(msg.position[i] for i in idx),
                tuple(msg.velocity[i] for i in idx))
