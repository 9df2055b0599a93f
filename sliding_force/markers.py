"""A ``core.scene.Scene`` as a ``visualization_msgs/MarkerArray`` in frame ``world`` (the
arm's base frame, the plane z = 0), as RViz and Foxglove draw it.

One message holds every marker (namespace, id 0), each replacing its previous version:
``links`` (LINE_STRIP base → elbow → end point), ``joints`` (SPHERE_LIST base, elbow),
``end_effector`` (SPHERE at the end point), ``sensor_spring`` (LINE_STRIP zig-zag from the
end point to the environment's surface: the sensor's deflection), ``environment`` (CUBE, the
block at its deformation x_e), ``environment_rest`` (LINE_STRIP, the block's outline at
rest), ``force`` (ARROW, measured F_s) and ``desired_force`` (ARROW, F_d; DELETE while F_d is
unknown). Used by ``plant_sim`` and the bags of ``simulate`` (bag/suite.py).
"""

from __future__ import annotations

import math

from builtin_interfaces.msg import Time
from geometry_msgs.msg import Point
from std_msgs.msg import ColorRGBA
from visualization_msgs.msg import Marker, MarkerArray

from sliding_force.core.scene import Scene, arrow, block, spring

FRAME = "world"
LINK_WIDTH = 0.04  # m
BLOCK = 0.25  # m, side of the drawn environment
COLORS = {"links": (0.6, 0.6, 0.65, 1.0), "joints": (0.2, 0.2, 0.25, 1.0),
          "end_effector": (1.0, 0.55, 0.0, 1.0), "sensor_spring": (0.9, 0.9, 0.1, 1.0),
          "environment": (0.2, 0.45, 0.9, 0.6), "environment_rest": (0.8, 0.8, 0.8, 1.0),
          "force": (0.9, 0.1, 0.1, 1.0), "desired_force": (0.1, 0.8, 0.2, 0.8)}
NAMESPACES = tuple(COLORS)


def _pt(p: tuple[float, float]) -> Point:
    return Point(x=float(p[0]), y=float(p[1]), z=0.0)


def _marker(stamp: Time, ns: str, kind: int) -> Marker:
    m = Marker(ns=ns, id=0, type=kind, action=Marker.ADD)
    m.header.stamp = stamp
    m.header.frame_id = FRAME
    m.pose.orientation.w = 1.0
    r, g, b, a = COLORS[ns]
    m.color = ColorRGBA(r=r, g=g, b=b, a=a)
    return m


def _line(stamp: Time, ns: str, pts: list, width: float) -> Marker:
    m = _marker(stamp, ns, Marker.LINE_STRIP)
    m.scale.x = width
    m.points = [_pt(p) for p in pts]
    return m


def _arrow(stamp: Time, ns: str, start, force, scale: float) -> Marker:
    m = _marker(stamp, ns, Marker.ARROW)
    m.points = [_pt(p) for p in arrow(start, force, scale)]
    m.scale.x, m.scale.y, m.scale.z = 0.02, 0.04, 0.05  # shaft, head diameter, head length
    return m


def marker_array(sc: Scene, stamp: Time, force_scale: float) -> MarkerArray:
    """The markers of one drawn sample, stamped ``stamp``; arrows ``force_scale`` m/N."""
    links = _line(stamp, "links", [sc.base, sc.elbow, sc.end], LINK_WIDTH)
    joints = _marker(stamp, "joints", Marker.SPHERE_LIST)
    joints.scale.x = joints.scale.y = joints.scale.z = 0.08
    joints.points = [_pt(sc.base), _pt(sc.elbow)]
    end = _marker(stamp, "end_effector", Marker.SPHERE)
    end.scale.x = end.scale.y = end.scale.z = 0.06
    end.pose.position = _pt(sc.end)
    env = _marker(stamp, "environment", Marker.CUBE)
    c, s = math.cos(sc.approach), math.sin(sc.approach)
    env.pose.position = _pt((sc.surface[0] + 0.5 * BLOCK * c, sc.surface[1] + 0.5 * BLOCK * s))
    env.pose.orientation.z, env.pose.orientation.w = (math.sin(0.5 * sc.approach),
                                                      math.cos(0.5 * sc.approach))
    env.scale.x = env.scale.y = BLOCK
    env.scale.z = 0.05
    out = [links, joints, end,
           _line(stamp, "sensor_spring", spring(sc.end, sc.surface, 0.03), 0.006),
           env, _line(stamp, "environment_rest", block(sc, BLOCK, at_rest=True), 0.005),
           _arrow(stamp, "force", sc.end, sc.force, force_scale)]
    if sc.desired is None:
        out.append(Marker(ns="desired_force", id=0, action=Marker.DELETE))
    else:
        out.append(_arrow(stamp, "desired_force", sc.end, sc.desired, force_scale))
    return MarkerArray(markers=out)
