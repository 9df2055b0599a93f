"""Closed-form 2-vector and 2x2-matrix algebra on plain floats.

The whole model is two-dimensional (a planar arm, forces in the plane). For these sizes
numpy's per-call overhead (~1 µs) dominates the arithmetic, so the hot path uses tuples:
a vector is ``(x, y)``, a matrix is ``(a, b, c, d)`` meaning ``[[a, b], [c, d]]`` (numpy
2x2 arrays with ``np.linalg.solve`` took 14x the time for the plant's right-hand side;
docs/benchmarks_earlier.md).
"""

from __future__ import annotations

import math

Vec2 = tuple[float, float]
Mat2 = tuple[float, float, float, float]

ZERO2: Vec2 = (0.0, 0.0)
EYE2: Mat2 = (1.0, 0.0, 0.0, 1.0)


def mv(M: Mat2, v: Vec2) -> Vec2:
    """Matrix times vector."""
    return (M[0] * v[0] + M[1] * v[1], M[2] * v[0] + M[3] * v[1])


def mtv(M: Mat2, v: Vec2) -> Vec2:
    """Transposed matrix times vector, Mᵀ v."""
    return (M[0] * v[0] + M[2] * v[1], M[1] * v[0] + M[3] * v[1])


def mm(A: Mat2, B: Mat2) -> Mat2:
    """Matrix product A B."""
    return (
        A[0] * B[0] + A[1] * B[2],
        A[0] * B[1] + A[1] * B[3],
        A[2] * B[0] + A[3] * B[2],
        A[2] * B[1] + A[3] * B[3],
    )


def transpose(M: Mat2) -> Mat2:
    return (M[0], M[2], M[1], M[3])


def det(M: Mat2) -> float:
    return M[0] * M[3] - M[1] * M[2]


def inv(M: Mat2) -> Mat2:
    """Inverse; raises ZeroDivisionError on a singular matrix."""
    d = M[0] * M[3] - M[1] * M[2]
    if d == 0.0:
        raise ZeroDivisionError("singular 2x2 matrix")
    return (M[3] / d, -M[1] / d, -M[2] / d, M[0] / d)


def solve(M: Mat2, v: Vec2) -> Vec2:
    """M⁻¹ v by Cramer's rule."""
    d = M[0] * M[3] - M[1] * M[2]
    return ((M[3] * v[0] - M[1] * v[1]) / d, (M[0] * v[1] - M[2] * v[0]) / d)


def add(a: Vec2, b: Vec2) -> Vec2:
    return (a[0] + b[0], a[1] + b[1])


def sub(a: Vec2, b: Vec2) -> Vec2:
    return (a[0] - b[0], a[1] - b[1])


def scale(k: float, a: Vec2) -> Vec2:
    return (k * a[0], k * a[1])


def dot(a: Vec2, b: Vec2) -> float:
    return a[0] * b[0] + a[1] * b[1]


def norm(a: Vec2) -> float:
    return math.hypot(a[0], a[1])


def madd(A: Mat2, B: Mat2) -> Mat2:
    return (A[0] + B[0], A[1] + B[1], A[2] + B[2], A[3] + B[3])


def mscale(k: float, A: Mat2) -> Mat2:
    return (k * A[0], k * A[1], k * A[2], k * A[3])


def mabs(A: Mat2) -> Mat2:
    """Element-wise absolute value."""
    return (abs(A[0]), abs(A[1]), abs(A[2]), abs(A[3]))


def vabs(a: Vec2) -> Vec2:
    return (abs(a[0]), abs(a[1]))


def diag(a: float, b: float) -> Mat2:
    return (a, 0.0, 0.0, b)


def rotation(angle: float) -> Mat2:
    """Planar rotation by ``angle`` (rad)."""
    c, s = math.cos(angle), math.sin(angle)
    return (c, -s, s, c)


def is_symmetric(M: Mat2, rtol: float = 1e-12) -> bool:
    return abs(M[1] - M[2]) <= rtol * max(1.0, abs(M[0]), abs(M[3]), abs(M[1]))


def eig_sym(M: Mat2) -> Vec2:
    """Eigenvalues (ascending) of the symmetric part of M."""
    a, b, d = M[0], 0.5 * (M[1] + M[2]), M[3]
    mean, half = 0.5 * (a + d), math.hypot(0.5 * (a - d), b)
    return (mean - half, mean + half)


def as_mat2(value: object) -> Mat2:
    """Accept [[a, b], [c, d]], [a, b, c, d] or a scalar (a·I) and return a Mat2."""
    if isinstance(value, int | float):
        return (float(value), 0.0, 0.0, float(value))
    rows = list(value)  # type: ignore[call-overload]
    if len(rows) == 2 and all(hasattr(r, "__len__") and len(r) == 2 for r in rows):
        return (float(rows[0][0]), float(rows[0][1]), float(rows[1][0]), float(rows[1][1]))
    if len(rows) == 4:
        return tuple(float(x) for x in rows)  # type: ignore[return-value]
    raise ValueError("expected a 2x2 matrix [[a, b], [c, d]], 4 numbers or a scalar")


def as_vec2(value: object) -> Vec2:
    """Accept [x, y] or a scalar (same on both axes) and return a Vec2."""
    if isinstance(value, int | float):
        return (float(value), float(value))
    items = list(value)  # type: ignore[call-overload]
    if len(items) != 2:
        raise ValueError("expected a 2-vector [x, y]")
    return (float(items[0]), float(items[1]))
