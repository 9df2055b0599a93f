"""The plant's right-hand side with numpy 2x2 arrays against the closed-form scalar code
the core uses (sliding_force.core.plant.Plant.derivative).

    .venv/bin/python bench/numpy_vs_scalar.py
"""

from __future__ import annotations

import timeit

import numpy as np

from sliding_force.core.scenario import build_scenario, validate_values
from sliding_force.core.simulation import build_loop


def numpy_derivative(arm, K_s: np.ndarray, He_inv: np.ndarray, K_e: np.ndarray,
                     C_e: np.ndarray, x: np.ndarray, tau: np.ndarray) -> np.ndarray:
    """Same maths as Plant.derivative, written the textbook way with numpy arrays."""
    q, dq, xe, dxe = x[0:2], x[2:4], x[4:6], x[6:8]
    l1, l2 = arm.l1, arm.l2
    c1, s1, c12, s12 = np.cos(q[0]), np.sin(q[0]), np.cos(q.sum()), np.sin(q.sum())
    xr = np.array([l1 * c1 + l2 * c12, l1 * s1 + l2 * s12]) - np.asarray(arm.x0)
    F = K_s @ (xr - xe)
    J = np.array([[-l1 * s1 - l2 * s12, -l2 * s12], [l1 * c1 + l2 * c12, l2 * c12]])
    cq2, h = arm._b * np.cos(q[1]), arm._b * np.sin(q[1])
    H = np.array([[arm._a + 2 * cq2, arm._c + cq2], [arm._c + cq2, arm._c]])
    C = np.array([[-h * dq[1], -h * (dq[0] + dq[1])], [h * dq[0], 0.0]])
    ddq = np.linalg.solve(H, tau - J.T @ F - C @ dq)
    ddxe = He_inv @ (F - C_e @ dxe - K_e @ xe)
    return np.concatenate([dq, ddq, dxe, ddxe])


def main() -> None:
    plant, _ = build_loop(build_scenario(validate_values({}, "bench")))
    x = (0.01, 1.56, 0.1, 0.2, 0.001, 0.002, 0.01, 0.02)
    tau = (1.0, 2.0)
    xa, ta = np.array(x), np.array(tau)
    Ks, Hi = np.array(plant.sensor.K_s).reshape(2, 2), np.array(plant._He_inv).reshape(2, 2)
    Ke = np.array(plant.env.stiffness.matrix).reshape(2, 2)
    Ce = np.array(plant.env.damping).reshape(2, 2)
    a = np.array(plant.derivative(x, tau))
    b = numpy_derivative(plant.arm, Ks, Hi, Ke, Ce, xa, ta)
    assert np.allclose(a, b, rtol=1e-12, atol=1e-12)
    n = 20000
    t_s = min(timeit.repeat(lambda: plant.derivative(x, tau), number=n, repeat=3)) / n
    t_n = min(timeit.repeat(lambda: numpy_derivative(plant.arm, Ks, Hi, Ke, Ce, xa, ta),
                            number=n, repeat=3)) / n
    print(f"scalar_us={t_s * 1e6:.2f}")
    print(f"numpy_us={t_n * 1e6:.2f}")
    print(f"speedup={t_n / t_s:.1f}")


if __name__ == "__main__":
    main()
