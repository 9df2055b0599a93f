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
