"""A ``core.scene.Scene`` as a ``visualization_msgs/MarkerArray`` in frame ``world`` (the
arm's base frame, the plane z = 0), as RViz and Foxglove draw it.

One message holds every marker (namespace, id 0), each replacing its previous version:
``links`` (LINE_STRIP base → elbow → end point), ``joints`` (SPHERE_LIST base, elbow),
``end_effector`` (SPHERE at the end point), ``sensor_spring`` (LINE_STRIP zig-zag from the
end point to the tool: the sensor's deflection), ``environment`` (CUBE, the block with its
face where the environment is now: at the tool, or for a unilateral surface the surface
until the tool pushes it in), ``environment_rest`` (LINE_STRIP, the block's outline at rest:
for a unilateral surface, where the surface is), ``force`` (ARROW, measured F_s) and
``desired_force`` (ARROW, F_d; DELETE while F_d is unknown). Used by ``plant_sim`` (one
message reused) and the bags of ``simulate`` (bag/suite.py).
"""

from __future__ import annotations

import math

from builtin_interfaces.msg import Time
from geometry_msgs.msg import Point
from std_msgs.msg import ColorRGBA
from visualization_msgs.msg import Marker, MarkerArray

from sliding_force.core.scene import SPRING_COILS, Scene, arrow, block, spring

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


def _marker(ns: str, kind: int, scale: tuple[float, float, float], n_points: int = 0
            ) -> Marker:
    m = Marker(ns=ns, id=0, type=kind, action=Marker.ADD)
    m.header.frame_id = FRAME
    m.pose.orientation.w = 1.0
    m.scale.x, m.scale.y, m.scale.z = scale
    r, g, b, a = COLORS[ns]
    m.color = ColorRGBA(r=r, g=g, b=b, a=a)
    m.points = [Point() for _ in range(n_points)]
    return m


def _set_points(m: Marker, pts) -> None:
    for p, (x, y) in zip(m.points, pts, strict=True):
        p.x, p.y = float(x), float(y)


class SceneMarkers:
    """The MarkerArray of a drawn sample, built once; :meth:`update` writes a new sample
    into it in place (a publish serialises it at once, so reuse is safe)."""

    def __init__(self) -> None:
        w = LINK_WIDTH
        self.links = _marker("links", Marker.LINE_STRIP, (w, 0.0, 0.0), 3)
        self.joints = _marker("joints", Marker.SPHERE_LIST, (0.08, 0.08, 0.08), 2)
        self.end = _marker("end_effector", Marker.SPHERE, (0.06, 0.06, 0.06))
        self.spring = _marker("sensor_spring", Marker.LINE_STRIP, (0.006, 0.0, 0.0),
                              2 * SPRING_COILS + 1)
        self.env = _marker("environment", Marker.CUBE, (BLOCK, BLOCK, 0.05))
        self.rest = _marker("environment_rest", Marker.LINE_STRIP, (0.005, 0.0, 0.0), 5)
        arrow_scale = (0.02, 0.04, 0.05)  # shaft, head diameter, head length (m)
        self.force = _marker("force", Marker.ARROW, arrow_scale, 2)
        self.desired = _marker("desired_force", Marker.ARROW, arrow_scale, 2)
        self.all = [self.links, self.joints, self.end, self.spring, self.env, self.rest,
                    self.force, self.desired]
        self.msg = MarkerArray(markers=self.all)

    def update(self, sc: Scene, stamp: Time, force_scale: float) -> MarkerArray:
        """The markers of ``sc`` stamped ``stamp``, arrows ``force_scale`` m/N."""
        for m in self.all:
            m.header.stamp = stamp
        _set_points(self.links, (sc.base, sc.elbow, sc.end))
        _set_points(self.joints, (sc.base, sc.elbow))
        self.end.pose.position.x, self.end.pose.position.y = sc.end
        _set_points(self.spring, spring(sc.end, sc.tool, 0.03))
        c, s = math.cos(sc.approach), math.sin(sc.approach)
        pos = self.env.pose.position
        pos.x, pos.y = sc.surface[0] + 0.5 * BLOCK * c, sc.surface[1] + 0.5 * BLOCK * s
        q = self.env.pose.orientation
        q.z, q.w = math.sin(0.5 * sc.approach), math.cos(0.5 * sc.approach)
        _set_points(self.rest, block(sc, BLOCK, at_rest=True))
        _set_points(self.force, arrow(sc.end, sc.force, force_scale))
        if sc.desired is None:
            self.desired.action = Marker.DELETE
        else:
            self.desired.action = Marker.ADD
            _set_points(self.desired, arrow(sc.end, sc.desired, force_scale))
        return self.msg


def marker_array(sc: Scene, stamp: Time, force_scale: float) -> MarkerArray:
    """The markers of one drawn sample, as a new message (:class:`SceneMarkers` reuses one)."""
    return SceneMarkers().update(sc, stamp, force_scale)
