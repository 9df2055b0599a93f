"""The closed loop in continuous time: law and estimator inside the ODE right-hand side.

No sample-and-hold (ERRATA 11): at every instant the solver asks for, the Cartesian law of
eqs. 4–18 is evaluated on the exact signals of the state, with

    F_s = K_s (x_r − x_e),  Ḟ_s = K_s (ẋ_r − ẋ_e)                (eq. 1; no differentiator)
    x_e, ẋ_e from eq. 6                                          (equal to the plant's here)
    τ = Jᵀ u                                                     (eq. 3)
    ẍ_e from the plant's right-hand side                         (eq. 1, used in eq. 25)

and the estimator of eqs. 24–34 written as rates (K̂̇_e, Ḋ_k), so that K̂_e and D_k are part
of the ODE state. The state has 16 entries:

    y = (q1 − q01, q2 − q02, q̇1, q̇2, x_e1, x_e2, ẋ_e1, ẋ_e2, K̂_e (4, row-major), D_k (4))

in rad, rad/s, m, m/s, N/m and (–). The joint angles are stored as offsets from the
contact pose so that the relative tolerance acts on the deflection (mm) and not on
q ≈ 1.57 rad, which would cost 10⁻² N of force accuracy per 10⁻⁶ of rtol.

The stiff solver (scipy's Radau or BDF, stepped one accepted step at a time, as
``solve_ivp`` does internally) is wrapped by a guard that stops a run whose step size
collapses or whose wall time runs out, and names the term of the law most likely to be
responsible (see docs/continuous.md).
"""

from __future__ import annotations

import contextlib
import math
import time
from collections import deque
from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from scipy.integrate import BDF, Radau
from scipy.integrate._ivp import bdf as _bdf_mod
from scipy.integrate._ivp import radau as _radau_mod

from .estimator import EstimatorParams, StiffnessEstimator
from .kernel import law as klaw
from .kernel.layout import PH_FORCE
from .law import Reference, SlidingForceController, environment_state
from .mat2 import Mat2, Vec2, inv, mv, solve
from .params import DriveParams, ModelParams
from .plant import Plant, State
from .reference import ReferenceSignal
from .scenario import Scenario
from .simulation import COLUMNS, SimResult, build_loop, check_bounds

METHODS = {"Radau": Radau, "BDF": BDF}

# Typical magnitude of each state (units as in the module docstring); the absolute
# tolerance of state i is atol · STATE_SCALE[i].
STATE_SCALE: tuple[float, ...] = (
    1.0e-3, 1.0e-3, 1.0e-2, 1.0e-2,      # q − q0 (rad), q̇ (rad/s)
    1.0e-3, 1.0e-3, 1.0e-2, 1.0e-2,      # x_e (m), ẋ_e (m/s)
    1.0e3, 1.0e3, 1.0e3, 1.0e3,          # K̂_e (N/m)
    1.0, 1.0, 1.0, 1.0,                  # D_k (–)
)

DEFAULT_RTOL = 1.0e-6
DEFAULT_ATOL = 1.0e-6


class IllPosedError(RuntimeError):
    """The continuous-time closed loop cannot be integrated at a finite step size."""


# --------------------------------------------------------------------------------------
# Estimator, continuous form
# --------------------------------------------------------------------------------------
def estimator_rates(
    p: EstimatorParams, H_e: Mat2, t: float, x_e: Vec2, ddx_e: Vec2, F_s: Vec2,
    K_hat: Mat2, D_k: Mat2,
) -> tuple[Mat2, Mat2, Vec2]:
    """(K̂̇_e in N/(m·s), Ḋ_k in 1/s, e in N): the right-hand side of eqs. 24–34, the same
    compiled function (kernel/law.py) whose Euler step is the sampled estimator."""
    C = StiffnessEstimator(p, K_hat, D_k, H_e).C
    dK, dD, e, _, _ = klaw.estimator_rates(C, t, x_e, ddx_e, F_s, K_hat, D_k)
    return dK, dD, e


# --------------------------------------------------------------------------------------
# The closed loop as an ODE
# --------------------------------------------------------------------------------------
@dataclass(frozen=True)
class Signals:
    """Everything the law computes at one instant (for rows and for the guard)."""

    x: State
    F: Vec2
    ref: Reference
    s: Vec2
    tau: Vec2
    w2: float
    K_hat: Mat2
    D_k: Mat2
    e: Vec2


class ClosedLoop:
    """Right-hand side f(t, y) of the 16-state continuous-time loop (see module docstring)."""

    def __init__(self, plant: Plant, ctrl: SlidingForceController, scenario: Scenario) -> None:
        self.plant, self.ctrl, self.scenario = plant, ctrl, scenario
        self.q0 = scenario.arm.q0
        self.K_s = plant.sensor.K_s
        self.K_s_inv = inv(self.K_s)
        self.H_e = scenario.controller.H_e
        self.reference = ReferenceSignal(scenario.reference)
        self.C = ctrl.inner.C if hasattr(ctrl, "inner") else ctrl.C  # the law's packed params
        self.nfev = 0

    def initial(self) -> np.ndarray:
        """y(0): contact pose at rest, K̂_e(0) and D_k(0) from the scenario."""
        c = self.scenario.controller
        return np.array([0.0] * 8 + list(c.K_e_hat) + list(c.D_k), dtype=float)

    def state(self, y: Sequence[float]) -> State:
        """The plant's 8-tuple (absolute joint angles) from y."""
        return (y[0] + self.q0[0], y[1] + self.q0[1], y[2], y[3], y[4], y[5], y[6], y[7],
                0.0, 0.0)  # ideal drives (the continuous mode integrates eq. 1 as printed)

    def evaluate(self, t: float, y: Sequence[float]) -> tuple[Signals, State]:
        """Law (eqs. 3–18), plant (eq. 1) and estimator (eqs. 24–34) at (t, y)."""
        x = self.state(y)
        arm = self.plant.arm
        q, dq = (x[0], x[1]), (x[2], x[3])
        cart = arm.cartesian(q, dq)
        x_r = arm.displacement(q)
        dx_r = mv(cart.J, dq)
        Ks = self.K_s
        d, dd = (x_r[0] - x[4], x_r[1] - x[5]), (dx_r[0] - x[6], dx_r[1] - x[7])
        F = mv(Ks, d)                                   # eq. 1
        dF = mv(Ks, dd)                                 # exact Ḟ_s
        x_e, dx_e = environment_state(self.K_s_inv, x_r, dx_r, F, dF)   # eq. 6
        K_hat: Mat2 = (y[8], y[9], y[10], y[11])
        D_k: Mat2 = (y[12], y[13], y[14], y[15])
        ref = self.reference(t)
        u, s = self.ctrl.law(cart, dx_r, F, dF, x_e, dx_e, ref, K_hat, D_k)   # eqs. 4–18
        tau = cart.joint_torque(u)                      # eq. 3
        dx = self.plant.derivative(x, tau)              # eq. 1
        dK, dD, e, _, _ = klaw.estimator_rates(self.C, t, x_e, (dx[6], dx[7]), F, K_hat, D_k)
        Hs = solve(cart.H_r, s)
        w = (Hs[0] + dx_r[0], Hs[1] + dx_r[1])           # eq. 18's w
        sig = Signals(x, F, ref, s, tau, w[0] * w[0] + w[1] * w[1], K_hat, D_k, e)
        return sig, (*dx, *dK, *dD)  # type: ignore[return-value]

    def rhs(self, t: float, y: np.ndarray) -> np.ndarray:
        """dy/dt (units of y per s)."""
        self.nfev += 1
        return np.array(self.evaluate(t, y)[1], dtype=float)

    def row(self, t: float, y: Sequence[float]) -> tuple[tuple[float, ...], Signals]:
        """One row of ``simulation.COLUMNS`` at model time t (s)."""
        sig, _ = self.evaluate(t, y)
        x, F = sig.x, sig.F
        Kt = self.scenario.environment.stiffness.matrix_at((x[4], x[5]))
        r = (t, F[0], F[1], F[0], F[1], sig.ref.F_d[0], sig.ref.F_d[1], x[4], x[5], x[6], x[7],
             sig.s[0], sig.s[1], sig.tau[0], sig.tau[1], x[0], x[1], x[2], x[3],
             *sig.K_hat, *sig.D_k, *sig.e, *Kt,
             0.0, 0.0, float(PH_FORCE), 0.0)  # bilateral: no contact modes; the law's phase
        return r, sig


# --------------------------------------------------------------------------------------
# Rejected-step counting
# --------------------------------------------------------------------------------------
@contextlib.contextmanager
def _count_attempts(method: str, keys: set[tuple[float, ...]]) -> Iterator[None]:
    """Record one key per trial step (Newton solve) of scipy's Radau/BDF.

    scipy does not expose rejected steps; its step loop calls a module-level Newton
    solver once per trial (plus once more, same key, after a Jacobian refresh). Distinct
    keys minus accepted steps = rejected steps. Private API: if it is missing, nothing is
    counted and the statistic is reported as None.
    """
    mod: Any = _radau_mod if method == "Radau" else _bdf_mod
    name = "solve_collocation_system" if method == "Radau" else "solve_bdf_system"
    orig: Callable[..., Any] | None = getattr(mod, name, None)
    if orig is None:
        yield
        return

    def counted(*args: Any, **kw: Any) -> Any:
        # Radau: (fun, t, y, h, ...); BDF: (fun, t_new, ...)
        keys.add((float(args[1]), float(args[3])) if method == "Radau" else (float(args[1]),))
        return orig(*args, **kw)

    setattr(mod, name, counted)
    try:
        yield
    finally:
        setattr(mod, name, orig)


# --------------------------------------------------------------------------------------
# The guard's diagnosis
# --------------------------------------------------------------------------------------
def diagnose(scenario: Scenario, history: Sequence[Signals]) -> str:
    """The term of the law most likely to make the step size collapse, from the signals
    at the last accepted steps: sign(s_i) switching (eq. 15), ‖w‖ → 0 in eq. 18, or the
    high-gain robust term s/(‖s‖ + δ) of eqs. 7/14."""
    c = scenario.controller
    if not history:
        return "unknown (no accepted step)"
    found: list[str] = []
    if c.switching == "sign" or min(c.phi) < 1e-6:
        for i, ax in enumerate("xy"):
            sg = [math.copysign(1.0, h.s[i]) for h in history]
            flips = sum(1 for a, b in zip(sg, sg[1:], strict=False) if a != b)
            if flips >= 3:
                what = f"sign(s_{ax})" if c.switching == "sign" else f"sat(s_{ax}/phi)"
                found.append(f"{what} switching of eq. 15 ({flips} sign changes of s_{ax} in "
                             f"the last {len(history)} steps, |s_{ax}| = "
                             f"{abs(history[-1].s[i]):.3g} N/s)")
    if c.absorption != "off":
        w_min = math.sqrt(min(h.w2 for h in history))
        reg = c.epsilon if c.absorption == "squared" else c.epsilon ** 2
        if w_min * w_min < max(1e3 * reg, 1e-12):
            norm = "‖w‖²" if c.absorption == "squared" else "‖w‖"
            found.append(f"eq. 18's normalisation 1/({norm} + ε) with ‖w‖ → 0 (min ‖w‖ = "
                         f"{w_min:.3g}, ε = {c.epsilon:g})")
    if not found:
        s_norm = math.hypot(*history[-1].s)
        found.append(f"the robust term s/(‖s‖ + δ) of eqs. 7/14 (‖s‖ = {s_norm:.3g} N/s, "
                     f"δ = {c.delta:g} N/s: gain ≈ K_s·N/δ) or another stiff term")
    return "; ".join(found)


# --------------------------------------------------------------------------------------
# The run
# --------------------------------------------------------------------------------------
def _breakpoints(scenario: Scenario, t_end: float) -> list[float]:
    """Times where the right-hand side jumps (reference start/end, adaptation start)."""
    ref = scenario.reference
    pts = {ref.start}
    if ref.kind == "ramp":
        pts.add(ref.start + ref.ramp_time)
    est = scenario.controller.estimator
    if est.enabled:
        pts.add(est.start_time)
    return sorted(p for p in pts if 0.0 < p < t_end) + [t_end]


def simulate_continuous(
    scenario: Scenario,
    duration: float | None = None,
    method: str = "Radau",
    rtol: float = DEFAULT_RTOL,
    atol: float | Sequence[float] = DEFAULT_ATOL,
    max_wall_s: float = 120.0,
    min_step: float = 1.0e-7,
    max_small_steps: int = 200,
    history: int = 50,
) -> SimResult:
    """Integrate the continuous-time closed loop for ``duration`` s (default: the scenario's).

    method: "Radau" (default, see docs/continuous.md) or "BDF". rtol: relative tolerance.
    atol: absolute tolerance in units of STATE_SCALE (a float), or 16 absolute values.
    Guard: the run stops with ``diverged=True`` when ``max_small_steps`` consecutive
    accepted steps are shorter than ``min_step`` s, when the wall time exceeds
    ``max_wall_s`` s, when the solver fails, or when the state leaves ``scenario.limits``.
    ``history``: accepted steps kept for the diagnosis. Rows are sampled from the dense
    output on the sampled run's grid t_k = k / control_rate, so ``summary()`` applies.
    """
    if method not in METHODS:
        raise ValueError(f"method must be one of {tuple(METHODS)}, got {method!r}")
    if scenario.controller_type != "sliding":
        raise ValueError("the continuous-time loop implements the sliding law only, got "
                         f"controller.type {scenario.controller_type!r}")
    if scenario.drive != DriveParams() or scenario.model != ModelParams():
        raise ValueError("the continuous-time loop integrates eq. 1 as printed: ideal drives "
                         "and an exact model (no drive or model section)")
    if scenario.environment.contact != "bilateral" or scenario.approach.enabled:
        raise ValueError("the continuous-time loop integrates eq. 1 as printed: a bilateral "
                         "environment attached to the tool (no unilateral contact, no approach)")
    duration = scenario.duration if duration is None else float(duration)
    plant, ctrl = build_loop(scenario)
    loop = ClosedLoop(plant, ctrl, scenario)
    T = scenario.period
    n = int(round(duration / T))
    t_end = n * T
    atol_v = (np.asarray(atol, dtype=float) if not isinstance(atol, int | float)
              else float(atol) * np.asarray(STATE_SCALE))
    if atol_v.shape != (16,):
        raise ValueError(f"atol must be a float or 16 values, got shape {atol_v.shape}")
    y = loop.initial()
    rows: list[tuple[float, ...]] = []
    recent: deque[Signals] = deque(maxlen=history)
    stats: dict[str, Any] = {"nfev": 0, "njev": 0, "nlu": 0}
    steps, small, h_min = 0, 0, math.inf
    keys: set[tuple[float, ...]] = set()
    reason, diverged_at, status, message = "", None, "finished", "reached the end time"
    k = 0
    t0_wall = time.perf_counter()

    def emit(t: float, yk: Sequence[float]) -> str:
        r, sig = loop.row(t, yk)
        rows.append(r)
        return check_bounds(sig.x, sig.F, scenario, plant)

    try:
        reason = emit(0.0, y)
        if reason:
            diverged_at = 0.0
        k = 1
        t_start = 0.0
        with _count_attempts(method, keys):
            for t_seg in ([] if reason else _breakpoints(scenario, t_end)):
                solver = METHODS[method](loop.rhs, t_start, y, t_seg, rtol=rtol, atol=atol_v)
                while solver.status == "running":
                    t_prev = solver.t
                    step_msg = solver.step()
                    if solver.status == "failed":
                        status, message = "failed", str(step_msg)
                        diverged_at = float(solver.t)
                        reason = (f"solver failed at t = {solver.t:.6g} s ({message}); "
                                  f"likely cause: {diagnose(scenario, recent)}")
                        break
                    steps += 1
                    h = solver.t - t_prev
                    h_min = min(h_min, h)
                    if not np.all(np.isfinite(solver.y)):
                        diverged_at, reason = float(solver.t), "non-finite state"
                        break
                    recent.append(loop.evaluate(solver.t, solver.y)[0])
                    # rows on the grid inside (t_prev, t]
                    if k <= n and k * T <= solver.t + 1e-12 * max(1.0, solver.t):
                        sol = solver.dense_output()
                        while k <= n and k * T <= solver.t + 1e-12 * max(1.0, solver.t):
                            tk = k * T
                            reason = emit(tk, sol(min(tk, solver.t)))
                            k += 1
                            if reason:
                                diverged_at = tk
                                break
                        if reason:
                            break
                    # guard
                    small = small + 1 if (h < min_step and solver.t < t_seg) else 0
                    wall = time.perf_counter() - t0_wall
                    if small >= max_small_steps:
                        status = "step collapse"
                        diverged_at = float(solver.t)
                        reason = (f"step size collapsed at t = {solver.t:.6g} s: {small} "
                                  f"consecutive steps < {min_step:g} s (last {h:.3g} s); "
                                  f"likely cause: {diagnose(scenario, recent)}")
                        break
                    if wall > max_wall_s:
                        status = "wall time"
                        diverged_at = float(solver.t)
                        reason = (f"wall time {wall:.1f} s > {max_wall_s:g} s at model time "
                                  f"t = {solver.t:.6g} s (mean step "
                                  f"{solver.t / max(steps, 1):.3g} s); likely cause: "
                                  f"{diagnose(scenario, recent)}")
                        break
                for key in ("nfev", "njev", "nlu"):
                    stats[key] += int(getattr(solver, key))
                if reason:
                    break
                y = solver.y
                t_start = t_seg
    except (ArithmeticError, ValueError, np.linalg.LinAlgError) as exc:
        status = "error"
        diverged_at = rows[-1][0] if rows else 0.0
        reason = f"right-hand side failed near t = {diverged_at:.6g} s: {exc!r}"
    wall = time.perf_counter() - t0_wall
    if reason and status == "finished":
        status = "diverged"
        message = reason
    elif reason:
        message = reason
    rejected = max(0, len(keys) - steps) if keys else None
    extra = {
        "control": "continuous",
        "solver": {
            "method": method, "rtol": rtol, "atol_scale": list(STATE_SCALE)
            if isinstance(atol, int | float) else None,
            "atol": atol_v.tolist(), "status": status, "message": message,
            "steps": steps, "rejected_steps": rejected, "nfev": stats["nfev"],
            "rhs_calls": loop.nfev, "njev": stats["njev"], "nlu": stats["nlu"],
            "min_step_s": None if math.isinf(h_min) else float(h_min),
            "mean_step_s": (rows[-1][0] / steps) if steps and rows else None,
            "min_step_guard_s": min_step, "max_small_steps": max_small_steps,
            "max_wall_s": max_wall_s,
        },
    }
    data = np.array(rows, dtype=float).reshape(-1, len(COLUMNS))
    return SimResult(scenario, data, bool(reason), diverged_at if reason else None, reason,
                     wall, extra)
