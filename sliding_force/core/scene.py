"""What a viewer draws of one sample: the arm, the sensor spring, the environment and the
force arrows, as points in the arm's base frame (m; the plane z = 0).

The arm comes from the one forward kinematics (``Arm.elbow``, ``Arm.fk``, kernel/arm.py).
The contact region can be magnified: every displacement from the contact point
c = fk(q0) (the end point x_r, the environment's deformation x_e, so the sensor's deflection
x_r − x_e too) is drawn ``deformation_scale`` times its size; 1 (the default) is true to
scale, where the end point is exactly fk(q). Used by ``plant_sim``'s markers
(sliding_force/markers.py) and ``plot --animate`` (analysis/animate.py).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from .arm import Arm
from .mat2 import Vec2

SPRING_COILS = 6  # zig-zags of the drawn sensor spring


@dataclass(frozen=True)
class Scene:
    """One sample as drawn (m, base frame). ``desired`` is None when F_d is unknown."""

    base: Vec2
    elbow: Vec2
    end: Vec2  # the drawn end point (fk(q) at deformation_scale 1)
    contact: Vec2  # the tool's start, fk(q0)
    tool: Vec2  # the tool (the sensor spring's far end) now: c + scale·x_e
    surface: Vec2  # the environment's face now (bilateral: the tool; unilateral: the
    #                surface, pushed in to the tool while it penetrates)
    rest: Vec2  # the environment's face at rest (bilateral: c; unilateral: the surface)
    approach: float  # rad, direction from the base to the contact point (the block's axis)
    force: Vec2  # measured F_s, N
    desired: Vec2 | None  # F_d, N


def scene(arm: Arm, q: Vec2, x_e: Vec2, force: Vec2, desired: Vec2 | None = None,
          deformation_scale: float = 1.0, surface: Vec2 | None = None) -> Scene:
    """The drawing of joint angles ``q`` (rad), the environment's state ``x_e`` (m; with a
    unilateral ``surface``, m per axis from the tool's start, the tool's position), measured
    force ``force`` and desired force ``desired`` (N)."""
    c = arm.x0
    e = arm.fk(q)
    s = deformation_scale
    end = (c[0] + s * (e[0] - c[0]), c[1] + s * (e[1] - c[1]))
    tool = (c[0] + s * x_e[0], c[1] + s * x_e[1])
    if surface is None:
        face, rest = tool, c
    else:
        face = (c[0] + s * max(x_e[0], surface[0]), c[1] + s * max(x_e[1], surface[1]))
        rest = (c[0] + s * surface[0], c[1] + s * surface[1])
    return Scene(base=(0.0, 0.0), elbow=arm.elbow(q), end=end, contact=c, tool=tool,
                 surface=face, rest=rest, approach=math.atan2(c[1], c[0]), force=force,
                 desired=desired)


def drawn_surface(environment) -> Vec2 | None:
    """What :func:`scene` takes as ``surface`` for an environment's parameters
    (core.environment.EnvironmentParams): the unilateral surface (m per axis), else None."""
    if environment.contact == "unilateral":
        return (float(environment.surface[0]), float(environment.surface[1]))
    return None


def spring(a: Vec2, b: Vec2, width: float, coils: int = SPRING_COILS) -> list[Vec2]:
    """A zig-zag from ``a`` to ``b`` of ``coils`` teeth, ``width`` m wide (the sensor)."""
    dx, dy = b[0] - a[0], b[1] - a[1]
    n = math.hypot(dx, dy)
    # perpendicular of the spring's axis; along the approach if the spring has no length
    px, py = (-dy / n, dx / n) if n > 1e-12 else (0.0, 1.0)
    pts = [a]
    for i in range(1, 2 * coils):
        f = i / (2 * coils)
        side = 0.5 * width * (1 if i % 2 else -1)
        pts.append((a[0] + f * dx + side * px, a[1] + f * dy + side * py))
    pts.append(b)
    return pts


def block(sc: Scene, size: float, at_rest: bool = False) -> list[Vec2]:
    """The environment: a square of side ``size`` (m) beyond the contact point, its near
    face centred on the surface (or, ``at_rest``, on the contact point), closed outline."""
    p = sc.rest if at_rest else sc.surface
    ux, uy = math.cos(sc.approach), math.sin(sc.approach)
    vx, vy = -uy, ux
    h = 0.5 * size
    corners = [(0.0, -h), (size, -h), (size, h), (0.0, h), (0.0, -h)]
    return [(p[0] + a * ux + b * vx, p[1] + a * uy + b * vy) for a, b in corners]


def arrow(start: Vec2, force: Vec2, scale: float) -> tuple[Vec2, Vec2]:
    """An arrow for ``force`` (N) from ``start``, ``scale`` m per N."""
    return start, (start[0] + scale * force[0], start[1] + scale * force[1])
