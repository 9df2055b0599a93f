"""What flows through a controller once per period: the sample in, the reference, the output."""

from __future__ import annotations

from dataclasses import dataclass

from .mat2 import Mat2, Vec2


@dataclass(frozen=True)
class Sample:
    """What the controller reads in one period: joint state (rad, rad/s) and force (N)."""

    q: Vec2
    dq: Vec2
    F_s: Vec2


@dataclass(frozen=True)
class Reference:
    """Desired force and its first two derivatives at one instant (N, N/s, N/s²)."""

    F_d: Vec2
    dF_d: Vec2 = (0.0, 0.0)
    ddF_d: Vec2 = (0.0, 0.0)


@dataclass(frozen=True)
class ControlOutput:
    """The effort (N·m) and the internal signals users plot."""

    tau: Vec2
    u: Vec2
    s: Vec2
    F_d: Vec2
    dF_s: Vec2
    x_e: Vec2
    dx_e: Vec2
    K_hat: Mat2
    D_k: Mat2
    estimator_error: Vec2
    task: Vec2 = (0.0, 0.0)  # the task's phase code (kernel/layout.PHASES), contacts lost
