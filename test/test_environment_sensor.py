"""Passivity checks, section 4.2's f(x), and the sensor of Appendix I."""

import math

import pytest

from sliding_force.core import mat2 as m2
from sliding_force.core.environment import (
    Environment,
    LinearStiffness,
    NotPassiveError,
    SaturatingStiffness,
)
from sliding_force.core.sensor import Sensor, SensorParams

EYE = (1.0, 0.0, 0.0, 1.0)
ZERO = (0.0, 0.0, 0.0, 0.0)


def test_published_environments_are_passive() -> None:
    Environment(EYE, ZERO, LinearStiffness((1e3, 0.0, 0.0, 1e3)))
    Environment(EYE, (3.0, -1.0, -1.0, 3.0), SaturatingStiffness(5e5, 2e-3, 500.0, -10.0))


@pytest.mark.parametrize("kwargs, match", [
    ({"stiffness": LinearStiffness((1e3, 5.0, 0.0, 1e3))}, "not symmetric"),
    ({"stiffness": LinearStiffness((1e3, 0.0, 0.0, -1.0))}, "negative eigenvalue"),
    ({"damping": (1.0, 0.0, 0.0, -0.5)}, "inject energy"),
    ({"inertia": (1.0, 0.0, 0.0, -1.0)}, "positive definite"),
    ({"stiffness": SaturatingStiffness(5e5, 2e-3, 5.0, -10.0)}, "unbounded below"),
])
def test_non_passive_environments_are_refused(kwargs: dict, match: str) -> None:
    args = {"inertia": EYE, "damping": ZERO, "stiffness": LinearStiffness((1e3, 0, 0, 1e3))}
    args.update(kwargs)
    with pytest.raises(NotPassiveError, match=match):
        Environment(**args)


def test_saturating_stiffness_values_and_conservative_field() -> None:
    k = SaturatingStiffness(5e5, 2e-3, 500.0, -10.0)
    assert k.diagonal(1e-3) == pytest.approx(500.0)
    assert k.diagonal(-1e-3) == pytest.approx(500.0)
    assert k.diagonal(5e-3) == 500.0
    assert k.diagonal(1.9e-3) == pytest.approx(950.0)
    # The force field is a gradient: its Jacobian is symmetric (finite differences).
    h, x = 1e-7, (3e-3, 1e-3)
    J = [[(k.force((x[0] + h * (i == 0), x[1] + h * (i == 1)))[r]
           - k.force((x[0] - h * (i == 0), x[1] - h * (i == 1)))[r]) / (2 * h)
          for i in range(2)] for r in range(2)]
    assert J[0][1] == pytest.approx(J[1][0])


@pytest.mark.parametrize("angle", [0.0, 0.3, -1.2, math.pi / 2])
def test_sensor_compliance_is_symmetric_positive_definite(angle: float) -> None:
    """Appendix I: K_s⁻¹ = Rᵀ K_so⁻¹ R is symmetric positive definite for a rotation R."""
    s = Sensor(SensorParams(k_so=(1e4, 3e3), angle=angle))
    Ki = s.K_s_inv
    assert m2.is_symmetric(Ki)
    assert m2.eig_sym(Ki)[0] > 0
    assert sorted(m2.eig_sym(s.K_s)) == pytest.approx([3e3, 1e4])


def test_sensor_imperfections_are_seeded_and_off_by_default() -> None:
    ideal = Sensor(SensorParams())
    assert ideal.measure((1.25, -3.5), 0) == (1.25, -3.5)
    a = Sensor(SensorParams(noise_std=0.1, bias=(0.5, 0.0), quantum=0.01, seed=7))
    b = Sensor(SensorParams(noise_std=0.1, bias=(0.5, 0.0), quantum=0.01, seed=7))
    ra = [a.measure((1.0, 1.0), k) for k in range(100)]
    assert ra == [b.measure((1.0, 1.0), k) for k in reversed(range(100))][::-1]  # any order
    other = Sensor(SensorParams(noise_std=0.1, bias=(0.5, 0.0), quantum=0.01, seed=8))
    assert ra != [other.measure((1.0, 1.0), k) for k in range(100)]
    mean_x = sum(r[0] for r in ra) / len(ra)
    assert mean_x == pytest.approx(1.5, abs=0.05)
    assert all(abs(r[0] / 0.01 - round(r[0] / 0.01)) < 1e-9 for r in ra)
