"""Physical bounds of an impact (docs/contact.md, "What no controller can do"): what the tool,
the sensor and the surface do in the first milliseconds of a contact, before a sampled
controller can sense it, and the force the arm's momentum puts into the series stiffness.

The model per axis: an arm moving at a constant speed v (heavy against the tool: 10–20 kg
against 1 kg, and unchanged over the few ms that matter), the tool's mass m_e on the sensor
spring k_s, a surface k_e, c_e that only pushes (core/kernel/plant.py's unilateral contact):

    m_e ẍ = k_s (x_r − x) − [x > 0] max(0, k_e x + c_e ẋ),   x_r = x_r(0) + v t

With c_e = 0 and no preload (x_r(0) = x(0) = 0, the tool riding along at v) the solution in
contact is x = α v t + A sin ωt, α = k_s/(k_s + k_e), A = (1 − α) v/ω, ω² = (k_s + k_e)/m_e,
so x/(αv/ω) = θ + (k_e/k_s) sin θ (θ = ωt): it returns to 0, the tool leaving the surface,
exactly when k_e/k_s exceeds min over θ ∈ (π, 2π) of −θ/sin θ (:func:`bounce_ratio`,
4.603), whatever v: the bounce's size scales with v, its occurrence does not.
"""

from __future__ import annotations

import math

from scipy.optimize import brentq


def bounce_ratio() -> float:
    """The least k_e/k_s (–) at which an undamped tool that touches without preload leaves
    the surface: −θ/sin θ at its minimum over (π, 2π), where tan θ = θ."""
    theta = brentq(lambda th: math.tan(th) - th, math.pi + 1e-9, 1.5 * math.pi - 1e-9)
    return -theta / math.sin(theta)


def series_stiffness(k_s: float, k_e: float) -> float:
    """k_c = k_s k_e/(k_s + k_e), N/m: sensor and surface in series."""
    return k_s * k_e / (k_s + k_e)


def tool_contact(k_s: float, k_e: float, m_e: float, v: float, c_e: float = 0.0,
                 preload: float = 0.0, duration: float = 0.05, h: float = 1e-6
                 ) -> dict[str, float | bool | None]:
    """The tool's first contact per the module's model, integrated by RK4 at step h (s):
    ``left`` (whether it leaves the surface within ``duration`` s), ``t_leave`` (s after the
    touch), ``gap_max`` (m: how far it flies off before ``duration``), ``force_max`` (N, the
    sensor's). ``preload`` (N) compresses the sensor at the touch (the arm pressing ahead)."""
    x, dx = 0.0, v
    x_r0 = preload / k_s

    def acc(t: float, x: float, dx: float) -> float:
        push = max(0.0, k_e * x + c_e * dx) if x > 0.0 or (x == 0.0 and dx > 0.0) else 0.0
        return (k_s * (x_r0 + v * t - x) - push) / m_e

    t, left, t_leave, gap, fmax = 0.0, False, None, 0.0, 0.0
    while t < duration:
        k1v, k1a = dx, acc(t, x, dx)
        k2v, k2a = dx + 0.5 * h * k1a, acc(t + 0.5 * h, x + 0.5 * h * k1v, dx + 0.5 * h * k1a)
        k3v, k3a = dx + 0.5 * h * k2a, acc(t + 0.5 * h, x + 0.5 * h * k2v, dx + 0.5 * h * k2a)
        k4v, k4a = dx + h * k3a, acc(t + h, x + h * k3v, dx + h * k3a)
        x += h / 6.0 * (k1v + 2.0 * (k2v + k3v) + k4v)
        dx += h / 6.0 * (k1a + 2.0 * (k2a + k3a) + k4a)
        t += h
        fmax = max(fmax, k_s * (x_r0 + v * t - x))
        if x < 0.0:
            if not left:
                left, t_leave = True, t
            gap = max(gap, -x)
    return {"left": left, "t_leave": t_leave, "gap_max": gap, "force_max": fmax}


def critical_damping(k_s: float, k_e: float, m_e: float, v: float, hi: float = 1e4
                     ) -> float:
    """The least surface damping c_e (N·s/m) with which the tool does not leave the surface
    (bisection on :func:`tool_contact`; ``hi`` if even that does not hold it)."""
    if not tool_contact(k_s, k_e, m_e, v, hi)["left"]:
        lo = 0.0
        for _ in range(30):
            mid = 0.5 * (lo + hi)
            if tool_contact(k_s, k_e, m_e, v, mid)["left"]:
                lo = mid
            else:
                hi = mid
    return hi


def momentum_peak(v: float, m_r: float, k_s: float, k_e: float, f_react: float = 0.0
                  ) -> float:
    """The peak force (N) if the arm (Cartesian mass m_r, kg, at v m/s) is stopped by the
    series stiffness alone from the moment the controller reacts, the force then being
    f_react: ½ m_r v² + ½ f_react²/k_c = ½ F²/k_c. A controller that brakes harder lowers
    it by what its effort, within the drive's limit, takes out of the momentum."""
    return math.sqrt(f_react * f_react + m_r * v * v * series_stiffness(k_s, k_e))


def reaction_force(v: float, k_s: float, k_e: float, threshold: float, periods: int,
                   period: float) -> float:
    """The force (N) on one axis when the controller's first answer to the contact acts:
    the threshold, then ``periods`` more periods (debounce, sensor delay, actuation delay) of
    the series spring compressed at v m/s."""
    return threshold + series_stiffness(k_s, k_e) * v * periods * period
