"""Every scenario value, declared once: type, unit, default, range, description, read-only
(refused live by ROS) or restart-only (an initial state: refused live by the node).

The scenario loader validates YAML against these specs, the ROS nodes declare their
parameters from them, and ``docs/parameters.md`` is generated from them, so the three can
not drift apart. Names are dotted ``section.key``; matrices are row-major 2x2.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property
from typing import Any

from .kernel.layout import (
    ABSORPTIONS,
    BOUNDS,
    CONTACTS,
    CONTROLLER_TYPES,
    REFERENCE_KINDS,
    STIFFNESS_MODELS,
    STRUCTURES,
    SWITCHINGS,
)
from .mat2 import as_mat2, as_vec2
from .params import MASS_MODELS, SAFE_MODES

PLANT, CONTROLLER = "plant_sim", "sliding_force_controller"
BOTH = (PLANT, CONTROLLER)
KINDS = ("float", "int", "bool", "str", "vec2", "mat2", "strlist", "intlist", "waypoints")


@dataclass(frozen=True)
class ParamSpec:
    name: str
    kind: str
    default: Any
    unit: str
    description: str
    min: float | None = None
    max: float | None = None
    choices: tuple[str, ...] | None = None
    read_only: bool = False
    nodes: tuple[str, ...] = BOTH
    # initial value of a running state (estimator, filter): set at start, a live set is
    # refused with the reason (restart the node)
    restart_only: bool = False
    exclusive_min: bool = False

    @cached_property
    def section(self) -> str:
        return self.name.split(".", 1)[0]

    @cached_property
    def key(self) -> str:
        return self.name.split(".", 1)[1]

    def range_text(self) -> str:
        if self.choices:
            return " | ".join(self.choices)
        lo = "" if self.min is None else f"{'>' if self.exclusive_min else '>='} {self.min:g}"
        hi = "" if self.max is None else f"<= {self.max:g}"
        return ", ".join(x for x in (lo, hi) if x)

    def validate(self, value: Any) -> Any:
        """Return the value normalised to its kind, or raise ValueError with the reason."""
        k = self.kind
        if k == "bool":
            if not isinstance(value, bool):
                raise ValueError(f"expected true or false, got {value!r}")
            return value
        if k == "str":
            if not isinstance(value, str):
                raise ValueError(f"expected a string, got {value!r}")
            if self.choices and value not in self.choices:
                raise ValueError(f"must be one of {', '.join(self.choices)}; got {value!r}")
            return value
        if k == "strlist":
            if not (isinstance(value, list | tuple) and all(isinstance(v, str) for v in value)):
                raise ValueError(f"expected a list of strings, got {value!r}")
            if len(value) != 2:
                raise ValueError(f"expected 2 names, got {len(value)}")
            return tuple(value)
        if k == "intlist":
            if not (isinstance(value, list | tuple)
                    and all(isinstance(v, int) and not isinstance(v, bool) for v in value)):
                raise ValueError(f"expected a list of integers, got {value!r}")
            if len(set(value)) != len(value):
                raise ValueError(f"repeated values in {list(value)!r}")
            for v in value:
                self._check_range(float(v))
            return tuple(value)
        if k == "waypoints":
            return self._waypoints(value)
        if k == "int":
            if isinstance(value, bool) or not isinstance(value, int):
                raise ValueError(f"expected an integer, got {value!r}")
            self._check_range(float(value))
            return value
        if isinstance(value, bool):
            raise ValueError(f"expected a number, got {value!r}")
        try:
            if k == "float":
                if not isinstance(value, int | float):
                    raise ValueError
                out: Any = float(value)
                nums = [out]
            elif k == "vec2":
                out = as_vec2(value)
                nums = list(out)
            else:
                out = as_mat2(value)
                nums = list(out)
        except (TypeError, ValueError):
            shape = {"float": "a number", "vec2": "[x, y]", "mat2": "[[a, b], [c, d]]"}[k]
            raise ValueError(f"expected {shape}, got {value!r}") from None
        for v in nums:
            if not math.isfinite(v):
                raise ValueError(f"must be finite, got {value!r}")
            self._check_range(v)
        return out

    def _waypoints(self, value: Any) -> tuple[tuple[float, float, float], ...]:
        """A list of [t, F_x, F_y] (s, N, N), times increasing."""
        shape = "a list of [t, F_x, F_y]"
        if not isinstance(value, list | tuple):
            raise ValueError(f"expected {shape}, got {value!r}")
        rows = []
        for w in value:
            if (not isinstance(w, list | tuple) or len(w) != 3
                    or any(isinstance(x, bool) or not isinstance(x, int | float) for x in w)):
                raise ValueError(f"expected {shape}, got {w!r} in it")
            if not all(math.isfinite(x) for x in w):
                raise ValueError(f"must be finite, got {w!r}")
            rows.append((float(w[0]), float(w[1]), float(w[2])))
        return tuple(rows)

    def _check_range(self, v: float) -> None:
        if self.min is not None and (v <= self.min if self.exclusive_min else v < self.min):
            raise ValueError(f"{v:g} is out of range ({self.range_text()})")
        if self.max is not None and v > self.max:
            raise ValueError(f"{v:g} is out of range ({self.range_text()})")


def _p(name: str, kind: str, default: Any, unit: str, description: str, **kw: Any) -> ParamSpec:
    return ParamSpec(name, kind, default, unit, description, **kw)


POS = {"min": 0.0, "exclusive_min": True}
NONNEG = {"min": 0.0}

SPECS: tuple[ParamSpec, ...] = (
    # arm (known to the controller too: the paper assumes known robot dynamics)
    _p("arm.lengths", "vec2", (1.0, 1.0), "m", "link lengths l1, l2", read_only=True, **POS),
    _p("arm.masses", "vec2", (10.0, 10.0), "kg", "link masses m1, m2", read_only=True, **POS),
    _p("arm.mass_model", "str", "point", "", "point: mass at each link's tip; rod: uniform rods",
       choices=MASS_MODELS, read_only=True),
    _p("arm.gravity", "vec2", (0.0, 0.0), "m/s²", "gravity in the arm's plane ((0, 0): "
       "horizontal plane)", read_only=True),
    _p("arm.initial_joint_positions", "vec2", (0.0, math.pi / 2), "rad",
       "pose at first contact (x_r = 0 there)", read_only=True),
    _p("arm.payload", "float", 0.0, "kg", "a point mass at the tool (link 2's tip)",
       read_only=True, **NONNEG),
    _p("arm.joint_names", "strlist", ("joint1", "joint2"), "", "joint names in JointState",
       read_only=True),
    # the joints' drives (plant side, kernel/plant.py): friction, saturation, lag; default ideal
    _p("drive.viscous", "vec2", (0.0, 0.0), "N·m·s/rad", "viscous joint friction",
       nodes=(PLANT,), read_only=True, **NONNEG),
    _p("drive.coulomb", "vec2", (0.0, 0.0), "N·m", "Coulomb joint friction (a sign "
       "regularised over smoothing_velocity)", nodes=(PLANT,), read_only=True, **NONNEG),
    _p("drive.stiction", "vec2", (0.0, 0.0), "N·m", "static friction above Coulomb, decaying "
       "over stribeck_velocity (Stribeck)", nodes=(PLANT,), read_only=True, **NONNEG),
    _p("drive.stribeck_velocity", "vec2", (0.01, 0.01), "rad/s", "speed over which "
       "stiction decays to Coulomb friction", nodes=(PLANT,), read_only=True, **POS),
    _p("drive.smoothing_velocity", "vec2", (1.0e-3, 1.0e-3), "rad/s", "the friction's sign "
       "is tanh(q̇/v): a steep but continuous stick region, so RK4 stays well posed",
       nodes=(PLANT,), read_only=True, **POS),
    _p("drive.max_torque", "vec2", (1.0e6, 1.0e6), "N·m", "the drive's torque saturation "
       "(1e6: none)", nodes=(PLANT,), read_only=True, **POS),
    _p("drive.lag_ms", "vec2", (0.0, 0.0), "ms", "first-order torque lag time constant of "
       "each drive (0: none)", nodes=(PLANT,), read_only=True, **NONNEG),
    # what the controller believes of the robot (core/params.py ModelParams): factors on it
    _p("model.link_masses_scale", "vec2", (1.0, 1.0), "", "the controller's link masses as "
       "factors on arm.masses", nodes=(CONTROLLER,), read_only=True, **POS),
    _p("model.link_lengths_scale", "vec2", (1.0, 1.0), "", "the controller's link lengths "
       "as factors on arm.lengths", nodes=(CONTROLLER,), read_only=True, **POS),
    _p("model.payload_scale", "float", 1.0, "", "the payload the controller assumes, as a "
       "factor on arm.payload (0: unmodelled)", nodes=(CONTROLLER,), read_only=True,
       **NONNEG),
    _p("model.sensor_stiffness_scale", "vec2", (1.0, 1.0), "", "the controller's sensor "
       "stiffness as factors on sensor.stiffness", nodes=(CONTROLLER,), read_only=True,
       **POS),
    # sensor
    _p("sensor.stiffness", "vec2", (1.0e4, 1.0e4), "N/m", "K_so diagonal (sensor frame)",
       read_only=True, **POS),
    _p("sensor.angle", "float", 0.0, "rad", "rotation R of the sensor frame", read_only=True),
    _p("sensor.noise_std", "float", 0.0, "N", "white measurement noise, standard deviation",
       nodes=(PLANT,), **NONNEG),
    _p("sensor.bias", "vec2", (0.0, 0.0), "N", "constant measurement bias", nodes=(PLANT,)),
    _p("sensor.quantum", "float", 0.0, "N", "quantisation step (0: none)", nodes=(PLANT,),
       **NONNEG),
    _p("sensor.seed", "int", 0, "", "seed of the noise generator", nodes=(PLANT,),
       read_only=True),
    _p("sensor.delay_periods", "int", 0, "periods", "transport delay of the sensor stream: "
       "sample k is published at sample k + d (electronics and bus)", nodes=(PLANT,),
       read_only=True, min=0, max=1000),
    # environment (unknown to the controller)
    _p("environment.inertia", "mat2", (1.0, 0.0, 0.0, 1.0), "kg", "H_e", nodes=(PLANT,),
       read_only=True),
    _p("environment.damping", "mat2", (0.0, 0.0, 0.0, 0.0), "N·s/m", "C_e", nodes=(PLANT,)),
    _p("environment.stiffness_model", "str", "linear", "", "linear: constant K_e; saturating: "
       "section 4.2's f(x) on the diagonal", choices=STIFFNESS_MODELS, nodes=(PLANT,)),
    _p("environment.stiffness", "mat2", (1.0e3, 0.0, 0.0, 1.0e3), "N/m", "K_e (linear model)",
       nodes=(PLANT,)),
    _p("environment.slope", "float", 5.0e5, "N/m²", "f(x) = slope·|x| below the knee",
       nodes=(PLANT,), **NONNEG),
    _p("environment.knee", "float", 2.0e-3, "m", "deflection where f(x) saturates",
       nodes=(PLANT,), **POS),
    _p("environment.plateau", "float", 500.0, "N/m", "f(x) above the knee", nodes=(PLANT,), **POS),
    _p("environment.coupling", "float", -10.0, "N/m", "off-diagonal stiffness (saturating model)",
       nodes=(PLANT,)),
    _p("environment.contact", "str", "bilateral", "", "bilateral: a spring glued to the tool "
       "(eq. 1); unilateral: a surface the tool can leave, acting only while touched and "
       "only pushing", choices=CONTACTS, nodes=(PLANT,), read_only=True),
    _p("environment.surface", "vec2", (0.0, 0.0), "m", "unilateral: where the surface is "
       "per axis from the tool's start (the environment fills x_e ≥ surface)",
       nodes=(PLANT,), read_only=True),
    # controller (section 3.1)
    _p("controller.type", "str", "sliding", "", "force law: sliding (the paper's, eqs. 4-18), "
       "pi (explicit PI force control) or admittance (core/baselines.py)",
       choices=CONTROLLER_TYPES, nodes=(CONTROLLER,), read_only=True),
    _p("controller.Lambda", "vec2", (1.5, 1.5), "1/s", "Λ, sliding-surface gains (eq. 4)",
       nodes=(CONTROLLER,), **POS),
    _p("controller.N", "vec2", (50.0, 50.0), "m/s²", "N, robust gain (eq. 14)",
       nodes=(CONTROLLER,), **NONNEG),
    _p("controller.G", "mat2", (35.0, 0.0, 0.0, 35.0), "N·s/m", "G, absorption gain (eq. 18)",
       nodes=(CONTROLLER,)),
    _p("controller.delta", "float", 1.0e-3, "N/s", "δ in s/(‖s‖ + δ) (eq. 7)",
       nodes=(CONTROLLER,), **POS),
    _p("controller.K_e_hat", "mat2", (1.0e4, 0.0, 0.0, 1.0e4), "N/m",
       "K̂_e, initial stiffness estimate (eq. 5)", nodes=(CONTROLLER,), restart_only=True),
    _p("controller.C_e_hat", "mat2", (0.0, 0.0, 0.0, 0.0), "N·s/m", "Ĉ_e, damping estimate",
       nodes=(CONTROLLER,)),
    _p("controller.D_k", "mat2", (3.0, 0.0, 0.0, 3.0), "", "D_k, initial stiffness uncertainty "
       "bound (eq. 2)", nodes=(CONTROLLER,), restart_only=True, **NONNEG),
    _p("controller.D_c", "mat2", (0.0, 0.0, 0.0, 0.0), "", "D_c, damping uncertainty bound",
       nodes=(CONTROLLER,), **NONNEG),
    _p("controller.H_e", "mat2", (1.0, 0.0, 0.0, 1.0), "kg", "known tool/environment inertia",
       nodes=(CONTROLLER,), read_only=True),
    _p("controller.switching", "str", "sign", "", "sign: eq. 15; saturation: sat(s_i/phi_i)",
       choices=SWITCHINGS, nodes=(CONTROLLER,)),
    _p("controller.phi", "vec2", (1.0, 1.0), "N/s", "boundary-layer width of the saturation",
       nodes=(CONTROLLER,), **POS),
    _p("controller.bound", "str", "elementwise", "", "elementwise: |H_e⁻¹|(D|Ĉẋ|+D|K̂x|); "
       "paper: |a1|+|a2| (eq. 16)", choices=BOUNDS, nodes=(CONTROLLER,)),
    _p("controller.absorption", "str", "squared", "", "eq. 18 normalisation: squared (‖w‖²), "
       "paper (‖w‖) or off", choices=ABSORPTIONS, nodes=(CONTROLLER,)),
    _p("controller.epsilon", "float", 1.0e-9, "(m/s)²", "ε added to eq. 18's denominator",
       nodes=(CONTROLLER,), **NONNEG),
    _p("controller.force_rate_cutoff_hz", "float", 0.0, "Hz", "low-pass on the Ḟ_s backward "
       "difference (0: none)", nodes=(CONTROLLER,), restart_only=True, **NONNEG),
    _p("controller.phi_rate", "float", 0.0, "1/s", "> 0: boundary layer φ_i = max(phi_i, "
       "K_s,ii p_i / phi_rate), so the robust term's slope stays below phi_rate (0: off)",
       nodes=(CONTROLLER,), **NONNEG),
    # real-sensor front end (core/kernel/observer.py, docs/real_sensor.md)
    _p("observer.enabled", "bool", False, "", "contact Kalman filter on the eq.-6 deflection: "
       "F_s, Ḟ_s, x_e, ẋ_e and eq. 5's environment term from the arm and contact model "
       "instead of backward differences", nodes=(CONTROLLER,)),
    _p("observer.force_noise", "float", 0.05, "N", "standard deviation of the measured force "
       "the filter assumes (noise and quantisation together)", nodes=(CONTROLLER,), **POS),
    _p("observer.force_drift", "float", 1.0e-4, "N²/s", "spectral density of the random walk "
       "of the environment's internal force beyond k̂ ẋ_e", nodes=(CONTROLLER,), **NONNEG),
    _p("observer.accel_noise", "float", 0.0, "m²/s³", "spectral density of unmodelled tool "
       "acceleration", nodes=(CONTROLLER,), **NONNEG),
    _p("observer.delay_periods", "int", 0, "periods", "loop delay the law predicts across "
       "with the arm and contact model: sensor transport + declared actuation delay",
       nodes=(CONTROLLER,), min=0, max=9),
    _p("observer.damping", "float", 0.0, "N·s/m", "environment damping injected through the "
       "reference: F_d − B ẋ_e (0: a pure force regulator)", nodes=(CONTROLLER,), **NONNEG),
    _p("observer.input_ramp", "bool", False, "", "the contact filter's discretisation takes x_r "
       "over the period as a ramp through its mean (exact for a linear x_r), not as its mean "
       "held: no velocity bias of T²k_s/(12 H_e) ẋ_r", nodes=(CONTROLLER,)),
    _p("observer.model_change_variance", "bool", False, "", "when the contact filter's k̂ or ĉ "
       "moves (re-discretisation), add (Δk̂ x̂_e + Δĉ v̂_e)² to f_e's variance: what the old model "
       "may have integrated wrongly", nodes=(CONTROLLER,)),
    _p("observer.reference_model", "bool", False, "", "inject the damping on the environment's "
       "motion relative to the reference's own: F_d − B (ẋ_e − ẋ_d), x_d from H_e ẍ_d + "
       "(Ĉ + reference_damping) ẋ_d + K̂ x_d = F_d + reference_damping K̂⁻¹ Ḟ_d at t + nT "
       "(beyond the paper)", nodes=(CONTROLLER,)),
    _p("observer.reference_damping", "float", 0.0, "N·s/m", "damping of the reference model's "
       "free motion (towards the quasi-static rate K̂⁻¹ Ḟ_d), the estimated Ĉ_e counted "
       "towards it: b − ĉ per axis", nodes=(CONTROLLER,), **NONNEG),
    _p("observer.reference_stiffness_time", "float", 0.0, "s", "the reference model's K̂_e "
       "follows the estimator's through a first-order lag of this time constant, so a brief "
       "excursion of K̂_e does not drive it (0: K̂_e itself)", nodes=(CONTROLLER,), **NONNEG),
    _p("observer.reference_absorption", "bool", False, "", "eq. 18 absorbs the robot's motion "
       "relative to the reference's, ẋ_r − ẋ_d − K_s⁻¹ Ḟ_d (with reference_model; beyond the "
       "paper)", nodes=(CONTROLLER,)),
    _p("observer.disturbance_bandwidth", "float", 0.0, "rad/s", "> 0: a momentum observer "
       "of the joints' disturbance (friction, arm-model error, drive lag) from the encoders, "
       "the commanded effort, the arm model and the observed contact force, low-passed at "
       "this bandwidth and taken out of the effort: τ = Jᵀu − δ̂ (0: off; beyond the paper, "
       "docs/real_sensor.md)", nodes=(CONTROLLER,), restart_only=True, **NONNEG),
    _p("observer.disturbance_deadband", "float", 0.0, "N·m", "the disturbance estimate is "
       "compensated only beyond ±this per joint (the rest taken as the force sensor's noise, "
       "which it carries at rest)", nodes=(CONTROLLER,), **NONNEG),
    # estimator (section 3.2)
    _p("estimator.enabled", "bool", False, "", "run the stiffness estimator (eqs. 24–34)",
       nodes=(CONTROLLER,)),
    _p("estimator.gamma", "float", 100.0, "1/(m²·s) or 1/s", "γ (eq. 26); 1/s when normalised",
       nodes=(CONTROLLER,), **NONNEG),
    _p("estimator.normalised", "bool", False, "", "divide the gradient by mu + ‖x_e‖²",
       nodes=(CONTROLLER,)),
    _p("estimator.mu", "float", 1.0e-6, "m²", "floor of the normalisation",
       nodes=(CONTROLLER,), **POS),
    _p("estimator.structure", "str", "diagonal", "", "parameters of K̂_e: diagonal or symmetric",
       choices=STRUCTURES, nodes=(CONTROLLER,), read_only=True),
    _p("estimator.start_time", "float", 0.0, "s", "adaptation starts at this model time",
       nodes=(CONTROLLER,), **NONNEG),
    _p("estimator.bound_update", "bool", True, "", "update D_k with eqs. 30–34",
       nodes=(CONTROLLER,)),
    _p("estimator.min_deflection", "float", 1.0e-5, "m", "hold D_k below this ‖x_e‖ (eq. 34 "
       "is singular at 0)", nodes=(CONTROLLER,), **POS),
    _p("estimator.filter_bandwidth", "float", 0.0, "rad/s", "> 0: regressors x_e, ẍ_e and F_s "
       "from a state-variable filter ω²/(s+ω)² of the measured deflection and force (no "
       "double differencing; 0: the law's own signals)", nodes=(CONTROLLER,), **NONNEG),
    _p("estimator.projection", "bool", False, "", "keep the eigenvalues of K̂_e's symmetric "
       "part within [k_min, k_max]", nodes=(CONTROLLER,)),
    _p("estimator.k_min", "float", 10.0, "N/m", "lower bound of the projection",
       nodes=(CONTROLLER,), **NONNEG),
    _p("estimator.k_max", "float", 1.0e6, "N/m", "upper bound of the projection",
       nodes=(CONTROLLER,), **POS),
    _p("estimator.damping", "bool", False, "", "also identify a diagonal Ĉ_e ≥ 0 (least "
       "squares of F − H_e ẍ = k x + c ẋ on the filtered signals, from K_e_hat's and "
       "C_e_hat's diagonals), take Ĉ_e ẋ_e out of eq. 24's error and use Ĉ_e in the "
       "observer's contact model (ḟ_e = K̂ ẋ_e + Ĉ ẍ_e), the predictor and the injected "
       "damping (B − Ĉ); needs filter_bandwidth > 0 (beyond the paper, docs/paper_notes.md)",
       nodes=(CONTROLLER,)),
    _p("estimator.inertia", "bool", False, "", "also identify a diagonal Ĥ_e (the same least "
       "squares with (k, c, m): F = m ẍ + k x + c ẋ, from controller.H_e) and use it for "
       "H_e in eqs. 5, 16 and 24, the observer's contact model and the predictor; needs "
       "damping (beyond the paper, docs/paper_notes.md)", nodes=(CONTROLLER,)),
    _p("estimator.inertia_range", "vec2", (0.25, 4.0), "", "Ĥ_e is kept within these factors "
       "of controller.H_e (lo <= 1 <= hi)", nodes=(CONTROLLER,), **POS),
    # baselines (core/baselines.py): explicit PI force control (Volpe & Khosla 1993)
    _p("pi.K_p", "vec2", (3.0, 3.0), "", "K_p, proportional force gain (N per N)",
       nodes=(CONTROLLER,), **NONNEG),
    _p("pi.K_i", "vec2", (10.0, 10.0), "1/s", "K_i, integral force gain",
       nodes=(CONTROLLER,), **NONNEG),
    _p("pi.K_v", "vec2", (100.0, 200.0), "N·s/m", "K_v, active damping on the end-point "
       "velocity", nodes=(CONTROLLER,), **NONNEG),
    _p("pi.integral_limit", "float", 100.0, "N", "anti-windup bound on K_i·∫(F_d − F_s)",
       nodes=(CONTROLLER,), **NONNEG),
    # baselines: admittance control (ros2_controllers' admittance_controller, Hogan 1985)
    _p("admittance.mass", "vec2", (1.0, 1.0), "kg", "M, virtual mass of M ẍ_c + D ẋ_c + "
       "K x_c = F_d − F_s", nodes=(CONTROLLER,), **POS),
    _p("admittance.damping", "vec2", (200.0, 200.0), "N·s/m", "D, virtual damping",
       nodes=(CONTROLLER,), **NONNEG),
    _p("admittance.stiffness", "vec2", (0.0, 0.0), "N/m", "K, virtual stiffness (0: force "
       "regulation; > 0 leaves F_s = F_d k_c/(K + k_c))", nodes=(CONTROLLER,), **NONNEG),
    _p("admittance.K_pd", "vec2", (2500.0, 2500.0), "1/s²", "inner Cartesian PD: position "
       "gain on x_c − x_r", nodes=(CONTROLLER,), **NONNEG),
    _p("admittance.K_dd", "vec2", (100.0, 100.0), "1/s", "inner Cartesian PD: velocity gain "
       "on ẋ_c − ẋ_r", nodes=(CONTROLLER,), **NONNEG),
    # reference
    _p("reference.kind", "str", "step", "", "desired force profile",
       choices=REFERENCE_KINDS, nodes=(CONTROLLER,)),
    _p("reference.value", "vec2", (10.0, 10.0), "N", "final desired force", nodes=(CONTROLLER,)),
    _p("reference.initial", "vec2", (0.0, 0.0), "N", "desired force before start",
       nodes=(CONTROLLER,)),
    _p("reference.start", "float", 0.0, "s", "time the profile starts", nodes=(CONTROLLER,),
       **NONNEG),
    _p("reference.ramp_time", "float", 1.0, "s", "duration of the smooth ramp",
       nodes=(CONTROLLER,), **POS),
    _p("reference.amplitude", "vec2", (0.0, 0.0), "N", "sine and chirp amplitude",
       nodes=(CONTROLLER,)),
    _p("reference.frequency_hz", "float", 0.5, "Hz", "sine frequency; the chirp's first",
       nodes=(CONTROLLER,), **NONNEG),
    _p("reference.frequency_end_hz", "float", 5.0, "Hz", "the chirp's last frequency",
       nodes=(CONTROLLER,), **NONNEG),
    _p("reference.sweep_time", "float", 10.0, "s", "the chirp's sweep from frequency_hz to "
       "frequency_end_hz (then held)", nodes=(CONTROLLER,), **POS),
    _p("reference.hold_time", "float", 3.0, "s", "trapezoid: time at value between the ramp "
       "up and the release", nodes=(CONTROLLER,), **NONNEG),
    _p("reference.release_time", "float", 1.0, "s", "trapezoid: the smooth ramp back to "
       "initial", nodes=(CONTROLLER,), **POS),
    _p("reference.waypoints", "waypoints", ((0.0, 0.0, 0.0), (1.0, 10.0, 10.0)), "s, N, N",
       "piecewise: [t after start, F_x, F_y] per waypoint (at most 16, t increasing), joined "
       "C² without overshoot", nodes=(CONTROLLER,)),
    _p("reference.blend_time", "float", 0.5, "s", "a live change of the reference crosses "
       "over from the old profile in this time (a step kind at once)", nodes=(CONTROLLER,),
       **NONNEG),
    # the task around the law (kernel/task.py, docs/contact.md): approach, contact, release
    _p("approach.enabled", "bool", False, "", "start in free space: a guarded move to the "
       "surface, contact detected from the force, the law handed over, a release at the "
       "end (false: the law from the first sample, in contact)", nodes=(CONTROLLER,),
       read_only=True),
    _p("approach.speed", "float", 0.02, "m/s", "approach speed along reference.value's "
       "direction", nodes=(CONTROLLER,), read_only=True, **POS),
    _p("approach.contact_speed", "float", 0.005, "m/s", "the approach's final speed, from "
       "approach.slow_distance before the told surface (0: approach.speed all the way)",
       nodes=(CONTROLLER,), read_only=True, **NONNEG),
    _p("approach.slow_distance", "float", 0.004, "m", "how far before the told surface (along "
       "the approach) it moves at the contact speed: at least the surface's uncertainty",
       nodes=(CONTROLLER,), read_only=True, **NONNEG),
    _p("approach.accel_time", "float", 0.3, "s", "each change of the approach's speed is a "
       "smoothstep over this time (long against the tool's period on the sensor, so that it "
       "does not ring)", nodes=(CONTROLLER,), read_only=True, **POS),
    _p("approach.surface", "vec2", (0.0, 0.0), "m", "where the controller is told the "
       "surface is, per axis from the tool's start", nodes=(CONTROLLER,), read_only=True),
    _p("approach.search", "float", 0.005, "m", "how far past the told surface the approach "
       "goes before it gives up (phase missed)", nodes=(CONTROLLER,), read_only=True,
       **NONNEG),
    _p("approach.threshold", "float", 1.0, "N", "contact: the measured force along the "
       "approach above this (set well over the sensor's noise)", nodes=(CONTROLLER,),
       read_only=True, **POS),
    _p("approach.touch_level", "float", 0.2, "N", "samples above this locate the surface "
       "(a line F = k x + b through them)", nodes=(CONTROLLER,), read_only=True, **NONNEG),
    _p("approach.debounce", "int", 3, "samples", "the contact (and its loss) must hold this "
       "many samples in a row", nodes=(CONTROLLER,), read_only=True, min=1, max=1000),
    _p("approach.touch_on_arm", "bool", True, "", "the touch's line is fitted against the "
       "arm's position (the encoders: no sensor noise in it), its slope the series stiffness "
       "of sensor and surface (false: against the tool's position x_r − K_s⁻¹F)",
       nodes=(CONTROLLER,), read_only=True),
    _p("approach.handover_time", "float", 0.5, "s", "the law's reference crosses from the "
       "force at contact to the task's in this time", nodes=(CONTROLLER,), read_only=True,
       **NONNEG),
    _p("approach.fade_time", "float", 0.02, "s", "at each phase change the effort crosses "
       "from the last phase's in this time", nodes=(CONTROLLER,), read_only=True, **NONNEG),
    _p("approach.kp", "float", 400.0, "1/s²", "motion servo: position gain",
       nodes=(CONTROLLER,), read_only=True, **POS),
    _p("approach.kv", "float", 40.0, "1/s", "motion servo: velocity gain",
       nodes=(CONTROLLER,), read_only=True, **POS),
    _p("approach.retract", "float", 0.005, "m", "after the release the tool backs off this "
       "far and holds", nodes=(CONTROLLER,), read_only=True, **NONNEG),
    _p("approach.retract_time", "float", 1.0, "s", "... in this time (a smoothstep, so the "
       "tool's acceleration the sensor sees stays small)", nodes=(CONTROLLER,),
       read_only=True, **POS),
    _p("approach.start_moving", "bool", True, "", "at contact the observer and the "
       "estimator's filters start from the tool's motion and the touch's force (false: at "
       "rest, f_e = k̂ y)", nodes=(CONTROLLER,), read_only=True),
    _p("approach.handover_rate", "bool", True, "", "the hand-over's reference starts at the "
       "force's rate at contact and brakes it (false: from the contact force at rest)",
       nodes=(CONTROLLER,), read_only=True),
    _p("approach.seed_stiffness", "bool", True, "", "the sliding law's K̂_e diagonal (and the "
       "damping least squares' k) start from the touch's slope at the first contact (false: "
       "K_e_hat as given)", nodes=(CONTROLLER,), read_only=True),
    _p("approach.refine_time", "float", 0.2, "s", "in contact the surface is refined from "
       "a least-squares line of the force against the arm's position (quasi-static: no "
       "tool inertia in it) and the law's origin moved to it in this time, from the end of "
       "the hand-over (0: the touch's location kept)", nodes=(CONTROLLER,), read_only=True,
       **NONNEG),
    _p("approach.release_level", "float", 0.3, "N", "a release (the task asking less than the "
       "threshold) leaves the law in charge until the measured force along the approach is "
       "below this for debounce samples, then retracts (0: retract at once)",
       nodes=(CONTROLLER,), read_only=True, **NONNEG),
    _p("approach.estimate_after", "float", 0.3, "s", "the sliding law's K̂_e and Ĉ_e "
       "adaptation is held for this long after each contact (the impact's transient: the "
       "sensor sees the tool's inertia more than the surface; 0: adapts at once)",
       nodes=(CONTROLLER,), read_only=True, **NONNEG),
    _p("approach.hold_estimate", "float", 0.5, "", "once pressed, the sliding law's K̂_e and "
       "Ĉ_e adaptation is held while the task asks for less than this part of "
       "|reference.value| (the release, where the deflection is small and noisy; 0: never)",
       nodes=(CONTROLLER,), read_only=True, min=0.0, max=1.0),
    # simulation
    _p("simulation.control_rate", "float", 1000.0, "Hz", "controller sample rate",
       read_only=True, min=1.0, max=1.0e6),
    _p("simulation.integration_step", "float", 5.0e-4, "s", "RK4 step (at most)",
       nodes=(PLANT,), read_only=True, max=0.01, **POS),
    _p("simulation.actuation_delay_periods", "int", 0, "periods", "declared actuation "
       "delay: the effort answering sample k is applied from t_(k+d) (a digital controller's "
       "one-period delay: d = 1)", read_only=True, min=0, max=10),
    _p("simulation.duration", "float", 10.0, "s", "model time to run", nodes=(PLANT,), **POS),
    _p("limits.max_joint_speed", "float", 50.0, "rad/s", "divergence bound on |q̇|",
       nodes=(PLANT,), **POS),
    _p("limits.max_displacement", "float", 0.5, "m", "divergence bound on |x_r| and |x_e|",
       nodes=(PLANT,), **POS),
    _p("limits.max_force", "float", 1.0e5, "N", "divergence bound on |F_s|", nodes=(PLANT,),
       **POS),
    # safety (controller side, core/safety.py, docs/reliability.md)
    _p("safety.max_effort", "vec2", (1.0e6, 1.0e6), "N·m", "per-joint effort saturation, "
       "applied last (1e6: none)", nodes=(CONTROLLER,), **POS),
    _p("safety.max_effort_rate", "vec2", (1.0e6, 1.0e6), "N·m/ms", "per-joint effort rate "
       "limit, applied last (1e6: none)", nodes=(CONTROLLER,), **POS),
    _p("safety.timeout_periods", "int", 20, "periods", "an input not refreshed for this many "
       "periods is stale: the effort goes safe", nodes=(CONTROLLER,), min=1),
    _p("safety.safe_mode", "str", "hold_decay", "", "effort while an input is stale: zero, or "
       "the last effort held for hold_time then decayed", choices=SAFE_MODES,
       nodes=(CONTROLLER,)),
    _p("safety.hold_time", "float", 0.01, "s", "hold of the last effort before the decay",
       nodes=(CONTROLLER,), **NONNEG),
    _p("safety.decay_time", "float", 0.02, "s", "time constant of the decay to zero",
       nodes=(CONTROLLER,), **NONNEG),
    _p("safety.blend_time", "float", 0.05, "s", "live gain changes and the return from safe "
       "are blended over this time (0: at once)", nodes=(CONTROLLER,), **NONNEG),
    _p("safety.max_force", "float", 1.0e4, "N", "a wrench beyond this is physically impossible: "
       "the sample is dropped", nodes=(CONTROLLER,), **POS),
    _p("safety.max_joint_speed", "float", 100.0, "rad/s", "a joint speed beyond this is "
       "physically impossible: the sample is dropped", nodes=(CONTROLLER,), **POS),
    # fault injection (plant side, core/faults.py, docs/reliability.md): a start time < 0
    # turns that fault off (default -1); intervals are [start, start + duration) of model time
    _p("fault.dropout_start", "float", -1.0, "s", "sensor dropout: no joint state or wrench "
       "published from this model time (< 0: off)", nodes=(PLANT,), min=-1.0),
    _p("fault.dropout_duration", "float", 0.1, "s", "length of the sensor dropout",
       nodes=(PLANT,), **NONNEG),
    _p("fault.noise_start", "float", -1.0, "s", "noise burst: extra Gaussian noise on the "
       "wrench from this model time (< 0: off)", nodes=(PLANT,), min=-1.0),
    _p("fault.noise_duration", "float", 0.1, "s", "length of the noise burst", nodes=(PLANT,),
       **NONNEG),
    _p("fault.noise_std", "float", 1.0, "N", "standard deviation of the burst noise, per axis",
       nodes=(PLANT,), **NONNEG),
    _p("fault.noise_seed", "int", 1, "", "seed of the burst noise generator", nodes=(PLANT,)),
    _p("fault.delay_start", "float", -1.0, "s", "sensor delay: joint state and wrench "
       "published delay_periods late from this model time (< 0: off)", nodes=(PLANT,),
       min=-1.0),
    _p("fault.delay_duration", "float", 1.0, "s", "length of the sensor delay", nodes=(PLANT,),
       **NONNEG),
    _p("fault.delay_periods", "int", 10, "periods", "sensor delay d: sample k is published at "
       "sample k + d (FIFO)", nodes=(PLANT,), min=0, max=10000),
    _p("fault.nan_time", "float", -1.0, "s", "NaN samples: the wrench of the sample at this "
       "model time is (NaN, NaN) (< 0: off)", nodes=(PLANT,), min=-1.0),
    _p("fault.nan_count", "int", 1, "", "number of NaN wrench samples", nodes=(PLANT,), min=1),
    _p("fault.nan_spacing", "int", 1, "periods", "spacing of the NaN wrench samples",
       nodes=(PLANT,), min=1),
    _p("fault.stiffness_step_time", "float", -1.0, "s", "environment stiffness step: K_e "
       "scaled by stiffness_step_factor from this model time (< 0: off)", nodes=(PLANT,),
       min=-1.0),
    _p("fault.stiffness_step_factor", "float", 10.0, "", "factor on K_e (linear: the matrix; "
       "saturating: slope, plateau, coupling)", nodes=(PLANT,), min=1.0e-3, max=1.0e3),
)

# Node-level parameters (not part of a scenario): timing, executor, start and end of a run.
NODE_SPECS: tuple[ParamSpec, ...] = (
    ParamSpec("mode", "str", "realtime", "", "timing: realtime (wall-clock 1 kHz timer in the "
              "plant) or lockstep (plant publishes /clock, advances when the effort arrived)",
              choices=("realtime", "lockstep"), read_only=True),
    ParamSpec("executor", "str", "events", "", "rclpy executor: events (EventsExecutor, its "
              "queue run 50 ms a call) or single (SingleThreadedExecutor)",
              choices=("events", "single"), read_only=True),
    ParamSpec("thread_priority", "int", 0, "", "SCHED_FIFO priority of every thread of the "
              "node's process (ros2_control's thread_priority; 0: off, the normal scheduler). "
              "Not permitted: one warning and the node runs on", min=0, max=99, read_only=True),
    ParamSpec("cpu_affinity", "intlist", (), "", "CPU indices the node's process runs on "
              "(every thread; []: off, any CPU). CPUs this machine lacks: one warning, not "
              "applied", min=0, read_only=True),
    ParamSpec("deadline_periods", "int", 0, "periods", "realtime: sample k's effort is on time "
              "if it arrives before tick k + deadline_periods (0: the loop's declared timing, "
              "simulation.actuation_delay_periods + 1; 1: within the period)", min=0, max=10,
              read_only=True,
              nodes=(PLANT,)),
    ParamSpec("sensor_reliability", "str", "reliable", "", "realtime QoS reliability of the "
              "sensor-like streams the node publishes (joint_states, ft_sensor/wrench, ground "
              "truth, markers; the controller's ~/state/*): reliable (default-QoS and "
              "best-effort subscribers both match) or best_effort (only best-effort ones do); "
              "lockstep is always reliable", choices=("reliable", "best_effort"),
              read_only=True),
    ParamSpec("start_timeout", "float", 30.0, "s", "realtime: wall time the plant waits, once "
              "a controller is connected, for the effort answering its first sample before the "
              "world starts; past it the run ends with one error (exit 1)", min=0.0,
              exclusive_min=True, read_only=True, nodes=(PLANT,)),
    ParamSpec("paused", "bool", False, "", "hold the model (no integration, no samples); the "
              "loop starts when this is false and the controller is connected", nodes=(PLANT,)),
    # display only (plant_sim's ~/markers, docs/nodes.md "Seeing the arm"); live-settable
    ParamSpec("viz.rate", "float", 30.0, "Hz", "model-time rate of ~/markers (every "
              "round(control_rate / rate) samples), published only while someone subscribes",
              min=1.0, max=100.0, nodes=(PLANT,)),
    ParamSpec("viz.force_scale", "float", 0.02, "m/N", "length of the force arrows per newton",
              min=0.0, exclusive_min=True, max=10.0, nodes=(PLANT,)),
    ParamSpec("viz.deformation_scale", "float", 1.0, "", "magnification of the displacements "
              "about the contact point fk(q0) in the markers (end point, sensor deflection, "
              "environment deformation); 1: true to scale", min=1.0, max=1000.0,
              nodes=(PLANT,)),
    ParamSpec("reference_timeout_periods", "int", 100, "periods", "a ~/reference message "
              "overrides the profile until this many samples pass without a new one",
              min=1, nodes=(CONTROLLER,)),
    ParamSpec("exit_when_plant_done", "bool", False, "", "exit (code 0) once the plant said "
              "the run is over (plant_sim/done) and the controller went idle; else stay idle",
              nodes=(CONTROLLER,)),
)

BY_NAME: dict[str, ParamSpec] = {s.name: s for s in SPECS}
SECTIONS: tuple[str, ...] = tuple(dict.fromkeys(s.section for s in SPECS))
IN_SECTION: dict[str, tuple[ParamSpec, ...]] = {
    sec: tuple(s for s in SPECS if s.section == sec) for sec in SECTIONS}


def defaults() -> dict[str, Any]:
    return {s.name: s.default for s in SPECS}


def specs_for(node: str) -> list[ParamSpec]:
    return [s for s in SPECS if node in s.nodes]
