"""Eq. 1's plant rebuilt in MuJoCo: an independent engine to cross-check core/plant.py.

    H*(q) q̈ + C*(q, q̇) q̇ + g(q) = τ − Jᵀ F_s        two hinges, MuJoCo's own rigid-body maths
    H_e ẍ_e + C_e ẋ_e + K_e x_e = F_s               a tool body on two world-frame slides
    F_s = K_s (x_r − x_e),  x_r = fk(q) − fk(q0)       a spring between two sites

The arm is two hinges about z (q1 from the world x axis, q2 relative to link 1), so MuJoCo's
qpos is the project's q. Each link's mass sits at its tip (``mass_model: point``) or at l/2
with the rod's m l²/12 about z (``rod``); MuJoCo wants every inertia positive, so a point
mass carries ``point_inertia`` (kg·m²) about each axis, the only deviation from eq. 1 (its
effect is measured by test/test_mujoco_crosscheck.py). Planar motion turns about z only,
so only the z entry of a link's inertia enters the dynamics. Gravity is ``arm.gravity`` in
the xy plane; the tool is gravity-compensated (``gravcomp``) because eq. 1's environment has
no weight.

The tool (the paper's H_e, "the environment and the masses after the force sensor") is a
body on two slide joints along the world axes, so its qpos is x_e: the slides' own
stiffness and damping are K_e and C_e; its mass is the smaller diagonal entry of H_e and
each slide's armature (added to that joint's diagonal of MuJoCo's mass matrix) the rest.
A site "rest" on the tool lies at fk(q0) (the tip's position at q0 by trigonometry; MuJoCo's
own frames put the tip there to rounding), so tip − rest = x_r − x_e. The sensor spring is
either (``spring="tendon"``) a spatial tendon between the tip and rest sites with zero rest
length, whose force k·L along the line is k(x_r − x_e) exactly (only for an isotropic K_s),
or (``spring="callback"``) K_s(x_r − x_e) added to qfrc_passive from MuJoCo's site positions
and site Jacobians in a passive-force callback, which MuJoCo calls at every RK4 stage. K_s
is Rᵀ K_so R (eq. 1, Appendix I) with R the rotation by ``sensor.angle`` taking world to
sensor coordinates: the world-fixed site "sensor" carries the sensor's axes, at −angle
about z, and K_s = X K_so Xᵀ with X its orientation as MuJoCo computes it.

Integration: MuJoCo's RK4 at the largest step ≤ ``simulation.integration_step`` that
divides the control period, as kernel/plant.py does; the effort τ (N·m) is qfrc_applied,
held over ``advance`` (zero-order hold). MuJoCo is a test and bench dependency only.
"""

from __future__ import annotations

import math

import mujoco
import numpy as np

from sliding_force.core.environment import LinearStiffness
from sliding_force.core.scenario import Scenario

SPRINGS = ("tendon", "callback")
POINT_INERTIA = 1e-12  # kg·m²; MuJoCo rejects inertias below mjMINVAL = 1e-15
TOOL_INERTIA = 1.0     # kg·m²; the tool has no rotational joint, so it never enters

State = tuple[float, float, float, float, float, float, float, float]


def _diagonal(M: tuple[float, float, float, float], name: str) -> tuple[float, float]:
    if M[1] != 0.0 or M[2] != 0.0:
        raise ValueError(f"MuJoCo model: {name} {M} must be diagonal (the slides' own "
                         "stiffness, damping and armature are per joint)")
    return M[0], M[3]


def _fk(lengths: tuple[float, float], q: tuple[float, float]) -> tuple[float, float]:
    """The arm's tip in the world frame, m (where the rest site goes)."""
    l1, l2 = lengths
    return (l1 * math.cos(q[0]) + l2 * math.cos(q[0] + q[1]),
            l1 * math.sin(q[0]) + l2 * math.sin(q[0] + q[1]))


def default_spring(sc: Scenario) -> str:
    """"tendon" where K_s is isotropic (a zero-length tendon is then exact), else
    "callback"."""
    k = sc.sensor.k_so
    return "tendon" if k[0] == k[1] else "callback"


def _link(name: str, pos: float, joint: str, length: float, mass: float, model: str,
          point_inertia: float) -> str:
    com, izz = (length, point_inertia) if model == "point" else (
        length / 2.0, mass * length ** 2 / 12.0)
    return (f'<body name="{name}" pos="{pos!r} 0 0">'
            f'<joint name="{joint}" type="hinge" axis="0 0 1"/>'
            f'<inertial pos="{com!r} 0 0" mass="{mass!r}" '
            f'diaginertia="{izz!r} {izz!r} {izz!r}"/>')


def mjcf(sc: Scenario, spring: str = "auto", point_inertia: float = POINT_INERTIA,
         step: float | None = None) -> str:
    """The MJCF model of ``sc``'s arm, sensor spring and tool (module docstring);
    ``step`` (s) defaults to the scenario's RK4 step fitted to its control period."""
    spring = default_spring(sc) if spring == "auto" else spring
    if spring not in SPRINGS:
        raise ValueError(f"spring must be one of {SPRINGS} or 'auto', got {spring!r}")
    env = sc.environment
    if not isinstance(env.stiffness, LinearStiffness):
        raise ValueError("MuJoCo model: only a linear environment stiffness is modelled "
                         "(section 4.2's saturating f(x) is not)")
    K_e = _diagonal(env.stiffness.matrix, "environment stiffness K_e")
    C_e = _diagonal(env.damping, "environment damping C_e")
    H_e = _diagonal(env.inertia, "environment inertia H_e")
    if spring == "tendon" and sc.sensor.k_so[0] != sc.sensor.k_so[1]:
        raise ValueError("spring='tendon' needs an isotropic sensor (k_so equal on both axes)")
    a = sc.arm
    h = sc.period / substeps(sc.period, sc.integration_step if step is None else step)
    m_tool = min(H_e)
    tip0 = _fk(a.lengths, a.q0)
    slides = "".join(
        f'<joint name="{n}" type="slide" axis="{ax}" stiffness="{k!r}" damping="{c!r}" '
        f'armature="{m - m_tool!r}"/>'
        for n, ax, k, c, m in zip(("x_e", "y_e"), ("1 0 0", "0 1 0"), K_e, C_e, H_e,
                                  strict=True))
    tendon = ""
    if spring == "tendon":
        tendon = (f'<tendon><spatial name="sensor" stiffness="{sc.sensor.k_so[0]!r}" '
                  'springlength="0 0"><site site="tip"/><site site="rest"/></spatial></tendon>')
    gx, gy = a.gravity
    return (
        f'<mujoco model="{sc.name}"><compiler angle="radian"/>'
        f'<option timestep="{h!r}" integrator="RK4" gravity="{gx!r} {gy!r} 0">'
        '<flag contact="disable"/></option>'
        f'<worldbody><site name="sensor" euler="0 0 {-sc.sensor.angle!r}"/>'
        + _link("link1", 0.0, "q1", a.lengths[0], a.masses[0], a.mass_model, point_inertia)
        + _link("link2", a.lengths[0], "q2", a.lengths[1], a.masses[1], a.mass_model,
                point_inertia)
        + f'<site name="tip" pos="{a.lengths[1]!r} 0 0"/></body></body>'
        f'<body name="tool" gravcomp="1">{slides}'
        f'<inertial pos="0 0 0" mass="{m_tool!r}" diaginertia="{TOOL_INERTIA} '
        f'{TOOL_INERTIA} {TOOL_INERTIA}"/>'
        f'<site name="rest" pos="{tip0[0]!r} {tip0[1]!r} 0"/></body>'
        '</worldbody>'
        + tendon
        + f'<keyframe><key name="initial" qpos="{a.q0[0]!r} {a.q0[1]!r} 0 0"/></keyframe>'
        '</mujoco>'
    )


def substeps(duration: float, step: float) -> int:
    """Equal steps no longer than ``step`` s over ``duration`` s (kernel/plant.py's rule)."""
    return max(1, math.ceil(duration / min(step, duration) - 1e-9))


class MujocoPlant:
    """``sc``'s eq. 1 in MuJoCo. State and efforts in the units of core/plant.Plant:
    (q1, q2, q̇1, q̇2, x_e1, x_e2, ẋ_e1, ẋ_e2) in rad, rad/s, m, m/s; τ in N·m."""

    def __init__(self, sc: Scenario, spring: str = "auto", step: float | None = None,
                 point_inertia: float = POINT_INERTIA) -> None:
        self.spring = default_spring(sc) if spring == "auto" else spring
        self.model = mujoco.MjModel.from_xml_string(
            mjcf(sc, self.spring, point_inertia, step))
        self.data = mujoco.MjData(self.model)
        self._tip, self._rest = self.model.site("tip").id, self.model.site("rest").id
        self._jac_tip = np.zeros((3, self.model.nv))
        self._jac_rest = np.zeros((3, self.model.nv))
        self.reset()
        X = self.data.site_xmat[self.model.site("sensor").id].reshape(3, 3)[:2, :2]
        self.K_s = X @ np.diag(sc.sensor.k_so) @ X.T  # N/m

    def reset(self) -> None:
        """Back to the keyframe: the arm at rest at q0, the tool undeformed."""
        mujoco.mj_resetDataKeyframe(self.model, self.data, 0)
        mujoco.mj_forward(self.model, self.data)

    def state(self) -> State:
        d = self.data
        return tuple(np.concatenate((d.qpos[:2], d.qvel[:2], d.qpos[2:], d.qvel[2:])).tolist())

    def _spring_force(self, d: mujoco.MjData) -> np.ndarray:
        """K_s (tip − rest) = K_s (x_r − x_e), N, from the site positions in ``d``."""
        return self.K_s @ (d.site_xpos[self._tip, :2] - d.site_xpos[self._rest, :2])

    def contact_force(self) -> tuple[float, float]:
        """The true F_s (N) at the current state, from MuJoCo's kinematics."""
        mujoco.mj_kinematics(self.model, self.data)
        return tuple(self._spring_force(self.data).tolist())

    def _passive(self, m: mujoco.MjModel, d: mujoco.MjData) -> None:
        """Adds the sensor spring's generalised force, −J_tipᵀF + J_restᵀF."""
        F = self._spring_force(d)
        mujoco.mj_jacSite(m, d, self._jac_tip, None, self._tip)
        mujoco.mj_jacSite(m, d, self._jac_rest, None, self._rest)
        d.qfrc_passive += (self._jac_rest[:2] - self._jac_tip[:2]).T @ F

    def advance(self, tau: tuple[float, float], duration: float) -> None:
        """Integrate over ``duration`` s (a whole number of steps) with τ held."""
        m, d = self.model, self.data
        n = round(duration / m.opt.timestep)
        d.qfrc_applied[:2] = tau
        if self.spring == "tendon":
            mujoco.mj_step(m, d, nstep=n)
            return
        previous = mujoco.get_mjcb_passive()  # the callback is global to the process
        mujoco.set_mjcb_passive(self._passive)
        try:
            mujoco.mj_step(m, d, nstep=n)
        finally:
            mujoco.set_mjcb_passive(previous)
