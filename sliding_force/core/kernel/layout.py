"""The kernel's flat arrays, declared: every slot once, with its size, in order (slots.py).

- ``P`` (plant side: arm, sensor, environment, sensor model, faults, divergence limits) and
  ``C`` (controller side: arm model, sensor stiffness, law, estimator, baselines, safety
  limits, reference profile) are parameters, packed once per scenario (core/pack.py) and
  again on a live parameter change. Both start with the same block (arm, K_s, K_s⁻¹,
  period T), so the kinematics take either.
- ``S`` (controller state), ``FS`` and ``fifo`` (fault state), ``x`` (plant state) and the
  recorded row are state, preallocated by the caller.

Matrices are row-major 2×2 in 4 consecutive slots; choices are the integer codes of the
choice lists below, which the schema (core/schema.py) offers as the parameters' choices.
Adding a value: one line in its block here, its packing in core/pack.py, its spec in
core/schema.py (docs/architecture.md, "Adding a parameter").
"""

from __future__ import annotations

from .slots import Columns, Slots, codes

# -- choice lists and their codes -------------------------------------------------------------
CONTROLLER_TYPES = ("sliding", "pi", "admittance")
SLIDING, PI, ADMITTANCE = codes(CONTROLLER_TYPES)
SWITCHINGS = ("sign", "saturation")
SWITCH_SIGN, SWITCH_SATURATION = codes(SWITCHINGS)
BOUNDS = ("elementwise", "paper")
BOUND_ELEMENTWISE, BOUND_PAPER = codes(BOUNDS)
ABSORPTIONS = ("squared", "paper", "off")
ABSORB_SQUARED, ABSORB_PAPER, ABSORB_OFF = codes(ABSORPTIONS)
STRUCTURES = ("diagonal", "symmetric")
DIAGONAL, SYMMETRIC = codes(STRUCTURES)
REFERENCE_KINDS = ("constant", "step", "ramp", "sine", "chirp", "trapezoid", "piecewise")
(REF_CONSTANT, REF_STEP, REF_RAMP, REF_SINE, REF_CHIRP, REF_TRAPEZOID,
 REF_PIECEWISE) = codes(REFERENCE_KINDS)
MAX_WAYPOINTS = 16  # of a piecewise reference
STIFFNESS_MODELS = ("linear", "saturating")
LINEAR, SATURATING = codes(STIFFNESS_MODELS)
CONTACTS = ("bilateral", "unilateral")
BILATERAL, UNILATERAL = codes(CONTACTS)
# the task's phases (kernel/task.py): force (no supervisor, the law from the start), or an
# approach from free space, contact (the force law), the retract after it, a missed surface
PHASES = ("force", "approach", "contact", "retract", "missed")
PH_FORCE, PH_APPROACH, PH_CONTACT, PH_RETRACT, PH_MISSED = codes(PHASES)
TOUCH_ROWS = 64     # samples of (tool position, force) kept to locate the surface at contact

# -- the block P and C start with --------------------------------------------------------------
_sh = Slots()
L1, L2 = _sh(), _sh()              # link lengths, m
A_A, A_B, A_C = _sh(), _sh(), _sh()  # H*(q): H11 = a + 2b cos q2, H12 = c + b cos q2, H22 = c
M1, M2, LC1, LC2 = _sh(), _sh(), _sh(), _sh()  # masses (kg), centres of mass (m)
GX, GY = _sh(), _sh()              # gravity in the arm's plane, m/s²
X0 = _sh(2)                        # fk(q0), m
Q0 = _sh(2)                        # q0, rad
KS = _sh(4)                        # K_s, N/m
KSI = _sh(4)                       # K_s⁻¹
PERIOD = _sh()                     # T, s
SHARED = _sh.size

# -- P: the plant ------------------------------------------------------------------------------
_p = Slots(SHARED)
P_HE = _p(4)         # H_e, kg
P_HEI = _p(4)        # H_e⁻¹
P_CE = _p(4)         # C_e, N·s/m
P_SMODEL = _p()      # STIFFNESS_MODELS
P_KE = _p(4)         # K_e (linear), N/m
P_SLOPE, P_KNEE, P_PLATEAU, P_COUPLING = _p(), _p(), _p(), _p()  # saturating f(x)
P_NSUB = _p()        # RK4 steps per period
P_NOISE = _p()       # sensor noise std, N
P_BIAS = _p(2)       # N
P_QUANTUM = _p()     # N
P_SEED = _p()
P_SDELAY = _p()      # sensor transport delay, periods
P_LIM_DQ, P_LIM_X, P_LIM_F = _p(), _p(), _p()  # divergence bounds: rad/s, m, N
# faults as sample indices (-1: off); intervals are [k0, k1)
P_DROP_K0, P_DROP_K1 = _p(), _p()
P_NB_K0, P_NB_K1, P_NB_STD, P_NB_SEED = _p(), _p(), _p(), _p()
P_DL_K0, P_DL_K1, P_DL_N = _p(), _p(), _p()
P_NAN_K0, P_NAN_COUNT, P_NAN_SPACING = _p(), _p(), _p()
P_STEP_K, P_STEP_FACTOR = _p(), _p()
P_UNILATERAL = _p()  # contact: 0 bilateral (a spring glued to the tool), 1 unilateral
P_SURFACE = _p(2)    # where the environment begins, per axis, from the tool's start (m)
P_ADELAY = _p()      # declared actuation delay, periods
# the joints' drives (kernel/plant.py): friction, torque saturation and lag per joint
P_FRICTION = _p()    # any friction at all (0: the frictionless joints of eq. 1)
P_VISC, P_COUL, P_STIC = _p(2), _p(2), _p(2)  # viscous N·m·s/rad, Coulomb N·m, static excess
P_VSTRIBECK = _p(2)  # Stribeck velocity, rad/s
P_VSMOOTH = _p(2)    # velocity of the regularised sign tanh(q̇/v), rad/s
P_TMAX = _p(2)       # the drive's torque saturation, N·m
P_LAG = _p(2)        # first-order torque lag time constants, s (0: none)
P_SIZE = _p.size

# -- C: the controller -------------------------------------------------------------------------
_c = Slots(SHARED)
C_TYPE = _c()        # CONTROLLER_TYPES
C_LAM = _c(2)        # Λ, 1/s
C_N = _c(2)          # N, m/s²
C_G = _c(4)          # G, N·s/m
C_DELTA = _c()       # δ, N/s
C_KEHAT0 = _c(4)     # K̂_e(0), N/m
C_CEHAT = _c(4)      # Ĉ_e, N·s/m
C_DK0 = _c(4)        # D_k(0)
C_DC = _c(4)         # D_c
C_HE = _c(4)         # H_e (the law's model), kg
C_HEI = _c(4)        # H_e⁻¹
C_AHEI = _c(4)       # |H_e⁻¹|
C_SWITCH = _c()      # SWITCHINGS
C_PHI = _c(2)        # boundary layer, N/s
C_BOUND = _c()       # BOUNDS
C_ABSORB = _c()      # ABSORPTIONS
C_EPS = _c()         # ε of eq. 18, (m/s)²
C_ALPHA = _c()       # low-pass coefficient of the derivatives (1: raw backward difference)
# estimator
C_E_EN, C_E_GAMMA, C_E_NORM, C_E_MU = _c(), _c(), _c(), _c()
C_E_STRUCT, C_E_START, C_E_BOUND, C_E_XMIN = _c(), _c(), _c(), _c()  # STRUCTURES, s, -, m
# PI
C_KP, C_KI, C_KV, C_ILIM = _c(2), _c(2), _c(2), _c()
# admittance
C_AM, C_AD, C_AK, C_KPD, C_KDD = _c(2), _c(2), _c(2), _c(2), _c(2)
# effort limits (rate: N·m per ms) and input guard bounds (N, rad/s)
C_MAXE, C_MAXR = _c(2), _c(2)
C_SMAXF, C_SMAXDQ = _c(), _c()
# reference profile (kernel/reference.py)
C_RKIND = _c()       # REFERENCE_KINDS
C_RVAL, C_RINIT = _c(2), _c(2)      # N
C_RSTART, C_RRAMP = _c(), _c()      # s
C_RAMP = _c(2)       # sine and chirp amplitude, N
C_RFREQ = _c()       # sine frequency, the chirp's first; Hz
C_RFREQ1, C_RSWEEP = _c(), _c()     # the chirp's last frequency (Hz), its sweep time (s)
C_RHOLD, C_RREL = _c(), _c()        # the trapezoid's hold and release times, s
C_RWP_N = _c()       # waypoints of a piecewise profile
C_RWP_T = _c(MAX_WAYPOINTS)          # their times after start, s
C_RWP_F = _c(2 * MAX_WAYPOINTS)      # their forces, axis i at C_RWP_F + i·MAX_WAYPOINTS, N
C_RWP_M = _c(2 * MAX_WAYPOINTS)      # the slopes there, N/s
# real-sensor front end (kernel/observer.py)
C_OBS_EN = _c()      # contact observer on
C_OBS_R = _c(2)      # measurement variance of the deflection per axis, m²
C_OBS_SF = _c()      # f_e random-walk density, N²/s
C_OBS_SV = _c()      # unmodelled tool acceleration density, m²/s³
C_OBS_N = _c()       # loop delay predicted across, periods
C_OBS_B = _c()       # injected environment damping, N·s/m
C_PHI_RATE = _c()    # boundary layer from the robust term's size (1/s; 0: off)
C_SVF_W = _c()       # estimator's state-variable filter bandwidth, rad/s (0: off)
C_SVF_AD = _c(4)     # its ZOH matrices: Ad (2×2), Bd (2)
C_SVF_BD = _c(2)
C_PROJ, C_KMIN, C_KMAX = _c(), _c(), _c()  # projection of K̂_e's eigenvalues, N/m
C_E_DAMP = _c()      # estimate a diagonal Ĉ_e beside K̂_e (observer's model and injection too)
C_REF_EN = _c()      # damping relative to the reference's own trajectory (a reference model)
C_REF_B = _c()       # the reference model's damping of its free motion, N·s/m
C_REF_KT = _c()      # the time constant its K̂_e follows the estimator's with, s (0: K̂_e)
C_REF_ABS = _c()     # eq. 18 absorbs the robot's motion relative to the reference's
C_OBS_RAMP = _c()    # the observer takes x_r over the period as a ramp, not its mean alone
C_OBS_INFLATE = _c()  # a change of the observer's k̂, ĉ inflates f_e's variance by its effect
# the approach and release around the law (kernel/task.py)
C_AP_EN = _c()       # approach from free space (0: the law from the start, as in contact)
C_AP_SPEED = _c()    # approach speed along reference.value's direction, m/s
C_AP_TOLD = _c(2)    # where the controller is told the surface is, per axis, m
C_AP_SEARCH = _c()   # how far past the told surface it looks before giving up, m
C_AP_THRESH = _c()   # contact when the measured force along the approach exceeds this, N
C_AP_TOUCH = _c()    # the force level (N) above which samples locate the surface
C_AP_DEBOUNCE = _c()  # ... for this many samples in a row
C_AP_HANDOVER = _c()  # the reference crosses from the contact force to the task's, s
C_AP_FADE = _c()     # the effort crosses from the approach's to the law's, s
C_AP_KP, C_AP_KV = _c(), _c()  # the motion servo's gains, 1/s², 1/s
C_AP_RETRACT = _c()  # distance the tool backs off after the release, m
C_AP_RTIME = _c()    # ... in this time (a smoothstep), s
# model error (issue 24): the tool inertia estimate and the arm-side disturbance observer
C_E_INERTIA = _c()   # estimate a diagonal Ĥ_e beside K̂_e and Ĉ_e (estimator.inertia)
C_E_HLO, C_E_HHI = _c(), _c()  # Ĥ_e kept within these factors of controller.H_e
C_E_AMIN = _c()      # |ẍ_f| below which the sample carries no information on m (3σ of noise), m/s²
C_DOB_W = _c()       # the joint-disturbance observer's bandwidth, rad/s (0: off)
C_DOB_DEAD = _c()    # ... its deadband: |δ̂| below this is not compensated, N·m
C_AP_MOVING = _c()   # the observer and estimator's filters start moving at contact (0: at rest)
C_AP_RATE = _c()     # the hand-over starts at the contact's force rate, braked (0: at rest)
C_AP_SEED = _c()     # K̂_e's diagonal starts from the touch's slope (0: kept)
C_AP_REFINE = _c()   # the surface refined in contact, moved in over this time, s (0: off)
C_AP_RELEASE = _c()  # the retract waits for the force along n below this, N (0: at once)
C_AP_HOLD = _c()     # K̂_e, Ĉ_e held once the task asks less than this part of its force (0: off)
C_AP_ACCEL = _c()    # the approach's speed changes by a smoothstep over this time, s
C_AP_CSPEED = _c()   # the approach's final speed, m/s (0: approach.speed all the way)
C_AP_SLOW = _c()     # ... from this far before the told surface, m
C_AP_ARMFIT = _c()   # the touch's line against the arm's x_r (0: the tool's x_r − K_s⁻¹F)
C_AP_EST_AFTER = _c()  # K̂_e, Ĉ_e held for this long after a contact, s (0: off)
C_SIZE = _c.size

# -- blocks of S repeated per signal or per axis -----------------------------------------------
_d = Slots()         # a backward differentiator of a 2-vector (law.differentiate)
DIFF_LAST = _d(2)    # the last sample
DIFF_T = _d()        # its time, s
DIFF_HAS = _d()      # a last sample exists
DIFF_RATE = _d(2)    # the (low-passed) rate
DIFF_SIZE = _d.size

_o = Slots()         # the contact observer of one axis (observer.py)
OBS_Z = _o(3)        # z = (x_e, ẋ_e, f_e)
OBS_P = _o(9)        # its covariance, 3×3
OBS_KMODEL = _o()    # the k̂ the matrices below were made for, N/m
OBS_AD = _o(9)       # discrete transition, 3×3
OBS_BD = _o(3)       # input column (mean x_r)
OBS_BR = _o(3)       # input column of x_r's change over the period (its ramp)
OBS_QD = _o(9)       # process noise, 3×3
OBS_WORK = _o(9)     # room for the covariance's time update (no allocation per period)
OBS_XM = _o(4)       # k̂, ĉ, x̂_e at f_e's last inflation, its variance still to enter
OBS_SIZE = _o.size

_l = Slots()         # the least squares of (k, c) of one axis (law.damping_update)
CLS_THETA = _l(2)    # θ = (k, c)
CLS_P = _l(3)        # its covariance: pkk, pkc, pcc
CLS_SIZE = _l.size
CLS_PRIOR_TIME = 0.1  # s: the prior spread of ĉ is k̂(0)·t_c (that of k is k̂(0) itself)

_h = Slots()         # the least squares of (k, c, m) of one axis (law.inertia_update)
HLS_THETA = _h(3)    # θ = (k, c, m)
HLS_P = _h(6)        # its covariance: pkk, pkc, pkm, pcc, pcm, pmm
HLS_SIZE = _h.size
_g = Slots()         # least-squares sums of a line of the force against x_r (task.refine)
FIT_N, FIT_X, FIT_F, FIT_XX, FIT_XF, FIT_A, FIT_XA = _g.each(("n", "x", "F", "xx", "xF",
                                                           "a", "xa"))
FIT_SIZE = _g.size

UH_ROWS = 10         # Cartesian forces kept for the predictor (a ring)

# -- S: the controller's state -----------------------------------------------------------------
_s = Slots()
S_DIFF_F = _s(DIFF_SIZE)   # Ḟ_s differentiator
S_DIFF_V = _s(DIFF_SIZE)   # ẍ_e differentiator
S_KHAT, S_DK, S_DELTA = _s(4), _s(4), _s(4)  # K̂_e, D_k, Δ_k
S_ERR = _s(2)              # estimator error e, N
S_INT = _s(2)              # PI ∫e, N·s
S_XC, S_VC = _s(2), _s(2)  # admittance x_c (m), ẋ_c (m/s)
S_LAST_TAU = _s(2)         # the rate limiter's last effort, N·m
# outputs of the last step
S_TAU, S_U, S_S, S_FD, S_DF, S_XE, S_DXE = _s(2), _s(2), _s(2), _s(2), _s(2), _s(2), _s(2)
S_DROPPED = _s()           # samples refused by the input guard (headless loop)
S_OBS = _s(2 * OBS_SIZE)   # contact observer, axis i at S_OBS + i·OBS_SIZE
S_OBS_HAS = _s()           # observer started
S_PREV = _s(4)             # x_r, ẋ_r of the previous sample
S_SVF_X, S_SVF_F = _s(4), _s(4)  # the estimator's filters of the deflection and the force
S_SVF_HAS = _s()           # ... started
S_UH = _s(2 * UH_ROWS)     # the last UH_ROWS Cartesian forces commanded (ring)
S_UH_HEAD = _s()           # its head
S_CHAT = _s(2)             # estimated diagonal Ĉ_e, N·s/m
S_CMODEL = _s(2)           # the ĉ the observer's matrices were made for
S_CLS = _s(2 * CLS_SIZE)   # least squares of (k, c), axis i at S_CLS + i·CLS_SIZE
S_REF = _s(4)              # the reference model's f_d = K̂ x_d (N), ẋ_d (m/s) at t + nT
S_REF_HAS = _s()           # ... started
S_REF_K = _s(4)            # the K̂_e it uses (observer.reference_stiffness_time), N/m
# the task supervisor (kernel/task.py)
S_PHASE = _s()             # PHASES
S_PH_T0 = _s()             # when the phase began, s
S_PH_X0 = _s(2)            # x_r then, m
S_PH_COUNT = _s()          # samples in a row of the condition being debounced
S_PH_U = _s(2)             # the servo's last Cartesian force, N (the cross-fade's start)
S_CONTACT_T = _s()         # when contact was detected, s
S_CONTACT_X = _s(2)        # where the surface was located, m (the law's origin of x_r)
S_CONTACT_F = _s(2)        # the measured force then, N
S_PRESSED = _s()           # the task asked for more than the threshold since contact
S_LOSSES = _s()            # contact lost during force control (re-approached)
S_RELEASE = _s()           # a release was asked for (the ~/release service)
S_TOUCH_HEAD = _s()        # ring of the last TOUCH_ROWS (tool position, force) per axis
S_TOUCH = _s(4 * TOUCH_ROWS)
S_HHAT = _s(2)             # estimated diagonal Ĥ_e, kg (estimator.inertia)
S_HMODEL = _s(2)           # the m the observer's matrices were made for, kg
S_HLS = _s(2 * HLS_SIZE)   # least squares of (k, c, m), axis i at S_HLS + i·HLS_SIZE
S_DOB = _s(2)              # δ̂: the joints' disturbance estimate, N·m (observer.dob_bandwidth)
S_DOB_P = _s(2)            # the last sample's momentum H*q̇, N·m·s
S_DOB_K = _s(2)            # ... and its known momentum rate −JᵀF̂ − g + C*ᵀq̇, N·m
S_DOB_T = _s()             # ... its time, s
S_DOB_HAS = _s()           # ... exists
S_TH = _s(2 * UH_ROWS)     # the joint efforts commanded with each u of S_UH (same head), N·m
S_CONTACT_DF = _s(2)       # the force's rate at contact (the touch's slope in time), N/s
S_CONTACT_K = _s(2)        # the touch's stiffness (its line's slope; 0: none), N/m
S_BRAKE = _s(2)            # the hand-over's braking time per axis, s
S_TOUCH_XS = _s(2)         # the surface as the touch located it, m
S_FIT = _s(2 * FIT_SIZE)   # the contact's line F(x_r), axis i at S_FIT + i·FIT_SIZE
S_FIT_V = _s(2)            # ẋ_r of the last sample the line took, m/s
S_REFINED = _s()           # the refined surface is in (the damping estimate restarted then)
S_EST_HOLD = _s()          # the estimator's adaptation is held (the release: kernel/task.py)
S_REL_SEEN = _s()          # a requested release (S_RELEASE) is bringing the force down
S_REL_T = _s()             # ... since this time, s
S_SIZE = _s.size

# -- FS: the fault stage's state; a fifo row ---------------------------------------------------
FAULT_COUNTERS = ("suppressed", "dropped", "noisy", "nan", "delayed", "discarded")
_f = Slots()
FS_HEAD, FS_COUNT = _f(), _f()
FS_SUPPRESSED, FS_DROPPED, FS_NOISY, FS_NAN, FS_DELAYED, FS_DISCARDED = _f.each(FAULT_COUNTERS)
FS_SIZE = _f.size

_q = Slots()         # a sample as it travels through the fault stage
FIFO_K = _q()        # its index
FIFO_JOINT = _q(6)   # what the joint states carry: q (rad), q̇ (rad/s), τ applied (N·m)
FIFO_Q, FIFO_DQ, FIFO_TAU = FIFO_JOINT, FIFO_JOINT + 2, FIFO_JOINT + 4
FIFO_F = _q(2)       # the measured wrench, N
FIFO_COLS = _q.size

# -- x: the plant's state ----------------------------------------------------------------------
_x = Slots()
X_Q, X_DQ = _x(2), _x(2)     # rad, rad/s
X_XE, X_DXE = _x(2), _x(2)   # environment deformation (m) and its rate (m/s)
X_TORQUE = _x(2)             # the torque the drives apply (their lag's state), N·m
X_CONTACT = _x(2)            # unilateral contact: the tool touches the surface (1) or not (0)
X_SIZE = _x.size

# -- a recorded row: one per control period ----------------------------------------------------
XY, JOINTS, IJ = ("x", "y"), ("1", "2"), ("11", "12", "21", "22")
_r = Columns()
R_T = _r.column("t")           # model time, s
R_F = _r.column("F", XY)       # true contact force, N
R_FM = _r.column("Fm", XY)     # measured force, N
R_FD = _r.column("Fd", XY)     # desired force at the row's time, N
R_XE = _r.column("xe", XY)     # environment deformation, m
R_DXE = _r.column("dxe", XY)   # its rate, m/s
R_S = _r.column("s", XY)       # sliding variable, N/s
R_TAU = _r.column("tau", JOINTS)  # effort held after this sample (commanded), N·m
R_Q = _r.column("q", JOINTS)   # rad
R_DQ = _r.column("dq", JOINTS)  # rad/s
R_KHAT = _r.column("Khat", IJ)  # K̂_e, N/m
R_DK = _r.column("Dk", IJ)     # D_k
R_E = _r.column("e", XY)       # estimator error, N
R_K = _r.column("K", IJ)       # true K_e(x_e), N/m
R_CONTACT = _r.column("contact", XY)  # the tool touches a unilateral surface (1) or not (0)
R_TASK = _r.column("task", ("phase", "losses"))  # the task's phase (PHASES), contacts lost
COLUMNS: tuple[str, ...] = tuple(_r.names)
N_COLUMNS = _r.size
