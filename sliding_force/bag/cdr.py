"""CDR serialization of rclpy messages, trimmed to the exact payload length.

``rclpy.serialization.serialize_message`` (rmw_fastrtps, Jazzy) returns a buffer of the
*estimated* serialized size, which can be several bytes longer than the encoded message; the
tail is uninitialised memory. DDS delivers (and rosbag2 records) the exact payload, and strict
readers such as ``rosbags`` reject data with more than 3 trailing bytes. :func:`serialize`
computes the real CDR length from the message fields (XCDR1 alignment, 4-byte encapsulation
header) and cuts the buffer there; the alignment padding, which the rmw leaves
uninitialised (heap bytes on the wire and in bags, and equal messages giving unequal bytes),
is set to zero. It is also the one reader of CDR in place (the nodes' hot subscriptions,
`run`'s monitor, the bags): header stamps, the force or vector after a Header, a
Float64MultiArray's data and label, a JointState's values. For each message class the first
trimmed buffer is deserialized and compared with the message; if that ever fails (or the
class has fields this module cannot size, e.g. wstring) buffers of that class are left
untrimmed.
"""

from __future__ import annotations

import struct
from collections.abc import Callable, Sequence
from typing import Any

from rclpy.serialization import deserialize_message, serialize_message
from rosidl_parser import definition as idl
from sensor_msgs.msg import JointState

from .msgdefs import UnknownMessageTypeError, message_class

__all__ = ["JointStateReader", "align", "array_label", "cdr_size", "doubles", "float64_array",
           "header_stamp", "joint_state", "padding", "serialize", "stamped_xy", "string_end",
           "strings_end"]

_PRIMITIVE_SIZES = {
    "boolean": 1,
    "octet": 1,
    "char": 1,
    "int8": 1,
    "uint8": 1,
    "int16": 2,
    "uint16": 2,
    "int32": 4,
    "uint32": 4,
    "float": 4,
    "int64": 8,
    "uint64": 8,
    "double": 8,
}
_ENCAPSULATION = 4  # CDR encapsulation header in front of the payload

# (message, position in payload, padding list or None) -> position after it; with a list,
# every alignment gap skipped is appended to it as (start, end) payload offsets
Walker = Callable[[Any, int, "list[tuple[int, int]] | None"], int]


class _UnsupportedError(Exception):
    pass


def _aligned(pos: int, n: int, pads: list[tuple[int, int]] | None) -> int:
    """``pos`` rounded up to a multiple of ``n`` (a power of two), the gap noted in ``pads``."""
    a = (pos + n - 1) & -n
    if pads is not None and a != pos:
        pads.append((pos, a))
    return a


def _str_end(value: str, pos: int, pads: list[tuple[int, int]] | None) -> int:
    n = len(value) if value.isascii() else len(value.encode("utf-8"))
    return _aligned(pos, 4, pads) + 4 + n + 1


def _element(t: Any) -> tuple[str, Any]:
    """Classify an element type: ("prim", size) | ("str", None) | ("msg", walker)."""
    if isinstance(t, idl.BasicType):
        size = _PRIMITIVE_SIZES.get(t.typename)
        if size is None:
            raise _UnsupportedError(t.typename)
        return "prim", size
    if isinstance(t, idl.AbstractWString):
        raise _UnsupportedError("wstring")
    if isinstance(t, idl.AbstractString):
        return "str", None
    if isinstance(t, idl.NamespacedType):
        try:
            cls = message_class("/".join([*t.namespaces, t.name]))
        except UnknownMessageTypeError as err:
            raise _UnsupportedError(str(err)) from None
        return "msg", _walker(cls)
    raise _UnsupportedError(type(t).__name__)


def _field_walker(attr: str, t: Any) -> Walker:
    if isinstance(t, idl.AbstractNestedType):
        kind, arg = _element(t.value_type)
        prefixed = isinstance(t, idl.AbstractSequence)
        fixed = None if prefixed else t.size
    else:
        kind, arg = _element(t)
        if kind == "prim":
            size = arg

            def prim(msg: Any, pos: int, pads: list[tuple[int, int]] | None) -> int:
                return _aligned(pos, size, pads) + size

            return prim
        if kind == "str":
            return lambda msg, pos, pads: _str_end(getattr(msg, attr), pos, pads)
        sub: Walker = arg
        return lambda msg, pos, pads: sub(getattr(msg, attr), pos, pads)

    def nested(msg: Any, pos: int, pads: list[tuple[int, int]] | None) -> int:
        values = getattr(msg, attr)
        if prefixed:
            pos = _aligned(pos, 4, pads) + 4
        n = len(values) if prefixed else fixed
        if kind == "prim":
            return _aligned(pos, arg, pads) + n * arg if n else pos
        if kind == "str":
            for value in values:
                pos = _str_end(value, pos, pads)
            return pos
        for value in values:
            pos = arg(value, pos, pads)
        return pos

    return nested


_walkers: dict[type[Any], Walker] = {}


def _walker(cls: type[Any]) -> Walker:
    walker = _walkers.get(cls)
    if walker is not None:
        return walker
    fields = [s[1:] for s in cls.__slots__ if s != "_check_fields"]
    types = list(cls.SLOT_TYPES)
    if not fields:  # empty messages carry one uint8 placeholder member
        walker = _field_walker("", idl.BasicType("uint8"))
    else:
        parts = [_field_walker(a, t) for a, t in zip(fields, types, strict=True)]

        def walker(msg: Any, pos: int, pads: list[tuple[int, int]] | None) -> int:
            for part in parts:
                pos = part(msg, pos, pads)
            return pos

    _walkers[cls] = walker
    return walker


def cdr_size(message: Any) -> int | None:
    """Exact CDR length in bytes (with the 4-byte header) of an rclpy message, or None."""
    try:
        return _ENCAPSULATION + _walker(type(message))(message, 0, None)
    except _UnsupportedError:
        return None


def _layout(message: Any) -> tuple[int, list[tuple[int, int]]] | None:
    """(CDR length, padding as (start, end) offsets into the buffer, the encapsulation
    header included), or None."""
    pads: list[tuple[int, int]] = []
    try:
        end = _walker(type(message))(message, 0, pads)
    except _UnsupportedError:
        return None
    return (_ENCAPSULATION + end,
            [(a + _ENCAPSULATION, b + _ENCAPSULATION) for a, b in pads])


def padding(message: Any) -> list[tuple[int, int]] | None:
    """The alignment padding of ``message``'s CDR bytes as (start, end) offsets into the
    buffer (encapsulation header included), or None if this module cannot size it."""
    layout = _layout(message)
    return None if layout is None else layout[1]


_verified: dict[type[Any], bool] = {}  # class -> trimming is known to be correct


def serialize(message: Any) -> bytes:
    """CDR bytes of an rclpy message (``serialize_message``, trimmed to the payload length,
    its padding zero)."""
    data = serialize_message(message)
    cls = type(message)
    ok = _verified.get(cls)
    if ok is False:
        return data
    layout = _layout(message)
    if layout is None or layout[0] > len(data):
        _verified[cls] = False
        return data
    size, pads = layout
    trimmed = bytearray(data[:size])
    for a, b in pads:  # the rmw leaves padding uninitialised (heap bytes): zeros instead
        trimmed[a:b] = bytes(b - a)
    trimmed = bytes(trimmed)
    if ok is None:
        try:
            decoded = deserialize_message(trimmed, cls)
            # repr() as fallback: NaN fields make == false although the data is intact
            _verified[cls] = decoded == message or repr(decoded) == repr(message)
        except Exception:  # the trimmed buffer did not decode: keep the rmw buffer as is
            _verified[cls] = False
        if not _verified[cls]:
            return data
    return trimmed


# -- reading little-endian CDR in place (the monitor's rows, the nodes' hot subscriptions) --
LE = b"\x00\x01"  # encapsulation: little-endian XCDR1, what Fast DDS sends
U32, STAMP, _D2 = struct.Struct("<I"), struct.Struct("<iI"), struct.Struct("<2d")


def align(pos: int, n: int) -> int:
    """``pos`` aligned to ``n`` bytes relative to the payload (after the 4-byte header)."""
    return _ENCAPSULATION + ((pos - _ENCAPSULATION + n - 1) & ~(n - 1))


def string_end(data: bytes, pos: int) -> int:
    """The offset after the CDR string at ``pos``."""
    return pos + 4 + U32.unpack_from(data, pos)[0]


def strings_end(data: bytes, pos: int) -> int:
    """The offset after the sequence of strings at ``pos`` (4-aligned), aligned to 4."""
    (n,) = U32.unpack_from(data, pos)
    pos += 4
    for _ in range(n):
        pos = align(string_end(data, pos), 4)
    return pos


def doubles(data: bytes, pos: int, most: int) -> tuple[tuple[float, ...], int]:
    """(the first ``most`` values or fewer, the offset after the sequence) of the sequence
    of doubles at ``pos`` (4-aligned)."""
    (n,) = U32.unpack_from(data, pos)
    start = align(pos + 4, 8)
    return struct.unpack_from(f"<{min(n, most)}d", data, start), start + 8 * n


def header_stamp(data: bytes) -> tuple[int, int, int]:
    """(sec, nanosec, offset after frame_id) of a message that starts with a Header."""
    sec, nsec = STAMP.unpack_from(data, 4)
    return sec, nsec, string_end(data, 12)


def stamped_xy(data: bytes) -> tuple[int, int, float, float] | None:
    """(sec, nanosec, x, y): the first two doubles after the Header (WrenchStamped's force,
    Vector3Stamped's vector); None unless little-endian CDR."""
    if data[:2] != LE:
        return None
    sec, nsec, pos = header_stamp(data)
    x, y = _D2.unpack_from(data, align(pos, 8))
    return sec, nsec, x, y


def float64_array(data: bytes) -> tuple[float, ...] | None:
    """The data of a Float64MultiArray; None unless little-endian CDR."""
    if data[:2] != LE:
        return None
    (dims,) = U32.unpack_from(data, 4)
    pos = 8
    for _ in range(dims):  # label, size, stride
        pos = align(string_end(data, pos), 4) + 8
    pos += 4  # data_offset
    (n,) = U32.unpack_from(data, pos)
    return doubles(data, pos, n)[0]


def array_label(data: bytes) -> bytes | None:
    """The label of a Float64MultiArray's first layout dimension (without its NUL); None
    unless little-endian CDR or without a dimension."""
    if data[:2] != LE:
        return None
    (dims,) = U32.unpack_from(data, 4)
    if not dims:
        return None
    (n,) = U32.unpack_from(data, 8)
    return data[12:12 + n - 1]


def joint_state(data: bytes, most: int) -> tuple[int, int, tuple[float, ...], tuple[float, ...]]:
    """(sec, nanosec, the first ``most`` positions, velocities) of a little-endian JointState,
    its names walked whatever they are."""
    sec, nsec, pos = header_stamp(data)
    q, pos = doubles(data, strings_end(data, align(pos, 4)), most)
    dq, _ = doubles(data, pos, most)
    return sec, nsec, q, dq


class JointStateReader:
    """Position and velocity of the joints ``names`` (in that order) from a raw JointState:
    read at their offsets when the message names exactly these joints in this order (or
    none), else decoded in full and looked up by name. The name sequence is compared
    without its alignment padding: CDR leaves those bytes unspecified (rclpy's serializer
    leaves them uninitialised, so a template's padding is whatever the heap held)."""

    def __init__(self, names: Sequence[str]) -> None:
        self.names = list(names)
        n = len(self.names)
        # (offset from the sequence's 4-aligned start, bytes) of each run between paddings
        self._runs: list[tuple[int, bytes]] = []
        run = bytearray(U32.pack(n))
        at = 0
        for name in self.names:
            b = name.encode() + b"\x00"
            run += U32.pack(len(b)) + b
            self._runs.append((at, bytes(run)))
            at += len(run) + (-len(run) % 4)
            run = bytearray()
        self._names_len = at  # up to the 4-aligned offset after the names (n > 0)
        self._none = U32.pack(0)
        self._n = n
        self.full_decodes = 0  # messages read by name (another shape, or big-endian)

    def _named(self, data: bytes, pos: int) -> bool:
        return all(data.startswith(run, pos + at) for at, run in self._runs)

    def read(self, data: bytes) -> tuple[int, int, tuple[float, ...], tuple[float, ...]]:
        """(sec, nanosec, positions, velocities); raises ValueError (or IndexError) when the
        message lacks one of the joints."""
        if data[:2] != LE:
            return self._by_name(data)
        sec, nsec, pos = header_stamp(data)
        pos = align(pos, 4)
        if self._n and self._named(data, pos):
            pos += self._names_len
        elif data.startswith(self._none, pos):
            pos += 4
        else:
            return self._by_name(data)
        q, pos = doubles(data, pos, self._n)
        dq, _ = doubles(data, pos, self._n)
        if len(q) < self._n or len(dq) < self._n:
            raise IndexError("joint_states: fewer values than joints")
        return sec, nsec, q, dq

    def _by_name(self, data: bytes) -> tuple[int, int, tuple[float, ...], tuple[float, ...]]:
        self.full_decodes += 1
        msg = deserialize_message(data, JointState)
        idx = (range(self._n) if not msg.name or list(msg.name) == self.names
               else [list(msg.name).index(n) for n in self.names])
        s = msg.header.stamp
        return (s.sec, s.nanosec, tuple(msg.position[i] for i in idx),
                tuple(msg.velocity[i] for i in idx))
