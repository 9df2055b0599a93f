"""``plant_sim``'s display topics (docs/nodes.md, "Seeing the arm"): ``~/markers`` every
round(control_rate / ``viz.rate``) samples while someone subscribes, the latched
``robot_description`` (the arm's URDF), and the controller's F_d for the desired-force
arrow, subscribed only while the markers are watched (so a bare loop pays for none of it,
and the controller's ``~/state/*`` stay unpublished when nobody else reads them).
"""

from __future__ import annotations

from typing import Any

from builtin_interfaces.msg import Time
from geometry_msgs.msg import Vector3Stamped
from rclpy.node import Node
from std_msgs.msg import String
from visualization_msgs.msg import MarkerArray

from sliding_force.core.arm import Arm
from sliding_force.core.scene import scene
from sliding_force.core.urdf import arm_urdf
from sliding_force.markers import SceneMarkers
from sliding_force.nodes import runtime

MARKERS = "~/markers"


class PlantViz:
    """Publishes the drawing of a sample; ``values`` are the node's live parameters."""

    def __init__(self, node: Node, arm: Arm, values: dict[str, Any], rate: float,
                 mode: str, surface: tuple[float, float] | None = None) -> None:
        self.node, self.arm, self.values, self.rate = node, arm, values, rate
        self.surface = surface  # a unilateral surface (m per axis from the tool's start)
        self.pub = node.create_publisher(MarkerArray, MARKERS, runtime.sensor_qos(mode))
        self.pub_urdf = node.create_publisher(String, runtime.ROBOT_DESCRIPTION,
                                              runtime.LATCHED_QOS)
        self.pub_urdf.publish(String(data=arm_urdf(arm.params, values["arm.joint_names"])))
        self.listeners = runtime.Listeners([self.pub], every=6)  # ~0.2 s at 30 Hz
        self.sub_fd = None
        self.desired: tuple[float, float] | None = None  # the newest F_d received, N
        self.markers = SceneMarkers()
        x0 = arm.params.q0
        scene(arm, x0, (0.0, 0.0), (0.0, 0.0))  # loads the compiled FK now, not in the loop

    def _on_desired(self, msg: Vector3Stamped) -> None:
        self.desired = (msg.vector.x, msg.vector.y)

    def sample(self, k: int, x: tuple, force: tuple[float, float], stamp: Time) -> None:
        """Sample ``k`` (state ``x``, measured force N, its stamp): markers if one is due."""
        if k % max(1, round(self.rate / self.values["viz.rate"])):
            return
        if not self.listeners:
            if self.sub_fd is not None:
                self.node.destroy_subscription(self.sub_fd)
                self.sub_fd, self.desired = None, None
            return
        if self.sub_fd is None:
            self.sub_fd = self.node.create_subscription(
                Vector3Stamped, runtime.DESIRED_FORCE, self._on_desired, runtime.SENSOR_SUB_QOS)
        sc = scene(self.arm, (x[0], x[1]), (x[4], x[5]), (float(force[0]), float(force[1])),
                   self.desired, self.values["viz.deformation_scale"], self.surface)
        self.pub.publish(self.markers.update(sc, stamp, self.values["viz.force_scale"]))
