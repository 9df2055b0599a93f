"""The loop's messages as raw CDR (nodes/wire.py) against rclpy's own serialization: every
template gives the bytes ``serialize`` gives (``serialize_message``'s, trimmed, its
uninitialised padding zeroed), every reader the values of
``deserialize_message``; a JointState of another shape is read by name, and big-endian
messages (made by hand) through the full decode."""

from __future__ import annotations

import random
import struct

import pytest
from builtin_interfaces.msg import Time
from rclpy.serialization import deserialize_message, serialize_message
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64MultiArray, MultiArrayDimension, MultiArrayLayout

from sliding_force.bag import cdr
from sliding_force.bag.cdr import serialize
from sliding_force.nodes import runtime, wire

NAMES = ["joint1", "joint2"]
rng = random.Random(7)


def same_cdr(raw: bytes, msg) -> bool:
    """The bytes of ``msg`` as rclpy serializes it, padding zero, and they decode to it."""
    return raw == serialize(msg) and deserialize_message(raw, type(msg)) == msg


def _values(n: int) -> list[float]:
    return [rng.uniform(-1e3, 1e3) for _ in range(n)]


def test_joint_state_template_equals_rclpy_and_reads_back():
    t = wire.CdrTemplate(JointState(name=NAMES, position=[0.0] * 2, velocity=[0.0] * 2,
                                    effort=[0.0] * 2),
                         [f"{f}[{i}]" for f in ("position", "velocity", "effort")
                          for i in (0, 1)])
    reader = cdr.JointStateReader(NAMES)
    for k in (0, 1, 999, 12_345_678):
        v = _values(6)
        sec, nsec = runtime.stamp_parts(k, 1000.0)
        raw = t.fill(v, sec, nsec)
        msg = JointState(name=NAMES, position=v[0:2], velocity=v[2:4], effort=v[4:6])
        msg.header.stamp.sec, msg.header.stamp.nanosec = sec, nsec
        assert same_cdr(raw, msg)
        assert reader.read(raw) == (sec, nsec, tuple(v[0:2]), tuple(v[2:4]))
        assert runtime.index_of(sec, nsec, 1000.0) == k


def test_wrench_and_arrays_equal_rclpy():
    w = wire.CdrTemplate(runtime.wrench_message(), ["wrench.force.x", "wrench.force.y"])
    f = _values(2)
    raw = w.fill(f, 3, 4_000_000)
    msg = runtime.wrench_message()
    msg.header.stamp.sec, msg.header.stamp.nanosec = 3, 4_000_000
    msg.wrench.force.x, msg.wrench.force.y = f
    assert same_cdr(raw, msg)
    assert wire.wrench_force(raw) == (3, 4_000_000, *f)
    v3 = wire.CdrTemplate(runtime.vector3(Time(), "environment", (0.0, 0.0)),
                          ["vector.x", "vector.y"])
    xy = _values(2)
    assert same_cdr(v3.fill(xy, 5, 6), runtime.vector3(Time(sec=5, nanosec=6), "environment",
                                                       xy))
    m = wire.CdrTemplate(runtime.matrix2((0.0,) * 4), [f"data[{i}]" for i in range(4)])
    v = _values(4)
    assert same_cdr(m.fill(v), runtime.matrix2(v))
    assert wire.effort(m.fill(v)) == (tuple(v), None)  # its labels name no sample
    # rclpy's own (untrimmed) bytes read the same
    assert wire.effort(serialize_message(Float64MultiArray(data=v))) == (tuple(v), None)


def test_the_effort_names_the_sample_it_answers():
    """The controller's effort: forward_command_controller's data, and the stamp of the
    sample it answers in its one layout dimension's label, fixed width."""
    e = wire.EffortTemplate(2)
    tau = _values(2)
    for stamp in ((0, 0), (12, 345_000_000), (2_147_483_647, 999_999_999)):
        raw = e.fill(tau, *stamp)
        want = Float64MultiArray(data=tau, layout=MultiArrayLayout(dim=[MultiArrayDimension(
            label=f"joints; answers {stamp[0]:010d}.{stamp[1]:09d}", size=2, stride=2)]))
        assert same_cdr(raw, want)
        assert wire.effort(raw) == (tuple(tau), stamp)
        assert wire.effort(serialize_message(want)) == (tuple(tau), stamp)
    none = e.fill(tau, None)
    assert wire.effort(none) == (tuple(tau), None)
    assert deserialize_message(none, Float64MultiArray).layout.dim[0].label.startswith(
        "joints; answers none")
    # another controller's labels are not read as a stamp
    other = Float64MultiArray(data=tau, layout=MultiArrayLayout(dim=[MultiArrayDimension(
        label="joints; answers 00000000xx.000000000", size=2, stride=2)]))
    assert wire.effort(serialize_message(other)) == (tuple(tau), None)
    with pytest.raises(ValueError):
        wire.CdrTemplate(Float64MultiArray(data=[0.0]), ["data[0]"], text="x").fill(
            [1.0], text=b"xy")


def _padding(raw: bytes, msg_type) -> list[int]:
    """The offsets of ``raw`` whose value rclpy's decode ignores (alignment padding)."""
    ref = deserialize_message(raw, msg_type)
    out = []
    for i in range(4, len(raw)):
        b = bytearray(raw)
        b[i] ^= 0xFF
        try:
            if deserialize_message(bytes(b), msg_type) == ref:
                out.append(i)
        except Exception:  # noqa: BLE001 - a length or a terminator changed: not padding
            pass
    return out


def _loop_messages() -> list:
    labelled = Float64MultiArray(data=[1.0, 2.0])
    labelled.layout.dim.append(MultiArrayDimension(label="s12", size=2, stride=2))
    return [JointState(name=NAMES, position=[1.5, -2.5], velocity=[3.5, -4.5], effort=[0.0] * 2),
            JointState(name=["a", "bcd", "ef"], position=[1.0, 2.0, 3.0]),
            runtime.wrench_message(), runtime.vector3(Time(), runtime.SENSOR_FRAME, (1.0, 2.0)),
            Float64MultiArray(data=[1.0, 2.0, 3.0]), labelled]


@pytest.mark.parametrize("msg", _loop_messages(), ids=lambda m: type(m).__name__)
def test_padding_is_found_by_the_layout_and_written_as_zeros(monkeypatch, msg):
    """The padding ``cdr.padding`` computes from the fields is exactly what rclpy's decoder
    ignores; with heap garbage there (rclpy leaves it uninitialised), ``serialize`` and a
    template built on it send zeros."""
    raw = bytearray(serialize_message(msg))
    pads = [i for a, b in cdr.padding(msg) for i in range(a, b)]
    assert pads == _padding(bytes(raw[:cdr.cdr_size(msg)]), type(msg))  # no tail
    for i in pads:
        raw[i] = 0xAB
    monkeypatch.setattr(cdr, "serialize_message", lambda m: bytes(raw))
    cdr._verified.pop(type(msg), None)
    data = cdr.serialize(msg)
    assert len(data) == cdr.cdr_size(msg) and deserialize_message(data, type(msg)) == msg
    assert [data[i] for i in pads] == [0] * len(pads)
    assert cdr._verified[type(msg)]


def test_a_joint_state_with_any_padding_bytes_is_read_at_its_offsets(monkeypatch):
    """Padding is unspecified in CDR (rclpy leaves it uninitialised, so the plant's template
    carries whatever the heap held): it must not send the reader to the full decode."""
    msg = JointState(name=NAMES, position=[1.5, -2.5], velocity=[3.5, -4.5], effort=[0.0] * 2)
    msg.header.stamp.sec, msg.header.stamp.nanosec = 12, 345
    raw = bytearray(serialize_message(msg))
    pads = _padding(bytes(raw), JointState)
    assert len(pads) >= 5  # after frame_id, after each name (the doubles are 8-aligned here)
    for i in pads:
        raw[i] = 0xAB
    assert deserialize_message(bytes(raw), JointState) == msg

    def full_decode(*_a):
        raise AssertionError("decoded in full")

    monkeypatch.setattr(wire, "deserialize_message", full_decode)
    assert cdr.JointStateReader(NAMES).read(bytes(raw)) == (12, 345, (1.5, -2.5),
                                                                (3.5, -4.5))


def test_a_joint_state_of_another_shape_is_read_by_name():
    reader = cdr.JointStateReader(NAMES)
    msg = JointState(name=["gripper", "joint2", "joint1"], position=[9.0, 2.0, 1.0],
                     velocity=[9.0, 20.0, 10.0])
    msg.header.frame_id = "base_link"
    assert reader.read(serialize_message(msg))[2:] == ((1.0, 2.0), (10.0, 20.0))
    nameless = JointState(position=[1.0, 2.0, 3.0], velocity=[4.0, 5.0, 6.0])
    assert reader.read(serialize(nameless))[2:] == ((1.0, 2.0), (4.0, 5.0))
    with pytest.raises(ValueError):
        reader.read(serialize(JointState(name=["a", "b"], position=[1.0, 2.0],
                                         velocity=[1.0, 2.0])))
    with pytest.raises(IndexError):
        reader.read(serialize(JointState(name=NAMES, position=[1.0], velocity=[1.0])))


class _BigEndian:
    """Hand-made big-endian CDR (Fast DDS here always sends little-endian), to reach the
    readers' full-decode fallback."""

    def __init__(self) -> None:
        self.b = bytearray()

    def _align(self, n: int) -> None:
        self.b += b"\x00" * (-len(self.b) % n)

    def u32(self, v: int) -> _BigEndian:
        self._align(4)
        self.b += struct.pack(">I", v)
        return self

    def text(self, t: str) -> _BigEndian:
        raw = t.encode() + b"\x00"
        self.u32(len(raw))
        self.b += raw
        return self

    def doubles(self, vs: list[float], counted: bool = True) -> _BigEndian:
        if counted:
            self.u32(len(vs))
        self._align(8)
        self.b += struct.pack(f">{len(vs)}d", *vs)
        return self

    def header(self, sec: int, nsec: int, frame: str) -> _BigEndian:
        return self.u32(sec).u32(nsec).text(frame)

    def bytes(self) -> bytes:
        return b"\x00\x00\x00\x00" + bytes(self.b)  # CDR_BE encapsulation


def test_big_endian_messages_are_decoded_in_full():
    label = "joints; answers 0000000012.345000000"
    eff = _BigEndian().u32(1).text(label).u32(2).u32(2).u32(0).doubles([1.5, -2.5]).bytes()
    assert wire.effort(eff) == ((1.5, -2.5), (12, 345_000_000))
    w = _BigEndian().header(3, 4, "ft_sensor").doubles([7.0, -8.0, 0.0, 0.0, 0.0, 0.0],
                                                        counted=False).bytes()
    assert wire.wrench_force(w) == (3, 4, 7.0, -8.0)
    b = _BigEndian().header(5, 6, "").u32(3)
    for name in ("gripper", "joint2", "joint1"):
        b.text(name)
    js = b.doubles([9.0, 2.0, 1.0]).doubles([9.0, 20.0, 10.0]).doubles([]).bytes()
    assert cdr.JointStateReader(NAMES).read(js) == (5, 6, (1.0, 2.0), (10.0, 20.0))
