"""Passive environments: H_e ẍ_e + C_e(ẋ_e) ẋ_e + K_e(x_e) x_e = F_s (eq. 1, second line).

x_e is the environment's deformation from its rest point (m), F_s the force the sensor
transmits to it (N). Passivity is checked when a model is built: the inertia must be
symmetric positive definite, the damping must dissipate (symmetric part positive
semi-definite) and the spring force must derive from a potential that is bounded below.
"""

from __future__ import annotations

from dataclasses import dataclass

from .mat2 import Mat2, Vec2, eig_sym, is_symmetric, mv


class NotPassiveError(ValueError):
    """The environment could deliver unbounded energy; it is not simulated."""


@dataclass(frozen=True)
class LinearStiffness:
    """Constant stiffness matrix K_e (N/m)."""

    matrix: Mat2

    def force(self, x: Vec2) -> Vec2:
        return mv(self.matrix, x)

    def matrix_at(self, x: Vec2) -> Mat2:
        return self.matrix

    @property
    def constant(self) -> bool:
        return True

    def check_passive(self) -> None:
        if not is_symmetric(self.matrix):
            raise NotPassiveError(
                f"stiffness matrix {self.matrix} is not symmetric: its force field is not "
                "conservative and can pump energy into the robot"
            )
        lo, _ = eig_sym(self.matrix)
        if lo < 0.0:
            raise NotPassiveError(
                f"stiffness matrix {self.matrix} has a negative eigenvalue ({lo:.4g} N/m): "
                "its potential is unbounded below"
            )


@dataclass(frozen=True)
class SaturatingStiffness:
    """Section 4.2's nonlinear, coupled stiffness.

    K_e(x) = [[f(x_1), k_c], [k_c, f(x_2)]] with f(x) = slope·|x| for |x| ≤ knee and
    f(x) = plateau above (published: slope 5·10⁵ N/m², knee 2·10⁻³ m, plateau 500 N/m,
    k_c = −10 N/m). The diagonal of K_e is evaluated on each axis's own deformation
    (see docs/paper_notes.md). The force K_e(x)x is the gradient of
    U = Σ ∫ f(ξ) ξ dξ + k_c x_1 x_2, so the field is conservative; it is passive when U is
    bounded below, i.e. when [[plateau, k_c], [k_c, plateau]] is positive definite.
    """

    slope: float
    knee: float
    plateau: float
    coupling: float = 0.0

    def diagonal(self, xi: float) -> float:
        a = abs(xi)
        return self.slope * a if a <= self.knee else self.plateau

    def force(self, x: Vec2) -> Vec2:
        return (
            self.diagonal(x[0]) * x[0] + self.coupling * x[1],
            self.coupling * x[0] + self.diagonal(x[1]) * x[1],
        )

    def matrix_at(self, x: Vec2) -> Mat2:
        return (self.diagonal(x[0]), self.coupling, self.coupling, self.diagonal(x[1]))

    @property
    def constant(self) -> bool:
        return False

    def check_passive(self) -> None:
        if self.slope < 0.0 or self.knee <= 0.0 or self.plateau <= 0.0:
            raise NotPassiveError(
                "saturating stiffness needs slope >= 0, knee > 0 and plateau > 0, got "
                f"slope={self.slope}, knee={self.knee}, plateau={self.plateau}"
            )
        if self.plateau <= abs(self.coupling):
            raise NotPassiveError(
                f"saturating stiffness: plateau {self.plateau} N/m must exceed |coupling| "
                f"{abs(self.coupling)} N/m, otherwise the potential is unbounded below"
            )


Stiffness = LinearStiffness | SaturatingStiffness


CONTACTS = ("bilateral", "unilateral")


@dataclass(frozen=True)
class Environment:
    """A passive environment; built only if it passes the passivity checks.

    contact: "bilateral", a spring glued to the tool (eq. 1: it pulls as well as pushes), or
    "unilateral", a surface at ``surface`` (m per axis from the tool's start) that acts only
    while the tool touches it (x_e,i ≥ surface_i) and only pushes, K_e and C_e then acting
    on the penetration x_e − surface (kernel/plant.py)."""

    inertia: Mat2
    damping: Mat2
    stiffness: Stiffness
    contact: str = "bilateral"
    surface: Vec2 = (0.0, 0.0)

    def __post_init__(self) -> None:
        if self.contact not in CONTACTS:
            raise ValueError(f"contact must be one of {CONTACTS}, got {self.contact!r}")
        if self.contact == "unilateral":
            coupled = (self.damping[1] or self.damping[2]
                       or (self.stiffness.matrix[1] or self.stiffness.matrix[2]
                           if isinstance(self.stiffness, LinearStiffness)
                           else self.stiffness.coupling))
            if coupled:
                raise ValueError("unilateral contact is per axis: K_e and C_e must be "
                                 "diagonal (saturating: coupling 0)")
        if not is_symmetric(self.inertia) or eig_sym(self.inertia)[0] <= 0.0:
            raise NotPassiveError(
                f"environment inertia {self.inertia} must be symmetric positive definite"
            )
        if eig_sym(self.damping)[0] < 0.0:
            raise NotPassiveError(
                f"environment damping {self.damping} has a negative eigenvalue in its "
                "symmetric part: it would inject energy"
            )
        self.stiffness.check_passive()

    def internal_force(self, x_e: Vec2, dx_e: Vec2) -> Vec2:
        """C_e ẋ_e + K_e(x_e) x_e, N."""
        c = mv(self.damping, dx_e)
        k = self.stiffness.force(x_e)
        return (c[0] + k[0], c[1] + k[1])

    @property
    def estimable(self) -> bool:
        """True where section 3.2's estimator applies: constant K_e and no damping."""
        return self.stiffness.constant and all(v == 0.0 for v in self.damping)


def scale_environment(env: Environment, factor: float) -> Environment:
    """``env`` with K_e scaled by ``factor`` (> 0): the matrix of a linear stiffness; slope,
    plateau and coupling of the saturating one (the knee stays). Raises NotPassiveError
    (a ValueError) if the result is not passive."""
    if not factor > 0.0:
        raise ValueError(f"stiffness factor must be > 0, got {factor}")
    s = env.stiffness
    if isinstance(s, LinearStiffness):
        m = s.matrix
        new: LinearStiffness | SaturatingStiffness = LinearStiffness(
            (factor * m[0], factor * m[1], factor * m[2], factor * m[3]))
    else:
        new = SaturatingStiffness(factor * s.slope, s.knee, factor * s.plateau,
                                  factor * s.coupling)
    return Environment(env.inertia, env.damping, new, env.contact, env.surface)
