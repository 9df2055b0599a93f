"""The 2-link arm as a URDF (what ``robot_description`` carries, as robot_state_publisher,
RViz and Foxglove read it), built from a scenario's arm parameters.

Links ``world`` → ``base_link`` (fixed) → ``link_1`` → ``link_2`` → ``end_effector``
(fixed, at the end point); the two joints are continuous, about z, named ``joint_names``
(``arm.joint_names``, as in JointState). Lengths in m, masses in kg; the inertial follows
``arm.mass_model`` ("point": the mass at the link's distal end; "rod": a uniform rod).
"""

from __future__ import annotations

from collections.abc import Sequence
from xml.sax.saxutils import quoteattr

from .arm import ArmParams

RADIUS = 0.025  # m, the links' drawn radius (visual only)
POINT_INERTIA = 1e-6  # kg·m², a point mass's (URDF viewers want a positive inertia)


def _link(name: str, length: float, mass: float, model: str) -> str:
    com = length if model == "point" else 0.5 * length
    izz = POINT_INERTIA if model == "point" else mass * length ** 2 / 12.0
    return f"""  <link name="{name}">
    <visual>
      <origin xyz="{0.5 * length!r} 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="{RADIUS!r}" length="{length!r}"/></geometry>
      <material name="grey"/>
    </visual>
    <inertial>
      <origin xyz="{com!r} 0 0"/>
      <mass value="{mass!r}"/>
      <inertia ixx="{POINT_INERTIA!r}" ixy="0" ixz="0" iyy="{max(izz, POINT_INERTIA)!r}"
               iyz="0" izz="{max(izz, POINT_INERTIA)!r}"/>
    </inertial>
  </link>
"""


def _joint(name: str, kind: str, parent: str, child: str, x: float) -> str:
    axis = '\n    <axis xyz="0 0 1"/>' if kind == "continuous" else ""
    return f"""  <joint name={quoteattr(name)} type="{kind}">
    <parent link="{parent}"/>
    <child link="{child}"/>
    <origin xyz="{x!r} 0 0" rpy="0 0 0"/>{axis}
  </joint>
"""


def arm_urdf(params: ArmParams, joint_names: Sequence[str], name: str = "sliding_force_arm"
             ) -> str:
    """The URDF text of the arm ``params`` with joints ``joint_names`` (2 names)."""
    (l1, l2), (m1, m2) = params.lengths, params.masses
    j1, j2 = joint_names
    return (f'<?xml version="1.0"?>\n<robot name={quoteattr(name)}>\n'
            '  <material name="grey"><color rgba="0.6 0.6 0.65 1"/></material>\n'
            '  <link name="world"/>\n  <link name="base_link"/>\n'
            + _joint("base_joint", "fixed", "world", "base_link", 0.0)
            + _link("link_1", l1, m1, params.mass_model)
            + _joint(j1, "continuous", "base_link", "link_1", 0.0)
            + _link("link_2", l2, m2, params.mass_model)
            + _joint(j2, "continuous", "link_1", "link_2", l1)
            + '  <link name="end_effector"/>\n'
            + _joint("end_effector_joint", "fixed", "link_2", "end_effector", l2)
            + "</robot>\n")
