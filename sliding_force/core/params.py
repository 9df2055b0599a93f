"""What a scenario holds: every parameter set as a frozen dataclass, validated where it is
built. No kernel here (numpy and numba are not imported), so scenario files load in a
process that never runs the loop, such as ``run``'s monitor; the classes that run these
parameters (``Arm``, ``Sensor``, the controllers, ...) import them from here.

Units: SI throughout (m, kg, N, s, rad); matrices are row-major 2×2 tuples.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, fields, replace
from typing import Any

from .kernel.layout import (
    ABSORPTIONS,
    BOUNDS,
    MAX_WAYPOINTS,
    REFERENCE_KINDS,
    STRUCTURES,
    SWITCHINGS,
    UH_ROWS,
)
from .mat2 import Mat2, Vec2, mm, rotation, transpose

MASS_MODELS = ("point", "rod")
SAFE_MODES = ("zero", "hold_decay")


# -- the robot and its sensor --------------------------------------------------------------
@dataclass(frozen=True)
class ArmParams:
    """Geometry and mass distribution of the 2-link arm.

    mass_model: "point" puts each link's mass at its distal end (no rotational inertia);
    "rod" treats each link as a uniform rod (centre of mass at l/2, inertia m l²/12).
    """

    lengths: Vec2 = (1.0, 1.0)
    masses: Vec2 = (10.0, 10.0)
    mass_model: str = "point"
    gravity: Vec2 = (0.0, 0.0)
    q0: Vec2 = (0.0, math.pi / 2)
    payload: float = 0.0  # kg, a point mass at the tool (link 2's tip)

    def __post_init__(self) -> None:
        if self.payload < 0.0:
            raise ValueError(f"payload must be >= 0, got {self.payload}")
        if min(self.lengths) <= 0.0:
            raise ValueError(f"link lengths must be positive, got {self.lengths}")
        if min(self.masses) <= 0.0:
            raise ValueError(f"link masses must be positive, got {self.masses}")
        if self.mass_model not in MASS_MODELS:
            raise ValueError(f"mass_model must be one of {MASS_MODELS}, got {self.mass_model!r}")
        if abs(math.sin(self.q0[1])) < 1e-3:
            raise ValueError(f"initial pose q0={self.q0} is singular (q2 = 0 or pi)")


@dataclass(frozen=True)
class SensorParams:
    """k_so: diagonal stiffness in the sensor frame (N/m); angle: sensor frame rotation (rad)."""

    k_so: Vec2 = (1.0e4, 1.0e4)
    angle: float = 0.0
    noise_std: float = 0.0
    bias: Vec2 = (0.0, 0.0)
    quantum: float = 0.0
    seed: int = 0
    delay_periods: int = 0

    def __post_init__(self) -> None:
        if min(self.k_so) <= 0.0:
            raise ValueError(f"sensor stiffness must be positive, got {self.k_so}")
        if self.noise_std < 0.0 or self.quantum < 0.0:
            raise ValueError("sensor noise_std and quantum must be >= 0")
        if self.delay_periods < 0:
            raise ValueError("sensor delay_periods must be >= 0")


@dataclass(frozen=True)
class DriveParams:
    """The joints' drives (kernel/plant.py), per joint: viscous friction (N·m·s/rad), Coulomb
    friction (N·m), stiction (N·m: the static excess over Coulomb, decaying as a Stribeck
    curve over ``stribeck_velocity``, rad/s), the regularised sign's velocity
    (``smoothing_velocity``, rad/s), the torque saturation (``max_torque``, N·m) and a
    first-order torque lag (``lag_ms``, ms; 0: none). The defaults are eq. 1's ideal drives."""

    viscous: Vec2 = (0.0, 0.0)
    coulomb: Vec2 = (0.0, 0.0)
    stiction: Vec2 = (0.0, 0.0)
    stribeck_velocity: Vec2 = (0.01, 0.01)
    smoothing_velocity: Vec2 = (1.0e-3, 1.0e-3)
    max_torque: Vec2 = (1.0e6, 1.0e6)
    lag_ms: Vec2 = (0.0, 0.0)

    def __post_init__(self) -> None:
        if min(*self.viscous, *self.coulomb, *self.stiction, *self.lag_ms) < 0.0:
            raise ValueError("drive: friction and lag must be >= 0")
        if min(*self.stribeck_velocity, *self.smoothing_velocity, *self.max_torque) <= 0.0:
            raise ValueError("drive: stribeck_velocity, smoothing_velocity and max_torque "
                             "must be > 0")

    @property
    def friction(self) -> bool:
        """Any friction at all."""
        return max(*self.viscous, *self.coulomb, *self.stiction) > 0.0


@dataclass(frozen=True)
class ModelParams:
    """What the controller believes of the robot, as factors on the truth (1: exact): the
    link masses and lengths (per link), the payload (a factor on the true one; 0: the
    controller does not know of it) and the sensor's stiffness (per axis). The tool and
    environment inertia the law assumes is ``controller.H_e``."""

    link_masses_scale: Vec2 = (1.0, 1.0)
    link_lengths_scale: Vec2 = (1.0, 1.0)
    payload_scale: float = 1.0
    sensor_stiffness_scale: Vec2 = (1.0, 1.0)

    def __post_init__(self) -> None:
        if min(*self.link_masses_scale, *self.link_lengths_scale,
               *self.sensor_stiffness_scale) <= 0.0 or self.payload_scale < 0.0:
            raise ValueError("model: the mass, length and stiffness factors must be > 0, "
                             "the payload's >= 0")

    def arm(self, true: ArmParams) -> ArmParams:
        """The arm the controller's model has."""
        m, ln = self.link_masses_scale, self.link_lengths_scale
        return replace(true, masses=(true.masses[0] * m[0], true.masses[1] * m[1]),
                       lengths=(true.lengths[0] * ln[0], true.lengths[1] * ln[1]),
                       payload=true.payload * self.payload_scale)

    def sensor(self, true: SensorParams) -> SensorParams:
        """The sensor the controller's model has (its stiffness)."""
        k = self.sensor_stiffness_scale
        return replace(true, k_so=(true.k_so[0] * k[0], true.k_so[1] * k[1]))


def sensor_stiffness(params: SensorParams) -> Mat2:
    """K_s = Rᵀ K_so R (N/m), Appendix I."""
    R = rotation(params.angle)
    K_so = (params.k_so[0], 0.0, 0.0, params.k_so[1])
    return mm(transpose(R), mm(K_so, R))


# -- the sliding law, its estimator and its real-sensor front end ---------------------------------
@dataclass(frozen=True)
class EstimatorParams:
    """gamma: 1/(m²·s) (plain gradient) or 1/s (normalised); mu: m²; start_time: s;
    filter_bandwidth: rad/s (0: no filter); k_min, k_max: N/m (projection); damping: the
    least-squares Ĉ_e beside K̂_e (real-sensor front end only); inertia: Ĥ_e's diagonal in
    the same least squares, kept within inertia_range (factors on controller.H_e)."""

    enabled: bool = False
    gamma: float = 100.0
    normalised: bool = False
    mu: float = 1.0e-6
    structure: str = "diagonal"
    start_time: float = 0.0
    bound_update: bool = True
    min_deflection: float = 1.0e-5
    filter_bandwidth: float = 0.0
    projection: bool = False
    k_min: float = 10.0
    k_max: float = 1.0e6
    damping: bool = False
    inertia: bool = False
    inertia_range: Vec2 = (0.25, 4.0)

    def __post_init__(self) -> None:
        if self.gamma < 0.0:
            raise ValueError(f"gamma must be >= 0, got {self.gamma}")
        if self.mu <= 0.0:
            raise ValueError(f"mu must be > 0, got {self.mu}")
        if self.structure not in STRUCTURES:
            raise ValueError(f"structure must be one of {STRUCTURES}, got {self.structure!r}")
        if self.min_deflection <= 0.0:
            raise ValueError("min_deflection must be > 0")
        if self.filter_bandwidth < 0.0 or not 0.0 <= self.k_min < self.k_max:
            raise ValueError("filter_bandwidth must be >= 0 and 0 <= k_min < k_max")
        if self.damping and self.filter_bandwidth <= 0.0:
            raise ValueError("estimator.damping needs estimator.filter_bandwidth > 0 (its "
                             "regressor is the filtered deflection rate)")
        if self.inertia and not self.damping:
            raise ValueError("estimator.inertia needs estimator.damping (one least squares "
                             "of (k, c, m))")
        if not 0.0 < self.inertia_range[0] <= 1.0 <= self.inertia_range[1]:
            raise ValueError("estimator.inertia_range must be (lo, hi) with 0 < lo <= 1 <= hi")


@dataclass(frozen=True)
class ObserverParams:
    """The real-sensor front end (kernel/observer.py): force_noise N, force_drift N²/s,
    accel_noise m²/s³, delay_periods (prediction horizon), damping N·s/m (injected);
    input_ramp (x_r over the period as a ramp in the discretisation); reference_model
    (inject on ẋ_e − ẋ_d), reference_damping N·s/m (the model's own),
    reference_stiffness_time s (its K̂_e's lag), reference_absorption (eq. 18 relative to the
    reference's robot motion); disturbance_bandwidth rad/s (the joints' disturbance
    observer, kernel/disturbance.py; 0: off) and disturbance_deadband N·m."""

    enabled: bool = False
    force_noise: float = 0.05
    force_drift: float = 1.0e-4
    accel_noise: float = 0.0
    delay_periods: int = 0
    damping: float = 0.0
    input_ramp: bool = False
    model_change_variance: bool = False
    reference_model: bool = False
    reference_damping: float = 0.0
    reference_stiffness_time: float = 0.0
    reference_absorption: bool = False
    disturbance_bandwidth: float = 0.0
    disturbance_deadband: float = 0.0

    def __post_init__(self) -> None:
        if self.force_noise <= 0.0 or min(self.force_drift, self.accel_noise,
                                          self.damping, self.reference_damping,
                                          self.reference_stiffness_time) < 0.0:
            raise ValueError("observer: force_noise must be > 0; drift, noise, damping >= 0")
        if not 0 <= self.delay_periods < UH_ROWS:
            raise ValueError(f"observer.delay_periods must be in [0, {UH_ROWS - 1}]")
        if min(self.disturbance_bandwidth, self.disturbance_deadband) < 0.0:
            raise ValueError("observer.disturbance_bandwidth and _deadband must be >= 0")
        if self.disturbance_bandwidth > 0.0 and self.delay_periods > UH_ROWS - 2:
            raise ValueError("observer.disturbance_bandwidth needs delay_periods <= "
                             f"{UH_ROWS - 2} (the efforts it keeps)")


@dataclass(frozen=True)
class SlidingParams:
    """Gains and model knowledge of the sliding law.

    lam: Λ diagonal (1/s). N: N diagonal (m/s²). G: N·s/m. delta: δ (N/s).
    K_e_hat: initial K̂_e (N/m). C_e_hat: Ĉ_e (N·s/m). D_k, D_c: uncertainty bounds (–).
    H_e: the environment (tool) inertia, known (kg).
    switching: "sign" (eq. 15) or "saturation" (sgn replaced by sat(s_i / phi_i)).
    phi: saturation boundary-layer width per axis (N/s).
    bound: "elementwise" (a true bound, ERRATA 3) or "paper" (|a_1| + |a_2| as printed).
    absorption: "squared" (‖w‖², makes eq. 19 follow), "paper" (‖w‖ as printed) or "off".
    epsilon: regularisation of the absorption term's denominator (units of ‖w‖²).
    force_rate_cutoff_hz: low-pass on the Ḟ_s backward difference (0 = none).
    phi_rate: 1/s; > 0 widens φ to K_s p / phi_rate (the robust term's slope cap).
    """

    lam: Vec2 = (1.5, 1.5)
    N: Vec2 = (50.0, 50.0)
    G: Mat2 = (35.0, 0.0, 0.0, 35.0)
    delta: float = 1.0e-3
    K_e_hat: Mat2 = (1.0e4, 0.0, 0.0, 1.0e4)
    C_e_hat: Mat2 = (0.0, 0.0, 0.0, 0.0)
    D_k: Mat2 = (3.0, 0.0, 0.0, 3.0)
    D_c: Mat2 = (0.0, 0.0, 0.0, 0.0)
    H_e: Mat2 = (1.0, 0.0, 0.0, 1.0)
    switching: str = "sign"
    phi: Vec2 = (1.0, 1.0)
    bound: str = "elementwise"
    absorption: str = "squared"
    epsilon: float = 1.0e-9
    force_rate_cutoff_hz: float = 0.0
    phi_rate: float = 0.0
    estimator: EstimatorParams = field(default_factory=EstimatorParams)
    observer: ObserverParams = field(default_factory=ObserverParams)

    def __post_init__(self) -> None:
        if min(self.lam) <= 0.0 or min(self.N) < 0.0:
            raise ValueError("Lambda must be > 0 and N >= 0 on both axes")
        if self.delta <= 0.0:
            raise ValueError(f"delta must be > 0, got {self.delta}")
        if self.switching not in SWITCHINGS:
            raise ValueError(f"switching must be one of {SWITCHINGS}, got {self.switching!r}")
        if self.bound not in BOUNDS:
            raise ValueError(f"bound must be one of {BOUNDS}, got {self.bound!r}")
        if self.absorption not in ABSORPTIONS:
            raise ValueError(f"absorption must be one of {ABSORPTIONS}, got {self.absorption!r}")
        if min(self.phi) <= 0.0 or self.epsilon < 0.0:
            raise ValueError("phi must be > 0 and epsilon >= 0")
        if min(self.D_k + self.D_c) < 0.0:
            raise ValueError("uncertainty bounds D_k and D_c must be >= 0")
        if self.force_rate_cutoff_hz < 0.0 or self.phi_rate < 0.0:
            raise ValueError("force_rate_cutoff_hz and phi_rate must be >= 0")


# -- the baselines (core/baselines.py) ---------------------------------------------------------
def _check_nonneg(name: str, v: Vec2) -> None:
    if min(v) < 0.0:
        raise ValueError(f"{name} must be >= 0 on both axes, got {v}")


@dataclass(frozen=True)
class PIParams:
    """Explicit PI force control gains, per Cartesian axis.

    K_p: proportional force gain (–, N per N). K_i: integral gain (1/s). K_v: active damping
    on ẋ_r (N·s/m). integral_limit: anti-windup bound on |K_i ∫e| (N).
    Defaults: see docs/robustness.md ("Gains"); chosen on example 1 at 1 kHz.
    """

    K_p: Vec2 = (3.0, 3.0)
    K_i: Vec2 = (10.0, 10.0)
    K_v: Vec2 = (100.0, 200.0)
    integral_limit: float = 100.0

    def __post_init__(self) -> None:
        _check_nonneg("pi.K_p", self.K_p)
        _check_nonneg("pi.K_i", self.K_i)
        _check_nonneg("pi.K_v", self.K_v)
        if self.integral_limit < 0.0:
            raise ValueError(f"pi.integral_limit must be >= 0, got {self.integral_limit}")


@dataclass(frozen=True)
class AdmittanceParams:
    """Admittance control: virtual M, D, K driven by F_d − F_s, tracked by a Cartesian PD.

    mass: M (kg, > 0). damping: D (N·s/m). stiffness: K (N/m, 0 = force regulation).
    K_pd: inner-loop position gain (1/s²). K_dd: inner-loop velocity gain (1/s).
    Defaults: see docs/robustness.md ("Gains"); chosen on example 1 at 1 kHz.
    """

    mass: Vec2 = (1.0, 1.0)
    damping: Vec2 = (200.0, 200.0)
    stiffness: Vec2 = (0.0, 0.0)
    K_pd: Vec2 = (2500.0, 2500.0)
    K_dd: Vec2 = (100.0, 100.0)

    def __post_init__(self) -> None:
        if min(self.mass) <= 0.0:
            raise ValueError(f"admittance.mass must be > 0 on both axes, got {self.mass}")
        _check_nonneg("admittance.damping", self.damping)
        _check_nonneg("admittance.stiffness", self.stiffness)
        _check_nonneg("admittance.K_pd", self.K_pd)
        _check_nonneg("admittance.K_dd", self.K_dd)


# -- the task -------------------------------------------------------------------------------------
Waypoint = tuple[float, float, float]  # (t after start (s), F_x (N), F_y (N))
SETPOINT_KINDS = ("constant", "step", "ramp")  # references that end at a held value


@dataclass(frozen=True)
class ReferenceProfile:
    """A desired force profile (kernel/reference.py evaluates it: core/reference.py).

    Before ``start`` every profile but piecewise holds ``initial`` (N). After it: constant /
    step hold ``value``; ramp is a quintic smoothstep from ``initial`` to ``value`` over
    ``ramp_time`` (s); sine is ``value + amplitude·sin(2π f (t − start))`` (N, Hz); chirp
    sweeps f from ``frequency_hz`` to ``frequency_end_hz`` over ``sweep_time`` (s), both
    faded in from ``initial`` over ``ramp_time`` (no step at start); trapezoid
    ramps to ``value``, holds ``hold_time`` and ramps back to ``initial`` over
    ``release_time``; piecewise passes through ``waypoints`` (t after start, F_x, F_y), C²
    and without overshoot between them. ``blend_time`` (s): a live change of the profile
    crosses over from the old one in this time (a step at once)."""

    kind: str = "step"
    value: Vec2 = (10.0, 10.0)
    initial: Vec2 = (0.0, 0.0)
    start: float = 0.0
    ramp_time: float = 1.0
    amplitude: Vec2 = (0.0, 0.0)
    frequency_hz: float = 0.5
    frequency_end_hz: float = 5.0
    sweep_time: float = 10.0
    hold_time: float = 3.0
    release_time: float = 1.0
    waypoints: tuple[Waypoint, ...] = ((0.0, 0.0, 0.0), (1.0, 10.0, 10.0))
    blend_time: float = 0.5

    def __post_init__(self) -> None:
        if self.kind not in REFERENCE_KINDS:
            raise ValueError(f"reference kind must be one of {REFERENCE_KINDS}, "
                             f"got {self.kind!r}")
        if self.start < 0.0 or self.ramp_time <= 0.0 or self.frequency_hz < 0.0:
            raise ValueError("reference needs start >= 0, ramp_time > 0 and frequency >= 0")
        if (self.frequency_end_hz < 0.0 or self.sweep_time <= 0.0 or self.hold_time < 0.0
                or self.release_time <= 0.0 or self.blend_time < 0.0):
            raise ValueError("reference needs frequency_end_hz >= 0, sweep_time > 0, "
                             "hold_time >= 0, release_time > 0 and blend_time >= 0")
        wp = self.waypoints
        if len(wp) > MAX_WAYPOINTS:
            raise ValueError(f"at most {MAX_WAYPOINTS} waypoints, got {len(wp)}")
        if any(len(w) != 3 for w in wp):
            raise ValueError("a waypoint is [t, F_x, F_y] (s, N, N)")
        if any(b[0] <= a[0] for a, b in zip(wp, wp[1:], strict=False)):
            raise ValueError("waypoint times must increase")
        if wp and wp[0][0] < 0.0:
            raise ValueError("waypoint times are after start: >= 0")
        if self.kind == "piecewise" and len(wp) < 2:
            raise ValueError("a piecewise reference needs at least 2 waypoints")

    @property
    def setpoint(self) -> bool:
        """True for the kinds that end at a held value (constant, step, ramp)."""
        return self.kind in SETPOINT_KINDS

    @property
    def periodic(self) -> bool:
        """True for a sine: one frequency, whose lag the metrics report."""
        return self.kind == "sine"

    def final_value(self) -> Vec2:
        """The value the force should end at: ``value`` (the mean of a sine or chirp),
        ``initial`` after a trapezoid's release, the last waypoint."""
        if self.kind == "trapezoid":
            return self.initial
        if self.kind == "piecewise":
            return (self.waypoints[-1][1], self.waypoints[-1][2])
        return self.value

    def scale(self) -> Vec2:
        """Per axis, the force (N) that tracking errors are a percentage of: |value| of a
        set-point, the amplitude of a sine or chirp, the largest excursion from ``initial``
        of a trapezoid, the largest |F| of the waypoints."""
        if self.kind in ("sine", "chirp"):
            return (abs(self.amplitude[0]), abs(self.amplitude[1]))
        if self.kind == "trapezoid":
            return (abs(self.value[0] - self.initial[0]), abs(self.value[1] - self.initial[1]))
        if self.kind == "piecewise":
            return (max(abs(w[1]) for w in self.waypoints),
                    max(abs(w[2]) for w in self.waypoints))
        return (abs(self.value[0]), abs(self.value[1]))


@dataclass(frozen=True)
class ApproachParams:
    """The task around the law (kernel/task.py): from free space a guarded move at
    ``speed`` (m/s) along reference.value's direction, contact at ``threshold`` (N) for
    ``debounce`` samples, the surface located from the samples above ``touch_level`` (N),
    the reference and the effort handed over in ``handover_time`` and ``fade_time`` (s), a
    release backing off by ``retract`` (m) in ``retract_time`` (s); the servo's gains ``kp``
    (1/s²), ``kv`` (1/s); ``surface`` (m per axis) is where the controller is told the
    surface is, and it gives up ``search`` (m) past it."""

    enabled: bool = False
    speed: float = 0.02
    contact_speed: float = 0.005
    slow_distance: float = 0.004
    accel_time: float = 0.3
    surface: Vec2 = (0.0, 0.0)
    search: float = 0.005
    threshold: float = 1.0
    touch_level: float = 0.2
    touch_on_arm: bool = True
    debounce: int = 3
    handover_time: float = 0.5
    fade_time: float = 0.02
    kp: float = 400.0
    kv: float = 40.0
    retract: float = 0.005
    retract_time: float = 1.0
    start_moving: bool = True
    handover_rate: bool = True
    seed_stiffness: bool = True
    refine_time: float = 0.2
    release_level: float = 0.3
    hold_estimate: float = 0.5
    estimate_after: float = 0.3

    def __post_init__(self) -> None:
        if min(self.speed, self.threshold, self.kp, self.kv, self.retract_time,
               self.accel_time) <= 0.0:
            raise ValueError("approach: speed, threshold, kp, kv, retract_time and accel_time "
                             "must be > 0")
        if min(self.contact_speed, self.slow_distance) < 0.0:
            raise ValueError("approach: contact_speed and slow_distance must be >= 0")
        if min(self.search, self.touch_level, self.handover_time, self.fade_time,
               self.retract, self.refine_time, self.release_level,
               self.estimate_after) < 0.0 or self.debounce < 1:
            raise ValueError("approach: search, touch_level, handover_time, fade_time, "
                             "retract, refine_time, release_level and estimate_after "
                             "must be >= 0, "
                             "debounce >= 1")
        if not 0.0 <= self.hold_estimate <= 1.0:
            raise ValueError("approach.hold_estimate must be in [0, 1]")
        if self.touch_level >= self.threshold:
            raise ValueError("approach.touch_level must be below approach.threshold")


# -- safety and faults ----------------------------------------------------------------------------
@dataclass(frozen=True)
class SafetyParams:
    """max_effort: N·m per joint (inf: none); max_effort_rate: N·m per ms (inf: none);
    timeout_periods: periods without fresh input before going safe; hold_time, decay_time,
    blend_time: s; max_force (N) and max_joint_speed (rad/s): beyond them an input is
    physically impossible."""

    max_effort: Vec2 = (1.0e6, 1.0e6)
    max_effort_rate: Vec2 = (1.0e6, 1.0e6)
    timeout_periods: int = 20
    safe_mode: str = "hold_decay"
    hold_time: float = 0.01
    decay_time: float = 0.02
    blend_time: float = 0.05
    max_force: float = 1.0e4
    max_joint_speed: float = 100.0

    def __post_init__(self) -> None:
        if min(self.max_effort) <= 0 or min(self.max_effort_rate) <= 0:
            raise ValueError("effort limits must be > 0 (inf for none)")
        if self.timeout_periods < 1:
            raise ValueError("timeout_periods must be >= 1")
        if self.safe_mode not in SAFE_MODES:
            raise ValueError(f"safe_mode must be one of {SAFE_MODES}")
        if min(self.hold_time, self.decay_time, self.blend_time) < 0:
            raise ValueError("hold, decay and blend times must be >= 0")


@dataclass(frozen=True)
class FaultParams:
    """Times and durations in s of model time (start < 0: that fault off), noise_std in N,
    delay_periods and nan_spacing in control periods, stiffness_step_factor dimensionless
    (core/faults.py describes each fault)."""

    dropout_start: float = -1.0
    dropout_duration: float = 0.1
    noise_start: float = -1.0
    noise_duration: float = 0.1
    noise_std: float = 1.0
    noise_seed: int = 1
    delay_start: float = -1.0
    delay_duration: float = 1.0
    delay_periods: int = 10
    nan_time: float = -1.0
    nan_count: int = 1
    nan_spacing: int = 1
    stiffness_step_time: float = -1.0
    stiffness_step_factor: float = 10.0

    def __post_init__(self) -> None:
        if min(self.dropout_duration, self.noise_duration, self.delay_duration,
               self.noise_std) < 0.0:
            raise ValueError("fault durations and noise_std must be >= 0")
        if self.delay_periods < 0 or self.nan_count < 1 or self.nan_spacing < 1:
            raise ValueError("delay_periods must be >= 0, nan_count and nan_spacing >= 1")
        if not self.stiffness_step_factor > 0.0:
            raise ValueError("stiffness_step_factor must be > 0")

    @classmethod
    def from_values(cls, values: dict[str, Any]) -> FaultParams:
        """From dotted schema values (``fault.<field>``); missing keys keep the default."""
        return cls(**{f.name: values[f"fault.{f.name}"] for f in fields(cls)
                      if f"fault.{f.name}" in values})
